# Snapshots, video and the HTML report of a plan and, when given, its replay and validation
# Reports. Builds on the renderer; the report itself is plain HTML with inline SVG plots.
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
)
add_library(graspless::report ALIAS report)
target_include_directories(report PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(report
  PUBLIC render_scene motion validate model
  PRIVATE graspless_build_flags)
