add_executable(graspless main.cpp)
target_link_libraries(graspless PRIVATE model graspless_build_flags)
