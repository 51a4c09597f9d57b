# The planned motion of a replay as a function of time (the schedule) and the replay's record
# (the trace, its file format and digest). Pure kinematics and files, no physics engine: the
# validator and the report use it without linking Bullet.
add_library(motion
  src/schedule.cpp
  src/command_trajectory.cpp
  src/schedule_build.cpp
  src/trace.cpp
  src/trace_samples.cpp
)
add_library(graspless::motion ALIAS motion)
target_include_directories(motion PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(motion
  PUBLIC model
  PRIVATE graspless_build_flags)
