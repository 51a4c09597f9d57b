# Snapshots, video and the HTML report of a plan and, when given, its replay and validation
# Reports. Builds on the renderer; the report itself is plain HTML with inline SVG plots.
# The 3D view's script is compiled in, so the report needs no file beside the binary.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/src/view3d_script.js GRASPLESS_VIEW3D_SCRIPT)
configure_file(src/view3d_script.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/view3d_script.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/view3d_script.js)

add_library(report
  src/bundle.cpp
  src/frame_painter.cpp
  src/html_report.cpp
  src/plan_sections.cpp
  src/html_writer.cpp
  src/moments.cpp
  src/plot_data.cpp
  src/preview.cpp
  src/svg_plot.cpp
  src/timeline.cpp
  src/video.cpp
  src/view3d.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/view3d_script.cpp
)
add_library(graspless::report ALIAS report)
target_include_directories(report PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(report
  PUBLIC render_scene motion validate model
  PRIVATE nlohmann_json::nlohmann_json graspless_build_flags)
