# What the graspless libraries link, each found once and exposed as an imported target. Shared by
# the build and the installed package (grasplessConfig.cmake), so both find the same libraries.
set(_graspless_module_path "${CMAKE_MODULE_PATH}")
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_LIST_DIR}")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
# FCL's pkg-config file forces -std=c++11; its CMake package does not.
find_package(fcl 0.7 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's BulletConfig.cmake has broken paths; pkg-config gives the double-precision build.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(GLPK REQUIRED)
find_package(PNG REQUIRED)
# The overlays' text (DejaVu Sans, rendered once into glyph bitmaps).
find_package(Freetype REQUIRED)
# Convex hulls of polyhedral objects (the reentrant C library).
find_package(Qhull 8.0 REQUIRED CONFIG)
# Mesh files of polyhedral objects (OBJ, STL, PLY and the other formats assimp reads).
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
# SHA-256 digests of plans and traces (libcrypto only).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
set(CMAKE_MODULE_PATH "${_graspless_module_path}")
unset(_graspless_module_path)
