# Third-party libraries, each found once and exposed as an imported target.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# FCL's pkg-config file forces -std=c++11; its CMake package does not.
find_package(fcl 0.7 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's BulletConfig.cmake has broken paths; pkg-config gives the double-precision build.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_library(GLPK::GLPK UNKNOWN IMPORTED)
set_target_properties(GLPK::GLPK PROPERTIES IMPORTED_LOCATION "${GLPK_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${GLPK_INCLUDE_DIR}")

find_package(PNG REQUIRED)
# SHA-256 digests of plans and traces (libcrypto only).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

if(GRASPLESS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
find_package(benchmark REQUIRED)
