graspless_add_test(cli_tests SOURCES cli_test.cpp LIBS model nlohmann_json::nlohmann_json RUNS_CLI)

# Reliability: bad input on every path, SIGINT/SIGTERM, bench determinism across jobs.
graspless_add_test(cli_reliability_tests
  SOURCES bad_input_cli_test.cpp interrupt_test.cpp bench_determinism_test.cpp
  LIBS nlohmann_json::nlohmann_json RUNS_CLI)

# No false green, no damaged file: plan checks before replay, trace checks and digests in validate,
# safe output paths, strict parsing and bounded edge cases.
graspless_add_test(integrity_cli_tests
  SOURCES integrity_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json RUNS_CLI)

# Faults from outside: full disk, ffmpeg killed, SIGKILL mid-write, two runs on one output.
graspless_add_test(fault_injection_tests
  SOURCES fault_injection_test.cpp
  LIBS model nlohmann_json::nlohmann_json RUNS_CLI)

# The planner's wall-clock and iteration budgets on a problem without a solution.
graspless_add_test(planner_budget_tests SOURCES budget_test.cpp LIBS planner)

# The --finger parser, and every fuzzer regression input and seed through its parser.
graspless_add_test(parser_regression_tests
  SOURCES finger_argument_test.cpp fuzz_regressions_test.cpp
  LIBS model cli_arguments)

# plan/verify --physics-check end to end: several replays, so nightly.
graspless_add_test(physics_check_cli_tests SOURCES physics_check_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json LABELS nightly RUNS_CLI)

# The planner's memory over a whole default time budget on an unsolvable problem (a minute, so
# nightly).
graspless_add_test(memory_bound_tests SOURCES memory_bound_test.cpp
  LIBS nlohmann_json::nlohmann_json LABELS nightly RUNS_CLI)
