# The quasi-static mechanics of one step: the stability z, the control modes and commands, and
# the planner's step rules. A small dense simplex answers the LPs; the GLPK formulation is the
# reference it falls back on and is tested against.
add_library(mechanics
  src/command_search.cpp
  src/contact_model.cpp
  src/corner_solver.cpp
  src/dense_simplex.cpp
  src/force_spread.cpp
  src/glpk_lp.cpp
  src/partial_modes.cpp
  src/reference_rules.cpp
  src/reference_stability.cpp
  src/stability.cpp
  src/step_rules.cpp
)
add_library(graspless::mechanics ALIAS mechanics)
target_include_directories(mechanics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(mechanics
  PUBLIC model
  PRIVATE graspless_build_flags GLPK::GLPK)
