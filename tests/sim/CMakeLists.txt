# Fast sim tests (default run): schedule, trace files, world basics and one short push.
graspless_add_test(sim_tests
  SOURCES schedule_test.cpp trace_test.cpp bullet_world_test.cpp push_test.cpp test_plans.cpp
  LIBS sim)

# The physics suite (nightly): yaw sweep, force tracking, pinch, regrasp.
graspless_add_test(sim_physics_tests
  SOURCES physics_test.cpp test_plans.cpp
  LIBS sim
  LABELS nightly)
