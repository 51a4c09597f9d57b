# Comparison of a replay trace with its plan.
add_library(validate
  src/diagnosis.cpp
  src/metrics.cpp
  src/validate.cpp
  src/validation_file.cpp
)
add_library(graspless::validate ALIAS validate)
target_include_directories(validate PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(validate
  PUBLIC motion model
  PRIVATE graspless_build_flags)
