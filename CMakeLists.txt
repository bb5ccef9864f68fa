cmake_minimum_required(VERSION 3.20)
project(shearperm VERSION 0.1.0 LANGUAGES CXX)

# Layout and module dependencies: docs/architecture.md (core <- voxel, lbm, dem <- micro <- upscale <- pipeline <- app).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(SHEARPERM_WITH_OPENVDB "Build the OpenVDB voxelizer cross-check" ON)
option(SHEARPERM_WITH_CGAL "Build the CGAL surface-area reference" ON)
option(SHEARPERM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHEARPERM_BUILD_BENCH "Build the Google Benchmark kernels" ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

# Debian's Python with its python3-* packages (numpy, scikit-image, matplotlib); the python3 first
# on PATH may be a separate install that does not see them.
set(SHEARPERM_PYTHON /usr/bin/python3 CACHE FILEPATH "Debian's python3, used by cross-check tests and the report")

add_compile_options(-Wall -Wextra -Wpedantic)

add_subdirectory(src/core)
add_subdirectory(voxel)
add_subdirectory(lbm)
add_subdirectory(src/dem)
add_subdirectory(src/micro)
add_subdirectory(src/upscale)
add_subdirectory(src/pipeline)
add_subdirectory(openfoam_case)
add_subdirectory(src/app)

if(SHEARPERM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SHEARPERM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
