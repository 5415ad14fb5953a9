# Every dependency comes from Debian's packages (scripts/setup.sh installs them).
# What the libraries link (and so what an installed sfrida's consumers need)
# is found in cmake/SfridaLinkDependencies.cmake, shared with sfridaConfig.cmake;
# here the rest: the program's, the tests' and the optional parts' packages.
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # sha256 of a run's inputs (provenance, apps/ only)

if(SFRIDA_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SFRIDA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# libtorch (Debian's libtorch-dev, CPU) for the TorchScript plug-ins
# (planner/torch_guidance, docs/plugins.md). Optional: ON when found.
if(NOT DEFINED SFRIDA_WITH_TORCH OR SFRIDA_WITH_TORCH)
  find_package(Torch QUIET)
endif()
option(SFRIDA_WITH_TORCH "Build the TorchScript plug-ins (needs libtorch-dev)" ${Torch_FOUND})
if(SFRIDA_WITH_TORCH)
  if(NOT Torch_FOUND)
    message(FATAL_ERROR "SFRIDA_WITH_TORCH=ON but libtorch was not found (apt-get install libtorch-dev)")
  endif()
  message(STATUS "sfrida: TorchScript plug-ins ON (libtorch ${Torch_VERSION})")
else()
  message(STATUS "sfrida: TorchScript plug-ins OFF")
endif()

set(sfrida_link_for_consumer FALSE)
set(sfrida_link_torch ${SFRIDA_WITH_TORCH})
include(${CMAKE_CURRENT_LIST_DIR}/SfridaLinkDependencies.cmake)

# The Python module (python/, docs/python.md): pybind11 for Debian's python3.
# Optional: ON when pybind11 is found. It makes the planner's libraries
# position-independent (a Python module is a shared object).
set(SFRIDA_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Debian's python3 (python3-torch, -numpy, -pytest)")
if(NOT DEFINED SFRIDA_WITH_PYTHON OR SFRIDA_WITH_PYTHON)
  set(PYTHON_EXECUTABLE ${SFRIDA_SYSTEM_PYTHON})
  find_package(pybind11 CONFIG QUIET)
endif()
option(SFRIDA_WITH_PYTHON "Build the sfrida Python module (needs pybind11-dev)" ${pybind11_FOUND})
if(SFRIDA_WITH_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "SFRIDA_WITH_PYTHON=ON but pybind11 was not found (apt-get install pybind11-dev)")
endif()
message(STATUS "sfrida: Python module ${SFRIDA_WITH_PYTHON}")
