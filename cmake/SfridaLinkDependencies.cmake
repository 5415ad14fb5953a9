# The packages that the libraries' usage requirements name, and the imported
# targets made for those that ship variables instead of targets (OpenCV,
# urdfdom, PocketSphinx, libtorch). Included twice, by the build
# (cmake/SfridaDependencies.cmake) and by the installed sfridaConfig.cmake, so
# an installed library's link interface resolves the same names against the
# consumer's own packages (docs/architecture.md#using-sfrida-from-cmake).
#
# In the build a missing package stops the configure; in a consumer
# (sfrida_link_for_consumer set by sfridaConfig.cmake) it ends
# find_package(sfrida) with sfrida_FOUND FALSE and a message naming it.
# sfrida_link_torch: also libtorch (the build: SFRIDA_WITH_TORCH; a consumer:
# the torch component).

# A package that failed: stop the build, or end find_package(sfrida) (return()
# in a macro leaves the file that called it: this one).
macro(sfrida_link_fail what)
  if(sfrida_link_for_consumer)
    set(sfrida_NOT_FOUND_MESSAGE "sfrida could not be found because ${what} could not be found.")
    set(sfrida_FOUND FALSE)
    return()
  endif()
  message(FATAL_ERROR "sfrida needs ${what} (scripts/setup.sh installs it)")
endmacro()

macro(sfrida_link_package package)
  if(sfrida_link_for_consumer)
    find_dependency(${package} ${ARGN})  # sets sfrida_FOUND FALSE and returns when it fails
  else()
    find_package(${package} ${ARGN} REQUIRED)
  endif()
endmacro()

macro(sfrida_link_pkgconfig prefix module)
  pkg_check_modules(${prefix} QUIET ${ARGN} ${module})
  if(NOT ${prefix}_FOUND)
    sfrida_link_fail("pkg-config module ${module}")
  endif()
endmacro()

include(CMakeFindDependencyMacro)

sfrida_link_package(Threads)
sfrida_link_package(Eigen3 3.3 NO_MODULE)
sfrida_link_package(nlohmann_json 3.10)
sfrida_link_package(OpenCV COMPONENTS core imgproc imgcodecs videoio objdetect aruco)
sfrida_link_package(urdfdom)
sfrida_link_package(ZLIB)  # the twin's checkpoints
# Debian's libmujoco-dev ships a CMake package (target mujoco::mujoco).
sfrida_link_package(mujoco 2.2)
sfrida_link_package(PkgConfig)
sfrida_link_pkgconfig(SNDFILE sndfile IMPORTED_TARGET)
sfrida_link_pkgconfig(FFTW3 fftw3 IMPORTED_TARGET)
sfrida_link_pkgconfig(SAMPLERATE samplerate IMPORTED_TARGET)
sfrida_link_pkgconfig(OSMESA osmesa IMPORTED_TARGET)
sfrida_link_pkgconfig(POCKETSPHINX pocketsphinx)
find_path(SPHINXBASE_INCLUDE_DIR sphinxbase/cmd_ln.h PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE})
if(NOT SPHINXBASE_INCLUDE_DIR)
  sfrida_link_fail("the sphinxbase headers (sphinxbase/cmd_ln.h)")
endif()

# Imported, so that an exported library names them and a consumer gets them
# from this file; their headers are SYSTEM (their warnings are not ours).
# A second find_package(sfrida) in the same folder finds them made.
function(sfrida_imported_package name includes libraries)
  if(NOT TARGET ${name})
    add_library(${name} INTERFACE IMPORTED)
    target_include_directories(${name} SYSTEM INTERFACE ${includes})
    target_link_libraries(${name} INTERFACE ${libraries})
  endif()
endfunction()
sfrida_imported_package(sfrida_opencv "${OpenCV_INCLUDE_DIRS}" "${OpenCV_LIBS}")
sfrida_imported_package(sfrida_urdfdom "${urdfdom_INCLUDE_DIRS}" "${urdfdom_LIBRARIES}")
if(NOT TARGET sfrida_pocketsphinx)
  add_library(sfrida_pocketsphinx INTERFACE IMPORTED)
  # Debian's pocketsphinx.pc names /usr/include/sphinxbase, which does not exist
  # (the headers are in the multiarch folder): keep only the folders that do.
  foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
    if(EXISTS "${dir}")
      target_include_directories(sfrida_pocketsphinx SYSTEM INTERFACE "${dir}")
    endif()
  endforeach()
  target_include_directories(sfrida_pocketsphinx SYSTEM INTERFACE "${SPHINXBASE_INCLUDE_DIR}"
                             "${SPHINXBASE_INCLUDE_DIR}/sphinxbase")
  target_link_libraries(sfrida_pocketsphinx INTERFACE ${POCKETSPHINX_LINK_LIBRARIES})
  target_compile_definitions(sfrida_pocketsphinx INTERFACE
    SFRIDA_POCKETSPHINX_MODELDIR="${POCKETSPHINX_PREFIX}/share/pocketsphinx/model")
endif()

if(sfrida_link_torch)
  if(NOT Torch_FOUND)  # the build has looked for it already (SFRIDA_WITH_TORCH's default)
    sfrida_link_package(Torch)
  endif()
  sfrida_imported_package(sfrida_libtorch "${TORCH_INCLUDE_DIRS}" "${TORCH_LIBRARIES}")
endif()
