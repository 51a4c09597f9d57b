cmake_minimum_required(VERSION 3.22)
project(graspless VERSION 0.2.0 LANGUAGES CXX)

# The git revision `graspless --version` reports and files record, read once at configure time.
set(GRASPLESS_GIT_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_result
    OUTPUT_VARIABLE git_revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_result EQUAL 0 AND NOT git_revision STREQUAL "")
    set(GRASPLESS_GIT_REVISION "${git_revision}")
    execute_process(COMMAND ${GIT_EXECUTABLE} diff-index --quiet HEAD --
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_dirty ERROR_QUIET)
    if(NOT git_dirty EQUAL 0)
      string(APPEND GRASPLESS_GIT_REVISION "-dirty")
    endif()
  endif()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Python: the system's, whose packages tools/install-deps installs (another python3 on PATH may
# lack them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter OPTIONAL_COMPONENTS Development.Module)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPLESS_WERROR "Treat compiler warnings as errors" OFF)
option(GRASPLESS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPLESS_BUILD_TESTS "Build the test suite" ON)
option(GRASPLESS_NIGHTLY_TESTS "Build the slow physics suite (ctest label nightly) with the tests" ON)
option(GRASPLESS_WITH_OMPL "Build the comparison with OMPL's planners (compare/) when OMPL is found" ON)
option(GRASPLESS_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(GRASPLESS_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GRASPLESS_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
if(GRASPLESS_BUILD_TESTS)
  enable_testing()  # before any add_subdirectory: python/ registers a test too
endif()

# Every project target links this for its warning and sanitizer flags; nothing is set directory-wide.
add_library(graspless_build_flags INTERFACE)
target_compile_options(graspless_build_flags INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${GRASPLESS_WERROR}>:-Werror>)
if(GRASPLESS_SANITIZE)
  target_compile_options(graspless_build_flags INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(graspless_build_flags INTERFACE -fsanitize=address,undefined)
  # GCC's sanitizer instrumentation makes -Wmaybe-uninitialized fire falsely inside libstdc++
  # (std::optional<std::string>, std::regex) wherever they are inlined; the Release build keeps
  # the warning as an error, so the sanitizer build only drops it.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(graspless_build_flags INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(GRASPLESS_FUZZ)
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  target_compile_options(graspless_build_flags INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  target_link_options(graspless_build_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(model)
add_subdirectory(mechanics)
add_subdirectory(planner)
# Optional: Debian's libompl-dev ships a CMake config (variables, no imported target).
if(GRASPLESS_WITH_OMPL)
  find_package(ompl CONFIG QUIET)
endif()
if(OMPL_FOUND)
  add_subdirectory(compare)
endif()
add_subdirectory(motion)
add_subdirectory(sim)
add_subdirectory(validate)
add_subdirectory(physics_check)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(regress)
add_subdirectory(tools)
add_subdirectory(python)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
if(GRASPLESS_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/Install.cmake)

if(GRASPLESS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
