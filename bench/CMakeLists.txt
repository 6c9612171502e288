add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE omninav::sim benchmark::benchmark omninav_warnings)

# Relative pose: omninav's 8-point RANSAC (+ two-view BA) against OpenGV's, on the same data.
find_package(opengv REQUIRED)
add_executable(relpose_bench relpose_bench.cc)
target_link_libraries(relpose_bench PRIVATE
  omninav::sim omninav::tracking omninav::geometry omninav::motion omninav::camera opengv
  Threads::Threads omninav_warnings)
# OpenGV's headers are not warning-clean; keep them out of the project's zero-warning build.
get_target_property(opengv_includes opengv INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(relpose_bench SYSTEM PRIVATE ${opengv_includes})

add_executable(edges_bench edges_bench.cc)
target_link_libraries(edges_bench PRIVATE omninav::pipeline omninav::sim benchmark::benchmark omninav_warnings)

# [Textureless-Nav] Fig. 10 in simulation: floor-wall boundary edge points vs. driving angle (CSV + PNG).
add_executable(edge_angle_study edge_angle_study.cc)
target_link_libraries(edge_angle_study PRIVATE
  omninav::pipeline omninav::sim opencv_imgcodecs opencv_imgproc omninav_warnings)

add_executable(planes_bench planes_bench.cc)
target_link_libraries(planes_bench PRIVATE omninav::planes omninav::navigation benchmark::benchmark omninav_warnings)

# Issue 11's motion figures: rendered legs of several cameras and scenarios through process_leg,
# judged against the ground truth (omninav_testing). Markdown tables, --csv one row per leg.
add_executable(motion_study motion_study.cc)
target_link_libraries(motion_study PRIVATE
  omninav::pipeline omninav_testing OpenMP::OpenMP_CXX Threads::Threads omninav_warnings)
target_compile_definitions(motion_study PRIVATE OMNINAV_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The grid planner on a building floor's occupancy grid (the stop's latency budget).
add_executable(planner_bench planner_bench.cc)
target_link_libraries(planner_bench PRIVATE omninav::navigation benchmark::benchmark omninav_warnings)
