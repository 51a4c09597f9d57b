# The regression suite module: suite files and bad input, shards, baseline comparison, merge and
# the summary files (fast, no physics), and the command line around them.
graspless_add_test(regress_tests
  SOURCES regress_test.cpp regress_cli_test.cpp
  LIBS regress nlohmann_json::nlohmann_json RUNS_CLI)

# The suites themselves through the command line. The smoke suite (two short runs) is part of the
# default run; the whole nightly suite has the label `nightly`.
set(regress_suites ${PROJECT_SOURCE_DIR}/assets/regression)
add_test(NAME regress_smoke
  COMMAND graspless regress ${regress_suites}/smoke.json --out ${CMAKE_CURRENT_BINARY_DIR}/smoke
    --jobs 2)
set_tests_properties(regress_smoke PROPERTIES LABELS unit TIMEOUT 120)
if(GRASPLESS_NIGHTLY_TESTS)
  add_test(NAME regress_nightly
    COMMAND graspless regress ${regress_suites}/nightly.json
      --out ${CMAKE_CURRENT_BINARY_DIR}/nightly --jobs 2)
  set_tests_properties(regress_nightly PROPERTIES LABELS nightly TIMEOUT 1500)
endif()
