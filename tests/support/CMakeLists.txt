# Test support: rendered legs with ground truth (links the simulator). For tests and benchmarks
# only, which are evaluation code: no target under src/ may link it.
add_library(omninav_testing STATIC rendered_leg.cc evaluation.cc)
target_include_directories(omninav_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(omninav_testing PUBLIC omninav::sim omninav::planes omninav::geometry opencv_imgcodecs opencv_imgproc omninav_warnings)
