cmake_minimum_required(VERSION 3.20)
project(sfrida VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# `cmake --install`: the program in bin/, models/ and assets/ in share/sfrida/
# (docs/cli.md#install), where the program finds its models; the libraries
# in lib/, their headers in include/ and the CMake package in lib/cmake/sfrida/
# (cmake/SfridaPackage.cmake, docs/architecture.md#using-sfrida-from-cmake).
include(GNUInstallDirs)
set(SFRIDA_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/sfrida)

include(cmake/SfridaOptions.cmake)
include(cmake/SfridaDependencies.cmake)
include(cmake/SfridaLibrary.cmake)

add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(apps)
if(SFRIDA_WITH_PYTHON)
  add_subdirectory(python)
endif()

install(TARGETS sfrida RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY models/ DESTINATION ${SFRIDA_INSTALL_DATADIR}/models)
install(DIRECTORY assets/ DESTINATION ${SFRIDA_INSTALL_DATADIR}/assets)
include(cmake/SfridaPackage.cmake)

if(SFRIDA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SFRIDA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
