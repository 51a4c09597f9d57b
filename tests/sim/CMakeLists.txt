# Fast sim tests (default run): world basics, fingertip and floor friction, one short push and
# the guarded approach.
graspless_add_test(sim_tests
  SOURCES bullet_world_test.cpp push_test.cpp contact_friction_test.cpp guarded_approach_test.cpp
    command_export_test.cpp
  LIBS sim test_plans
  # The fingertip friction model is internal to sim (its header lives in sim/src).
  INCLUDES ${PROJECT_SOURCE_DIR}/sim/src)

# The physics suite (nightly): yaw sweep, force tracking, pinches, turning grasps, corners, regrasp.
graspless_add_test(sim_physics_tests
  SOURCES physics_test.cpp
  LIBS sim test_plans
  LABELS nightly)

# Numerical blow-ups stop the replay and fail validation with their time (fast).
graspless_add_test(sim_blowup_tests
  SOURCES blowup_test.cpp
  LIBS sim validate test_plans)
