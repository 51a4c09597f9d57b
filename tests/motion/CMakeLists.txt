# The schedule (planned motion over time) and trace files, without a physics engine.
graspless_add_test(motion_tests
  SOURCES schedule_test.cpp trace_test.cpp ../common/test_plans.cpp
  LIBS motion)
