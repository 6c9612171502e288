cmake_minimum_required(VERSION 3.22)
project(omninav VERSION 0.1.0 LANGUAGES CXX)

# No build type, optimisation or -march is forced here: presets (CMakePresets.json) choose them.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OMNINAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMNINAV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(OmninavHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs video videoio calib3d ccalib)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # PNG chunk CRCs (camera/image.cc)
find_package(JPEG REQUIRED)  # strict JPEG decoding (camera/image.cc)
find_package(Ceres 2.1 REQUIRED)
include(OmninavRos)

add_subdirectory(src)

# Rendered legs with ground truth, shared by the tests and the benchmarks (evaluation code).
if(OMNINAV_BUILD_TESTS OR OMNINAV_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()

if(OMNINAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(OMNINAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
