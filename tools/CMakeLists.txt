# Parsers of command-line values that the fuzzers (fuzz/) exercise without running a command.
add_library(cli_arguments STATIC finger_argument.cpp)
target_include_directories(cli_arguments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cli_arguments PUBLIC model PRIVATE graspless_build_flags)

# The `graspless` command line: one binary, one file per group of subcommands.
add_executable(graspless
  main.cpp
  cli_support.cpp
  cmd_bench.cpp
  cmd_export.cpp
  cmd_plan.cpp
  cmd_regress.cpp
  cmd_render.cpp
  cmd_stability.cpp
  cmd_faces.cpp
  cmd_verify.cpp
  planning.cpp
)
target_link_libraries(graspless PRIVATE cli_arguments model planner sim validate physics_check report regress CLI11::CLI11 graspless_build_flags)
if(TARGET ompl_compare)
  target_link_libraries(graspless PRIVATE ompl_compare)
endif()
