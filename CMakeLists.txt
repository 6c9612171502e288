cmake_minimum_required(VERSION 3.22)
project(omninav VERSION 0.1.0 LANGUAGES CXX)

# No build type, optimisation or -march is forced here: presets (CMakePresets.json) choose them.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OMNINAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMNINAV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

# The Python module (python/) links the static libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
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
find_package(PNG REQUIRED)  # PNG read through by libpng before OpenCV decodes it (camera/image.cc)
find_package(Ceres 2.1 REQUIRED)
include(OmninavRos)

add_subdirectory(src)
include(OmninavInstall)

# The Python module (python/): pybind11 and the Python headers from Debian (scripts/deps.sh).
# OMNINAV_WITH_PYTHON: AUTO builds it when they are found, ON requires them, OFF skips it.
set(OMNINAV_WITH_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set(OMNINAV_HAVE_PYTHON FALSE)
if(NOT OMNINAV_WITH_PYTHON STREQUAL "OFF")
  # Debian's python3, where python3-numpy and python3-pytest are, not another on the PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    set(OMNINAV_HAVE_PYTHON TRUE)
    add_subdirectory(python)
  elseif(OMNINAV_WITH_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "omninav: OMNINAV_WITH_PYTHON=ON but pybind11 or the Python headers are "
                        "missing (scripts/deps.sh installs them)")
  else()
    message(STATUS "omninav: pybind11 or the Python headers not found; the Python module is skipped")
  endif()
endif()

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
