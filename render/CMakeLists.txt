# Off-screen rendering (OSMesa), PNG and MP4 output, and the text overlay. The core takes a generic
# DrawList and does not depend on the model.
add_library(render
  src/camera.cpp
  src/child_process.cpp
  src/font.cpp
  src/font5x7.cpp
  src/gl_functions.cpp
  src/image.cpp
  src/meshes.cpp
  src/offscreen_context.cpp
  src/osmesa_platform.cpp
  src/png_io.cpp
  src/renderer.cpp
  src/shader_program.cpp
  src/temporary_file.cpp
  src/text_overlay.cpp
  src/video_encoder.cpp
)
add_library(graspless::render ALIAS render)
target_include_directories(render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
# OSMesa only: linking libGL as well would route GL calls to a context-less dispatcher.
target_link_libraries(render
  PUBLIC Eigen3::Eigen
  PRIVATE graspless_build_flags PkgConfig::OSMESA PNG::PNG Freetype::Freetype)

# Adapter from the model's scene and plan to draw lists; separate so `render` stays model-free.
if(TARGET model)
  add_library(render_scene src/scene_draw_list.cpp)
  add_library(graspless::render_scene ALIAS render_scene)
  target_include_directories(render_scene PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(render_scene PUBLIC render model PRIVATE graspless_build_flags)
endif()
