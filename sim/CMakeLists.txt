# Replay of a plan in Bullet: the world, the finger controllers and the replay loop, which
# follows a motion::Schedule and records a motion::Trace.
add_library(sim
  src/bullet_contacts.cpp
  src/bullet_world.cpp
  src/contact_friction.cpp
  src/floor_contact.cpp
  src/force_controller.cpp
  src/object_geometry.cpp
  src/guarded_approach.cpp
  src/replay.cpp
)
add_library(graspless::sim ALIAS sim)
target_include_directories(sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
# Bullet stays private to this module. PkgConfig::BULLET is an imported target, so its headers come
# in as SYSTEM includes (our warning flags stay clean) together with -DBT_USE_DOUBLE_PRECISION.
target_link_libraries(sim
  PUBLIC motion model
  PRIVATE graspless_build_flags PkgConfig::BULLET)
