# The version and the git revision, fixed when CMake configures (version.hpp says what they are).
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp @ONLY)
set(GRASPLESS_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)

# The shared vocabulary: scenes, object geometry and faces, candidates, collision, finger controls,
# plan files and digests, atomic writes, the worker pool and the version.
add_library(model
  src/atomic_file.cpp
  src/body.cpp
  src/candidates.cpp
  src/collision.cpp
  src/control.cpp
  src/convex_polyhedron.cpp
  src/digest.cpp
  src/json_reader.cpp
  src/json_text.cpp
  src/mesh_file.cpp
  src/obstacle.cpp
  src/plan.cpp
  src/pose.cpp
  src/scene.cpp
  src/step_outcome.cpp
  src/worker_pool.cpp
  ${GRASPLESS_VERSION_SOURCE}
)
add_library(graspless::model ALIAS model)
target_include_directories(model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_compile_features(model PUBLIC cxx_std_20)
target_link_libraries(model
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE graspless_build_flags fcl Qhull::qhull_r PkgConfig::ASSIMP OpenSSL::Crypto
  Threads::Threads)
