# Build options shared by every target of the project.
option(SFRIDA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SFRIDA_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(SFRIDA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SFRIDA_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_library(sfrida_warnings INTERFACE)
target_compile_options(sfrida_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(SFRIDA_WERROR)
  target_compile_options(sfrida_warnings INTERFACE -Werror)
endif()
if(SFRIDA_SANITIZE)
  target_compile_options(sfrida_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(sfrida_warnings INTERFACE -fsanitize=address,undefined)
endif()
# Floating-point results must not depend on contraction choices: byte-identical outputs.
target_compile_options(sfrida_warnings INTERFACE -ffp-contract=off)
