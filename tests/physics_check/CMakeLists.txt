graspless_add_test(physics_check_tests SOURCES bans_test.cpp pipeline_test.cpp LIBS physics_check)

# Plans, replays and repairs in Bullet: seconds per case, so nightly.
graspless_add_test(physics_check_nightly_tests SOURCES physics_check_test.cpp
  LIBS physics_check LABELS nightly)
