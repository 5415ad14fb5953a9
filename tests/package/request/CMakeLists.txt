# find_package(sfrida) with the version and components package_test asks for
# (-DREQUEST_VERSION=..., -DREQUEST_COMPONENTS=...): a request the installed
# package cannot meet must fail the configure with a message that says why.
cmake_minimum_required(VERSION 3.20)
project(sfrida_request LANGUAGES CXX)
if(REQUEST_COMPONENTS)
  find_package(sfrida ${REQUEST_VERSION} REQUIRED COMPONENTS ${REQUEST_COMPONENTS})
else()
  find_package(sfrida ${REQUEST_VERSION} REQUIRED)
endif()
foreach(component IN LISTS REQUEST_COMPONENTS)
  if(NOT TARGET sfrida::${component})
    message(FATAL_ERROR "find_package(sfrida COMPONENTS ${component}) succeeded without target sfrida::${component}")
  endif()
endforeach()
message(STATUS "sfrida ${sfrida_VERSION} found: ${sfrida_DIR}")
