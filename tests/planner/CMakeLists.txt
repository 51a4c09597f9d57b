graspless_add_test(planner_tests
  SOURCES planner_test.cpp plan_checker_test.cpp path_simplifier_test.cpp plan_search_test.cpp
    packed_steps_test.cpp nearest_poses_test.cpp
  LIBS planner
  INCLUDES ${PROJECT_SOURCE_DIR}/planner/src)

# The fast step check against the GLPK reference on the steps of real plans, in order.
graspless_add_test(recorded_steps_tests SOURCES recorded_steps_test.cpp
  LIBS planner mechanics GLPK::GLPK
  INCLUDES ${PROJECT_SOURCE_DIR}/mechanics/src)

# The same checks over many seeds, profiles and scenes (label `sweep`: the sanitizer run leaves
# them out).
graspless_add_test(planner_sweep_tests SOURCES planner_sweep_test.cpp
  LIBS planner nlohmann_json::nlohmann_json LABELS sweep)
