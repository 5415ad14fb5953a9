# Every dependency comes from Debian's packages (scripts/setup.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect aruco)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx)
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which does not exist
# (the headers are in the multiarch folder): keep only the folders that do.
add_library(sfrida_pocketsphinx INTERFACE)
foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    target_include_directories(sfrida_pocketsphinx SYSTEM INTERFACE "${dir}")
  endif()
endforeach()
find_path(SPHINXBASE_INCLUDE_DIR sphinxbase/cmd_ln.h PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE} REQUIRED)
target_include_directories(sfrida_pocketsphinx SYSTEM INTERFACE "${SPHINXBASE_INCLUDE_DIR}" "${SPHINXBASE_INCLUDE_DIR}/sphinxbase")
target_link_libraries(sfrida_pocketsphinx INTERFACE ${POCKETSPHINX_LINK_LIBRARIES})
target_compile_definitions(sfrida_pocketsphinx INTERFACE
  SFRIDA_POCKETSPHINX_MODELDIR="${POCKETSPHINX_PREFIX}/share/pocketsphinx/model")
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(urdfdom REQUIRED)
find_package(ZLIB REQUIRED)  # checkpoint compression
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # sha256 of a run's inputs (provenance)

# Debian's libmujoco-dev ships a CMake package (target mujoco::mujoco).
find_package(mujoco 2.2 REQUIRED)

if(SFRIDA_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SFRIDA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# OpenCV and urdfdom ship variables, not targets: wrap each in one interface
# target whose headers are SYSTEM (their warnings are not ours).
add_library(sfrida_opencv INTERFACE)
target_include_directories(sfrida_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(sfrida_opencv INTERFACE ${OpenCV_LIBS})
add_library(sfrida_urdfdom INTERFACE)
target_include_directories(sfrida_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(sfrida_urdfdom INTERFACE ${urdfdom_LIBRARIES})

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
  add_library(sfrida_libtorch INTERFACE)
  target_include_directories(sfrida_libtorch SYSTEM INTERFACE ${TORCH_INCLUDE_DIRS})
  target_link_libraries(sfrida_libtorch INTERFACE ${TORCH_LIBRARIES})
  message(STATUS "sfrida: TorchScript plug-ins ON (libtorch ${Torch_VERSION})")
else()
  message(STATUS "sfrida: TorchScript plug-ins OFF")
endif()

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
