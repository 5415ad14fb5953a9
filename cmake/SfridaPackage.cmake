# The CMake package of an installed sfrida: find_package(sfrida) in another
# project gives sfrida::core, the planner's and the sim's stages, sfrida::report
# and the all-in-one sfrida::planner and sfrida::sim; COMPONENTS torch adds
# sfrida::torch when the plug-ins were built (docs/architecture.md#using-sfrida-from-cmake).
# The stages install themselves into the export sets (sfrida_add_library);
# this file adds the two interface targets, the sets and the config files.
include(CMakePackageConfigHelpers)

set_target_properties(sfrida_planner PROPERTIES EXPORT_NAME planner)
set_target_properties(sfrida_sim PROPERTIES EXPORT_NAME sim)
install(TARGETS sfrida_planner sfrida_sim EXPORT sfridaTargets)

set(SFRIDA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sfrida)
install(EXPORT sfridaTargets NAMESPACE sfrida:: DESTINATION ${SFRIDA_INSTALL_CMAKEDIR})
if(SFRIDA_WITH_TORCH)
  install(EXPORT sfridaTorchTargets NAMESPACE sfrida:: DESTINATION ${SFRIDA_INSTALL_CMAKEDIR})
endif()

# Paths the config hands to consumers (sfrida_MODELS_DIR, sfrida_ASSETS_DIR),
# relative to the prefix, so an installed tree can be moved as a whole.
set(SFRIDA_INSTALL_MODELSDIR ${SFRIDA_INSTALL_DATADIR}/models)
set(SFRIDA_INSTALL_ASSETSDIR ${SFRIDA_INSTALL_DATADIR}/assets)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sfridaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sfridaConfig.cmake
  INSTALL_DESTINATION ${SFRIDA_INSTALL_CMAKEDIR}
  PATH_VARS SFRIDA_INSTALL_MODELSDIR SFRIDA_INSTALL_ASSETSDIR)
# 0.x: a new minor version may change the interfaces, so only the same
# major.minor satisfies a request (0.1 accepts 0.1.z, not 0.2).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sfridaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sfridaConfig.cmake ${PROJECT_BINARY_DIR}/sfridaConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/SfridaLinkDependencies.cmake
        DESTINATION ${SFRIDA_INSTALL_CMAKEDIR})
