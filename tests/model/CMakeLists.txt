graspless_add_test(model_tests
  SOURCES geometry_test.cpp scene_test.cpp plan_io_test.cpp integrity_test.cpp
    convex_polyhedron_test.cpp mesh_scene_test.cpp
    preconditions_test.cpp collision_test.cpp
  LIBS mechanics model)

# Bad scene and plan files, category by category.
graspless_add_test(model_bad_input_tests SOURCES bad_input_test.cpp LIBS model)
