# A project of its own that uses an installed omninav:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<omninav's install prefix>
#   cmake --build build/consumer && build/consumer/omninav_consumer unproject default 100 200
cmake_minimum_required(VERSION 3.22)
project(omninav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(omninav 0.1 REQUIRED)

add_executable(omninav_consumer main.cc)
target_link_libraries(omninav_consumer PRIVATE omninav::camera omninav::pipeline)
