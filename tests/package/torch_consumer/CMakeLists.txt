# The optional part of an installed sfrida: find_package(sfrida COMPONENTS
# torch) and a program on sfrida::torch (package_test builds it when the
# plug-ins were built; docs/architecture.md#using-sfrida-from-cmake).
cmake_minimum_required(VERSION 3.20)
project(sfrida_torch_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(sfrida 0.1 REQUIRED COMPONENTS torch)

add_executable(sfrida_torch_consumer main.cpp)
target_compile_options(sfrida_torch_consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(sfrida_torch_consumer PRIVATE sfrida::torch)
