# The nightly physics regression suite: suite files, the plan-replay-validate runs,
# shards and their merge, the baseline comparison and the summary files.
add_library(regress
  src/baseline.cpp
  src/outputs.cpp
  src/runner.cpp
  src/suite.cpp
  src/summary.cpp
  src/summary_file.cpp
)
add_library(graspless::regress ALIAS regress)
target_include_directories(regress PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(regress
  PUBLIC model validate
  PRIVATE physics_check report nlohmann_json::nlohmann_json graspless_build_flags)
