# The Python module `graspless` (pybind11), built when pybind11 is installed: build/python/graspless.
# Not in the sanitizer and fuzz builds: an instrumented module cannot be loaded into a Python that
# is not.
if(GRASPLESS_SANITIZE OR GRASPLESS_FUZZ)
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: no Python bindings (tools/install-deps installs it)")
  return()
endif()

set(GRASPLESS_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(_graspless MODULE src/bindings.cpp src/arrays.cpp)
target_link_libraries(_graspless PRIVATE physics_check report planner sim validate model
  nlohmann_json::nlohmann_json graspless_build_flags)
set_target_properties(_graspless PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRASPLESS_PYTHON_DIR}/graspless)
add_custom_command(TARGET _graspless POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/graspless/__init__.py
    ${GRASPLESS_PYTHON_DIR}/graspless/__init__.py)

if(GRASPLESS_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS unit TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${GRASPLESS_PYTHON_DIR};GRASPLESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endif()
