# Tests of the render module (off-screen OpenGL, PNG, video via ffmpeg, text overlay).
graspless_add_test(render_tests
  SOURCES render_test.cpp image_output_test.cpp video_test.cpp text_overlay_test.cpp
  LIBS render)

# Frame-time measurement for the typical report scene; not a test (timing varies with load).
if(benchmark_FOUND)
  add_executable(render_benchmark render_benchmark.cpp)
  target_link_libraries(render_benchmark PRIVATE render benchmark::benchmark graspless_build_flags)
endif()

if(TARGET render_scene)
  graspless_add_test(render_scene_tests SOURCES scene_draw_list_test.cpp LIBS render_scene)
endif()
