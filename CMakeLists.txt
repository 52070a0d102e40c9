cmake_minimum_required(VERSION 3.25)
project(softao VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "CPU tile rasterizer with screen-space and ray-traced ambient occlusion")
# Before 1.0 a minor version may change the API and ABI (0.2: GBuffer's normals became 32-bit
# codes), so the libraries' SONAME and the package's version compatibility follow major.minor.
set(SOFTAO_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SOFTAO_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SOFTAO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SOFTAO_WITH_EMBREE "Build ray-traced reference AO when Embree 3 is found" ON)
option(SOFTAO_WITH_SDL2 "Build the interactive viewer when SDL2 is found" ON)
option(SOFTAO_WERROR "Treat warnings as errors" OFF)
option(SOFTAO_FUZZ "Build the libFuzzer targets tests/fuzz/fuzz_* (clang only)" OFF)
option(SOFTAO_SKIP_LARGE_TESTS "Leave out the largest-image test cases (sanitizer builds)" OFF)

include(cmake/SoftaoWarnings.cmake)
include(cmake/SoftaoSanitizers.cmake)
if(SOFTAO_FUZZ)  # coverage for libFuzzer on every target, so the parser (tinygltf) is instrumented
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
include(cmake/SoftaoKernels.cmake)

find_package(Threads REQUIRED)
find_package(glm REQUIRED CONFIG)

add_subdirectory(raster)
add_subdirectory(ao)
add_subdirectory(viewer)
add_subdirectory(examples/embed)

if(SOFTAO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOFTAO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(cmake/SoftaoInstall.cmake)
