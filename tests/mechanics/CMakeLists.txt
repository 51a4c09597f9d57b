# The stability z against the reference values and the GLPK formulation, the control modes, the
# step rules and the dense simplex; z on polyhedra against a second formulation from the vertices.
graspless_add_test(mechanics_tests
  SOURCES stability_test.cpp polyhedron_z_test.cpp small_lu_test.cpp
  LIBS mechanics GLPK::GLPK
  INCLUDES ${PROJECT_SOURCE_DIR}/mechanics/src)
