# cmake --install: the command line, the libraries and their public headers, a CMake package
# (find_package(graspless CONFIG)) and a pkg-config file.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GRASPLESS_LIBRARIES model mechanics planner motion sim validate physics_check render render_scene report regress)
foreach(library IN LISTS GRASPLESS_LIBRARIES)
  # Installed side by side with other software: names that say whose they are.
  set_target_properties(${library} PROPERTIES OUTPUT_NAME graspless_${library} EXPORT_NAME ${library})
endforeach()
foreach(module model mechanics planner motion sim validate physics_check render report regress)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ TYPE INCLUDE)
endforeach()
install(TARGETS ${GRASPLESS_LIBRARIES} graspless_build_flags EXPORT grasplessTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS graspless RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(GRASPLESS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspless)
install(EXPORT grasplessTargets NAMESPACE graspless:: DESTINATION ${GRASPLESS_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/grasplessConfig.cmake.in
  ${PROJECT_BINARY_DIR}/grasplessConfig.cmake INSTALL_DESTINATION ${GRASPLESS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/grasplessConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/grasplessConfig.cmake
  ${PROJECT_BINARY_DIR}/grasplessConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/grasplessDependencies.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindGLPK.cmake
  DESTINATION ${GRASPLESS_CMAKE_DIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/graspless.pc.in ${PROJECT_BINARY_DIR}/graspless.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/graspless.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
