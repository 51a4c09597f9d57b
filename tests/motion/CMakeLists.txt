# The schedule (planned motion over time) and trace files, without a physics engine.
graspless_add_test(motion_tests
  SOURCES schedule_test.cpp trace_test.cpp
  LIBS motion test_plans)
