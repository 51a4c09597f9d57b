# Third-party libraries: those the libraries link (shared with the installed package), then those
# only the command line, the tests and the benchmarks need.
include(${CMAKE_CURRENT_LIST_DIR}/grasplessDependencies.cmake)
find_package(CLI11 REQUIRED)
# Header-only, inside the planner library: the search tree's k-d tree.
find_package(nanoflann 1.4 REQUIRED)
if(GRASPLESS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
# Optional: the micro-benchmarks of bench/ and tests/render; `graspless bench` does not need it.
find_package(benchmark QUIET)
