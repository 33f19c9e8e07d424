cmake_minimum_required(VERSION 3.18)
project(blocksim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BLOCKSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BLOCKSIM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(BLOCKSIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

# Warnings as errors on our own targets only.
add_library(blocksim_warnings INTERFACE)
target_compile_options(blocksim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror)
if(BLOCKSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(blocks)
add_subdirectory(examples)

if(BLOCKSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BLOCKSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
