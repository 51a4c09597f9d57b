# Fast validator tests (default run): synthetic traces, the file format, and one short replay
# checked against a plan shifted by 2 units.
graspless_add_test(validate_tests
  SOURCES validate_test.cpp
  LIBS validate sim test_plans)

# Deliberately wrong plans replayed in Bullet (nightly).
graspless_add_test(validate_physics_tests
  SOURCES wrong_plans_test.cpp
  LIBS validate sim test_plans
  LABELS nightly)
