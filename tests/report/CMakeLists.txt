# Tests of the report module: timeline, snapshot moments, plots, HTML, the bundle (snapshots,
# video, report) and the `render` command.
graspless_add_test(report_tests
  SOURCES timeline_test.cpp html_test.cpp bundle_test.cpp render_command_test.cpp browser_test.cpp
    report_fixtures.cpp
  LIBS report render sim validate test_plans
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../render
    ${PROJECT_SOURCE_DIR}/report/src)

# Frame time and the wall time of a 60-s video at 1280x720; not a test (timing varies with load).
add_executable(report_benchmark report_benchmark.cpp report_fixtures.cpp)
target_link_libraries(report_benchmark PRIVATE report test_plans graspless_build_flags)
target_include_directories(report_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/report/src)
