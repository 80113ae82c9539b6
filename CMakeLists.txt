cmake_minimum_required(VERSION 3.22)
project(shipland VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SHIPLAND_BUILD_TESTS "Build the test suite" ON)
option(SHIPLAND_BUILD_BENCHMARKS "Build the benchmarks" ON)
# Sanitizers for the whole build: "address,undefined" or "thread" (empty: none).
set(SHIPLAND_SANITIZE "" CACHE STRING "sanitizers to build with: address,undefined or thread")
if(SHIPLAND_SANITIZE)
  if(NOT SHIPLAND_SANITIZE MATCHES "^(address|undefined|address,undefined|undefined,address|thread)$")
    message(FATAL_ERROR "SHIPLAND_SANITIZE=${SHIPLAND_SANITIZE}: allowed are address, undefined, "
                        "address,undefined and thread")
  endif()
  add_compile_options(-fsanitize=${SHIPLAND_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${SHIPLAND_SANITIZE})
  if(SHIPLAND_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

# Fuzz targets (tests/fuzz, tools/fuzz.sh): clang's libFuzzer with ASan and UBSan; every library
# is instrumented for coverage.
option(SHIPLAND_FUZZ "build the libFuzzer targets (needs clang)" OFF)
if(SHIPLAND_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SHIPLAND_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(fmt 9 REQUIRED)  # trajectory.csv's shortest round-trip reals (Dragonbox)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ShiplandIdl)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(components)
add_subdirectory(tools)

if(SHIPLAND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Always: shipland_pingpong serves `shipland bench`; the Google Benchmark figures only with
# SHIPLAND_BUILD_BENCHMARKS.
add_subdirectory(benchmarks)
include(ShiplandInstall)
