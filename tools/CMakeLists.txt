# The `graspless` command line: one binary, one file per group of subcommands.
add_executable(graspless
  main.cpp
  cli_support.cpp
  cmd_bench.cpp
  cmd_plan.cpp
  cmd_render.cpp
  cmd_stability.cpp
  cmd_verify.cpp
)
target_link_libraries(graspless PRIVATE model planner sim validate report CLI11::CLI11 graspless_build_flags)
