# The side-by-side comparison with OMPL's planners, added by the top level only when OMPL is found.
add_library(ompl_compare
  src/manipulation_space.cpp
  src/ompl_bench.cpp
  src/ompl_planner.cpp
)
add_library(graspless::ompl_compare ALIAS ompl_compare)
# Debian's OMPL_LIBRARIES also names Boost's unversioned .so files, which only the Boost -dev
# packages install; libompl.so records its own Boost dependencies, so it is all we link.
find_library(GRASPLESS_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIR} NO_DEFAULT_PATH REQUIRED)
target_include_directories(ompl_compare PUBLIC include PRIVATE src)
# SYSTEM keeps warnings from OMPL's headers out of our -Werror build.
target_include_directories(ompl_compare SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(ompl_compare PUBLIC planner model PRIVATE ${GRASPLESS_OMPL_LIBRARY}
  graspless_build_flags)
# Whoever links the comparison (the command line) knows it can offer `--planner ompl:NAME`.
target_compile_definitions(ompl_compare INTERFACE GRASPLESS_HAVE_OMPL)
