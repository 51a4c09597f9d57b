cmake_minimum_required(VERSION 3.22)
project(graspless VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPLESS_WERROR "Treat compiler warnings as errors" OFF)
option(GRASPLESS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPLESS_BUILD_TESTS "Build the test suite" ON)

include(cmake/Dependencies.cmake)

# Every project target links this for its warning and sanitizer flags; nothing is set directory-wide.
add_library(graspless_build_flags INTERFACE)
target_compile_options(graspless_build_flags INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${GRASPLESS_WERROR}>:-Werror>)
if(GRASPLESS_SANITIZE)
  target_compile_options(graspless_build_flags INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(graspless_build_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(model)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(validate)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(tools)
add_subdirectory(bench)

if(GRASPLESS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
