graspless_add_test(planner_tests
  SOURCES planner_test.cpp plan_checker_test.cpp path_simplifier_test.cpp plan_search_test.cpp
  LIBS planner)
