# Build options shared by every target of the project.
option(SFRIDA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SFRIDA_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(SFRIDA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SFRIDA_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SFRIDA_FUZZ "Build the libFuzzer targets (tests/fuzz; needs clang: scripts/fuzz.sh)" OFF)

add_library(sfrida_warnings INTERFACE)
target_compile_options(sfrida_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(SFRIDA_WERROR)
  target_compile_options(sfrida_warnings INTERFACE -Werror)
endif()
if(SFRIDA_SANITIZE)
  target_compile_options(sfrida_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(sfrida_warnings INTERFACE -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's flow analysis sees ASan's instrumentation as uninitialised reads
    # inside libstdc++ (std::regex's NFA, std::function moves) and -Werror then
    # stops the build; the Release build keeps the warning.
    target_compile_options(sfrida_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(SFRIDA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SFRIDA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  # Coverage for the fuzzer in every stage it links (the fuzz targets add -fsanitize=fuzzer).
  target_compile_options(sfrida_warnings INTERFACE -fsanitize=fuzzer-no-link)
  target_link_options(sfrida_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()
# Floating-point results must not depend on contraction choices: byte-identical outputs.
# -fno-trapping-math changes no result (the program never traps on a floating-point
# exception); it lets the compiler turn chained selections such as a clamp into
# vector blends (sfrida/core/exp_reproducible.hpp in a loop).
target_compile_options(sfrida_warnings INTERFACE -ffp-contract=off -fno-trapping-math)
