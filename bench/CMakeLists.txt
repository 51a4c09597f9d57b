# Micro-benchmarks of the stability measure: the fast path of StabilityEvaluator against the
# GLPK reference formulation (mechanics/src/reference_stability.hpp). Run:
#   build/bench/graspless_benchmarks --benchmark_min_time=0.5
add_executable(graspless_benchmarks ${CMAKE_CURRENT_LIST_DIR}/stability_benchmarks.cpp)
# The GLPK reference is a private class of the mechanics library.
target_include_directories(graspless_benchmarks PRIVATE ${graspless_SOURCE_DIR}/mechanics/src)
target_link_libraries(graspless_benchmarks PRIVATE mechanics GLPK::GLPK benchmark::benchmark
  graspless_build_flags)
