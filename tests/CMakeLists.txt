include(GoogleTest)
# Labels (one per test): unit (seconds), unit_asan (unit tests of the modules below the pipeline
# and the fuzz cases, which CI also runs under the sanitizers: scripts/asan.sh; `ctest -L unit`
# selects both), scenario (rendered legs and runs, minutes in all).
# Real catadioptric images made by others (docs/reference/real-images.md): not in the repository; tests
# that need them fail loudly when the folder is missing.
if(NOT DEFINED OMNINAV_REALDATA_DIR)
  set(OMNINAV_REALDATA_DIR "${PROJECT_SOURCE_DIR}/../shared/realdata")
  if(NOT EXISTS "${OMNINAV_REALDATA_DIR}" AND EXISTS "/work/shared/realdata")
    set(OMNINAV_REALDATA_DIR "/work/shared/realdata")
  endif()
endif()
# Header-only helpers shared by the tests (no simulator).
add_library(omninav_test_util INTERFACE)
target_include_directories(omninav_test_util INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(omninav_test_util INTERFACE omninav::common GTest::gtest)
omninav_add_test(common_test SOURCES common/yaml_util_test.cc common/text_parse_test.cc common/stats_test.cc
                              common/atomic_write_test.cc
                              common/options_test.cc
  DEPS omninav::common LABELS unit_asan)
omninav_add_test(camera_test SOURCES camera/hyperboloid_model_test.cc camera/calibration_test.cc
                              camera/camera_models_test.cc camera/camera_model_contract_test.cc
                              camera/foreign_calibration_test.cc camera/image_test.cc
  DEPS omninav::camera omninav_test_util opencv_ccalib opencv_imgcodecs opencv_imgproc Ceres::ceres
       ZLIB::ZLIB
  LABELS unit_asan)
omninav_add_test(sim_test SOURCES sim/world_io_test.cc sim/world_generator_test.cc sim/renderer_test.cc sim/robot_test.cc
                           sim/faults_test.cc
  DEPS omninav::sim omninav_test_util LABELS unit_asan)
omninav_add_test(tracker_test SOURCES tracking/tracker_test.cc
  DEPS omninav::tracking omninav::sim LABELS unit_asan)
omninav_add_test(render_conditions_test SOURCES sim/render_conditions_test.cc
  DEPS omninav::sim omninav_test_util opencv_imgproc LABELS unit_asan)
omninav_add_test(camera_cli_test SOURCES app/camera_cli_test.cc
  DEPS omninav::app opencv_ccalib LABELS unit)
omninav_add_test(app_test SOURCES app/cli_test.cc
  DEPS omninav::app opencv_imgcodecs opencv_videoio LABELS unit)
target_compile_definitions(app_test PRIVATE OMNINAV_HAVE_ROS=$<BOOL:${OMNINAV_HAVE_ROS}>)
omninav_add_test(inspect_test SOURCES app/inspect_test.cc
  DEPS omninav::app omninav_test_util opencv_imgcodecs LABELS unit)

# omninav_testing (rendered legs with ground truth): tests/support, added by the top level.

omninav_add_test(motion_test SOURCES motion/leg_motion_test.cc
  DEPS omninav::motion omninav_testing LABELS scenario)
omninav_add_test(geometry_test SOURCES geometry/essential_test.cc geometry/planar_motion_test.cc
  geometry/rigid3_test.cc
  DEPS omninav::geometry omninav_test_util LABELS unit_asan)
omninav_add_test(bundle_adjustment_test SOURCES motion/bundle_adjustment_test.cc
  DEPS omninav::motion LABELS unit)
omninav_add_test(leg_motion_steps_test SOURCES motion/leg_motion_steps_test.cc
  DEPS omninav::motion omninav_test_util LABELS unit)
find_package(opengv REQUIRED)
omninav_add_test(opengv_reference_test SOURCES geometry/opengv_reference_test.cc
  DEPS omninav::geometry omninav_test_util opengv LABELS unit)
get_target_property(opengv_includes opengv INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(opengv_reference_test SYSTEM PRIVATE ${opengv_includes})
omninav_add_test(canny_test SOURCES edges/canny_test.cc
  DEPS omninav::edges opencv_imgproc LABELS unit_asan)
omninav_add_test(edge_steps_test SOURCES edges/edge_steps_test.cc
  DEPS omninav::edges LABELS unit_asan)
omninav_add_test(edges_test SOURCES edges/edge_points_test.cc edges/edge_stream_test.cc
  edges/floor_boundary_test.cc edges/floor_reflections_test.cc
  DEPS omninav::edges omninav::motion omninav_testing LABELS scenario)
omninav_add_test(places_test SOURCES places/place_descriptor_test.cc places/place_memory_test.cc
  places/place_verification_test.cc
  DEPS omninav::navigator omninav::sim omninav_testing LABELS scenario)
omninav_add_test(planes_test SOURCES planes/plane_reconstruction_test.cc
  DEPS omninav::pipeline omninav_testing LABELS scenario)
omninav_add_test(navigation_test SOURCES navigation/frontiers_test.cc navigation/grid_planner_test.cc
  navigation/heading_decision_test.cc navigation/local_path_test.cc
  navigation/occupancy_grid_test.cc navigation/pose_graph_test.cc navigation/unvisited_test.cc navigation/way_on_test.cc
  DEPS omninav::navigation omninav_test_util LABELS unit_asan)
omninav_add_test(process_leg_test SOURCES pipeline/process_leg_test.cc
  DEPS omninav::pipeline LABELS unit)
omninav_add_test(decision_scenarios_test SOURCES planes/decision_scenarios_test.cc
  DEPS omninav::pipeline omninav_testing LABELS scenario)
omninav_add_test(sim_run_test SOURCES report/sim_run_test.cc
  DEPS omninav::report LABELS scenario)
omninav_add_test(evaluation_test SOURCES report/evaluation_test.cc report/top_view_test.cc
  report/run_report_test.cc report/run_outputs_test.cc
  report/bar_chart_test.cc report/exploration_judge_test.cc
  DEPS omninav::report omninav_test_util nlohmann_json::nlohmann_json opencv_imgcodecs LABELS unit)
omninav_add_test(calibrate_test SOURCES calibrate/calibrate_test.cc
  DEPS omninav::calibrate omninav::app omninav_test_util opencv_ccalib opencv_imgcodecs opencv_imgproc
  LABELS scenario)

omninav_add_test(floor_check_test SOURCES pipeline/floor_check_test.cc pipeline/swept_body_test.cc
  DEPS omninav::pipeline LABELS unit)
omninav_add_test(drive_legs_test SOURCES pipeline/drive_legs_test.cc
  DEPS omninav::pipeline LABELS unit)
if(OMNINAV_HAVE_ROS)
  # Writes bags with the rosbag API; C++17 as every target including ROS 1 messages (src/bag).
  omninav_add_test(process_bag_test SOURCES bag/process_bag_test.cc
    DEPS omninav::app omninav_testing omninav_rosbag_deps opencv_imgcodecs opencv_imgproc
    LABELS unit)
  omninav_ros_target(process_bag_test)
endif()
omninav_add_test(goal_heading_test SOURCES navigator/goal_heading_test.cc
  DEPS omninav::navigator LABELS unit)
omninav_add_test(navigator_test SOURCES navigator/navigator_test.cc navigator/stop_record_json_test.cc
  navigator/fused_cloud_test.cc navigator/heading_rules_test.cc navigator/toy_rule_test.cc
  navigator/method_test.cc navigator/moving_obstacles_test.cc navigator/raised_edges_test.cc
  navigator/path_check_test.cc
  DEPS omninav::navigator LABELS unit)

# The code style of docs/reference/building.md (scripts/check_format.sh; clang-format from scripts/deps.sh).
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
# Every field of a declared options struct is an option (omninav options is complete).
add_test(NAME options_check COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_options.py
                                    ${PROJECT_SOURCE_DIR}/src)
set_tests_properties(options_check PROPERTIES LABELS unit)
set_tests_properties(format_check PROPERTIES LABELS unit)

# Deterministic mutation fuzzing of the input parsers (tests/fuzz/fuzz_inputs.cc): a bounded
# number of cases per parser, in every build; under the asan preset with the sanitizers.
add_executable(fuzz_inputs fuzz/fuzz_inputs.cc)
target_link_libraries(fuzz_inputs PRIVATE omninav::sim omninav::camera CLI11::CLI11
                                          opencv_imgcodecs omninav_warnings)
# omninav_add_fuzz_test(<target> <cases> <driver arguments>...): a calibration case builds a whole
# camera (its domain mask, about 40 ms), so those targets run fewer cases.
function(omninav_add_fuzz_test target cases)
  add_test(NAME fuzz_${target} COMMAND fuzz_inputs --target ${target} --cases ${cases} ${ARGN})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS "unit_asan;fuzz")
endfunction()
set(S ${PROJECT_SOURCE_DIR})
omninav_add_fuzz_test(world 1500 --seed-file ${S}/worlds/corner.yaml ${S}/worlds/corridor_20m.yaml
  ${S}/bench/worlds/t_junction.yaml ${S}/tests/data/closed_room.yaml)
# The same worlds with only their numbers changed: most stay valid and are rendered (1 in 5).
add_test(NAME fuzz_world_numbers
         COMMAND fuzz_inputs --target world --numbers-only --cases 600 --render-every 5
                 --seed-file ${S}/worlds/corner.yaml ${S}/tests/data/closed_room.yaml)
set_tests_properties(fuzz_world_numbers PROPERTIES LABELS "unit_asan;fuzz")
omninav_add_fuzz_test(calibration 400 --seed-file ${S}/calib/default.yaml ${S}/calib/mei_640x480.yaml
  ${S}/calib/ocam_1024x768.yaml ${S}/tests/fuzz/corpus/opencv_omnidir.yaml)
omninav_add_fuzz_test(ocam 200 --seed-file ${S}/tests/data/ocam/calib_results.txt)
omninav_add_fuzz_test(poses 1500 --seed-file ${S}/tests/fuzz/corpus/poses.csv)
omninav_add_fuzz_test(image 1500)
# The output commit under injected failures (a writer failing or throwing, a directory where a file
# goes, a file-size limit as a full disk): all the new files or all the earlier ones.
omninav_add_fuzz_test(commit 400)

# The CLI's flags (fuzz_flags: the same driver linking the CLI, so not in the asan preset's build).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_executable(fuzz_flags fuzz/fuzz_inputs.cc)
  target_compile_definitions(fuzz_flags PRIVATE OMNINAV_FUZZ_FLAGS=1)
  target_link_libraries(fuzz_flags PRIVATE omninav::app omninav::sim omninav::camera CLI11::CLI11
                                           opencv_imgcodecs omninav_warnings)
  file(GLOB flag_seeds ${S}/tests/fuzz/corpus/flags/*.txt)
  add_test(NAME fuzz_flags COMMAND fuzz_flags --target flags --cases 1500 --case-timeout 30
                                   --seed-file ${flag_seeds})
  set_tests_properties(fuzz_flags PROPERTIES LABELS fuzz)
endif()

# Recorded bags (fuzz_bags: the same driver with the bag reader; C++17, it writes its seed bags
# with the rosbag API).
set(fuzz_extra fuzz_inputs)
if(OMNINAV_HAVE_ROS)
  add_executable(fuzz_bags fuzz/fuzz_inputs.cc fuzz/bag_seeds.cc)
  target_compile_definitions(fuzz_bags PRIVATE OMNINAV_FUZZ_BAGS=1)
  target_link_libraries(fuzz_bags PRIVATE omninav::bag omninav::sim omninav::camera CLI11::CLI11
                                          opencv_imgcodecs omninav_rosbag_deps omninav_warnings)
  omninav_ros_target(fuzz_bags)
  add_test(NAME fuzz_bag COMMAND fuzz_bags --target bag --cases 300)
  set_tests_properties(fuzz_bag PROPERTIES LABELS "unit_asan;fuzz")
  list(APPEND fuzz_extra fuzz_bags)
endif()
omninav_add_label_target(unit_asan EXTRA ${fuzz_extra})
omninav_add_label_target(unit EXTRA ${fuzz_extra})

# ROS 1 (label ros): the navigator and the simulator nodes on a private rosmaster, through
# scripts/ros-sim.sh, as a user runs them.
if(OMNINAV_HAVE_ROS)
  set(sim_ros_test ${PROJECT_SOURCE_DIR}/tests/ros/sim_ros_test.sh)
  foreach(world corridor_20m corner)
    add_test(NAME RosSim.ReachesTheGoal.${world} COMMAND ${sim_ros_test} goal ${world})
    list(APPEND ros_tests RosSim.ReachesTheGoal.${world})
  endforeach()
  add_test(NAME RosSim.CameraDiesMidLegTheRobotStops COMMAND ${sim_ros_test} camera_dies)
  list(APPEND ros_tests RosSim.CameraDiesMidLegTheRobotStops)
  add_test(NAME RosSim.LaunchFilesFindTheNodes COMMAND ${sim_ros_test} launch_files)
  list(APPEND ros_tests RosSim.LaunchFilesFindTheNodes)
  set_tests_properties(${ros_tests} PROPERTIES LABELS ros TIMEOUT 600
                       ENVIRONMENT OMNINAV_BUILD_DIR=${CMAKE_BINARY_DIR})
  omninav_add_test(ros_bridge_test SOURCES ros/ros_bridge_test.cc
    DEPS omninav::ros_bridge opencv_imgcodecs opencv_imgproc LABELS unit)
  omninav_ros_target(ros_bridge_test)
  # RosRobot against a fake base, on a rosmaster of its own (seconds).
  omninav_add_test(ros_robot_test SOURCES ros/ros_robot_test.cc
    DEPS omninav::ros_nav LABELS ros)
  omninav_ros_target(ros_robot_test)
endif()

# omninav used from outside the tree (docs/reference/library.md): the installed CMake package
# consumed by examples/consumer, and the Python module under pytest.
add_test(NAME Install.ConsumerProjectFindsThePackage
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install/consumer_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.ConsumerProjectFindsThePackage PROPERTIES LABELS scenario TIMEOUT 900)
if(OMNINAV_HAVE_PYTHON)
  add_test(NAME Python.Pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.Pytest PROPERTIES LABELS scenario TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMNINAV_CLI=$<TARGET_FILE:omninav>")
endif()
# report.html in headless Chromium (Debian's chromium, scripts/deps.sh), read back through the
# Python module.
if(OMNINAV_HAVE_PYTHON)
  find_program(OMNINAV_CHROMIUM NAMES chromium chromium-browser)
  add_test(NAME Report.OpensInTheBrowser
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/report/test_report_html.py)
  set_tests_properties(Report.OpensInTheBrowser PROPERTIES LABELS scenario TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMNINAV_CLI=$<TARGET_FILE:omninav>;CHROMIUM=${OMNINAV_CHROMIUM}")
endif()
# SIGINT and SIGTERM while a command writes (common/atomic_write.h, remove_outputs_on_signals).
add_test(NAME Cli.InterruptedCommandLeavesNoTrace
         COMMAND ${PROJECT_SOURCE_DIR}/tests/app/signal_test.sh $<TARGET_FILE:omninav>)
set_tests_properties(Cli.InterruptedCommandLeavesNoTrace PROPERTIES LABELS scenario TIMEOUT 300)
