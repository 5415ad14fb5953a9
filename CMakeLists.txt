cmake_minimum_required(VERSION 3.20)
project(sfrida VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/SfridaOptions.cmake)
include(cmake/SfridaDependencies.cmake)
include(cmake/SfridaLibrary.cmake)

add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(apps)

if(SFRIDA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
