# GMRRT planner, the move checker, the plan checker and the benchmark runner.
add_library(planner
  src/bench.cpp
  src/bench_shards.cpp
  src/gmrrt.cpp
  src/gmrrt_sampling.cpp
  src/move_checker.cpp
  src/nearest_poses.cpp
  src/packed_steps.cpp
  src/path_simplifier.cpp
  src/plan_checker.cpp
  src/random.cpp
)
add_library(graspless::planner ALIAS planner)
target_include_directories(planner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
# nanoflann is header-only and used in private sources: the installed package does not need it.
target_link_libraries(planner PUBLIC mechanics model Threads::Threads
  PRIVATE graspless_build_flags $<BUILD_INTERFACE:nanoflann::nanoflann>)
