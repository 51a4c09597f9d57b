# A program outside the graspless tree that uses the installed package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-consumer && build-consumer/plan_and_replay assets/scenes/plan_a.json
cmake_minimum_required(VERSION 3.22)
project(graspless_consumer LANGUAGES CXX)
find_package(graspless 0.2 CONFIG REQUIRED)
add_executable(plan_and_replay plan_and_replay.cpp)
target_link_libraries(plan_and_replay PRIVATE graspless::physics_check)
