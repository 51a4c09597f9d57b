# Micro-benchmarks of the stability measure (the fast path of StabilityEvaluator against the
# GLPK reference formulation, mechanics/src/reference_stability.hpp) and of the search tree's
# nearest-neighbour query. Run:
#   build/bench/graspless_benchmarks --benchmark_min_time=0.5
add_executable(graspless_benchmarks ${CMAKE_CURRENT_LIST_DIR}/stability_benchmarks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/nearest_poses_benchmarks.cpp)
# The GLPK reference and the nearest-neighbour query are private classes of their libraries.
target_include_directories(graspless_benchmarks PRIVATE ${graspless_SOURCE_DIR}/mechanics/src
  ${graspless_SOURCE_DIR}/planner/src)
target_link_libraries(graspless_benchmarks PRIVATE mechanics planner GLPK::GLPK
  benchmark::benchmark graspless_build_flags nanoflann::nanoflann)
