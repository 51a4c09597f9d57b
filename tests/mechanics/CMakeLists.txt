# The stability z against the reference values and the GLPK formulation, the control modes, the
# step rules and the dense simplex.
graspless_add_test(mechanics_tests
  SOURCES stability_test.cpp
  LIBS mechanics GLPK::GLPK
  INCLUDES ${PROJECT_SOURCE_DIR}/mechanics/src)
