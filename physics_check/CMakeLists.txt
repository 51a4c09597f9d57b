# Plans that passed a physics replay: plan, replay, validate, and repair the search where the
# replay failed (plan --physics-check). The planner itself stays free of Bullet.
add_library(physics_check
  src/checked_trace.cpp
  src/physics_check.cpp
  src/pipeline.cpp
)
add_library(graspless::physics_check ALIAS physics_check)
target_include_directories(physics_check PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(physics_check
  PUBLIC planner sim validate model
  PRIVATE graspless_build_flags)
