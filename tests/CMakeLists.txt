include(GoogleTest)

# Small scenes and hand-made plans (the paper's box, straight pushes and pinches) that the motion,
# sim, validate and report tests share.
add_library(test_plans STATIC common/test_plans.cpp)
target_include_directories(test_plans PUBLIC common)
target_link_libraries(test_plans PUBLIC mechanics model PRIVATE graspless_build_flags)

# graspless_add_test(NAME SOURCES ... LIBS ... [INCLUDES ...] [LABELS label] [RUNS_CLI])
# Registers every GoogleTest case of one test binary with CTest, under one label: `unit` (the
# default), `sweep` or `nightly`. `nightly` is the slow physics suite (ctest -L nightly); the fast
# default run is everything else. `sweep` tests repeat a check over many seeds, scenes or files;
# the sanitizer run leaves them out, since the other tests take the same code paths. With
# GRASPLESS_NIGHTLY_TESTS off (the sanitizer build) the nightly binaries are not built at all.
function(graspless_add_test name)
  cmake_parse_arguments(ARG "RUNS_CLI" "" "SOURCES;LIBS;INCLUDES;LABELS" ${ARGN})
  if(ARG_LABELS STREQUAL "nightly" AND NOT GRASPLESS_NIGHTLY_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  set_property(GLOBAL APPEND PROPERTY GRASPLESS_TEST_BINARIES ${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main
    graspless_build_flags)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common
    ${ARG_INCLUDES})
  # Tests that run the command line need it built first.
  if(ARG_RUNS_CLI)
    add_dependencies(${name} graspless)
  endif()
  target_compile_definitions(${name} PRIVATE
    GRASPLESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPLESS_BINARY="$<TARGET_FILE:graspless>")
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  list(LENGTH labels label_count)
  if(label_count GREATER 1)
    # gtest_discover_tests reads PROPERTIES as one list of names and values, so a second label
    # would become a property name.
    message(FATAL_ERROR "graspless_add_test(${name}): give one label, not ${labels}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

add_subdirectory(model)
add_subdirectory(mechanics)
add_subdirectory(planner)
add_subdirectory(motion)
add_subdirectory(sim)
add_subdirectory(validate)
add_subdirectory(physics_check)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(regress)
add_subdirectory(tools)
if(TARGET ompl_compare)
  add_subdirectory(compare)
endif()

# Every shipped scene and suite, and a produced plan, trace and validation, against docs/schema/.
add_test(NAME schema_tests
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/schema/check_schemas.py
    ${PROJECT_SOURCE_DIR} $<TARGET_FILE:graspless> ${CMAKE_CURRENT_BINARY_DIR}/schema_work)
set_tests_properties(schema_tests PROPERTIES LABELS sweep TIMEOUT 300)

# A single-node Slurm cluster (munged, slurmctld, slurmd in a temporary directory) runs a suite
# and a bench as array jobs through tools/slurm-sweep; the merged results must equal one machine's.
# Needs root: `tools/test --cluster` runs it, the default run leaves it out.
if(NOT GRASPLESS_SANITIZE AND NOT GRASPLESS_FUZZ)
  add_test(NAME slurm_cluster
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_test.sh ${PROJECT_SOURCE_DIR}
      $<TARGET_FILE:graspless>)
  set_tests_properties(slurm_cluster PROPERTIES LABELS cluster TIMEOUT 600)
endif()

# cmake --install, then examples/consumer built against the installed package and run. Not in the
# sanitizer and fuzz builds, whose libraries need their instrumentation at link time.
if(NOT GRASPLESS_SANITIZE AND NOT GRASPLESS_FUZZ)
  add_test(NAME install_and_consume
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.sh ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_work)
  set_tests_properties(install_and_consume PROPERTIES LABELS unit TIMEOUT 600)
endif()

# Every test binary and the command line the tests run, in one target: `cmake --build --target
# test_binaries` builds them all in one parallel make run (several --target arguments are built
# one after another) and leaves out the benchmarks, which are not tests.
get_property(test_binaries GLOBAL PROPERTY GRASPLESS_TEST_BINARIES)
add_custom_target(test_binaries)
add_dependencies(test_binaries graspless ${test_binaries})
