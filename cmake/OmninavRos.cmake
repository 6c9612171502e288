# ROS 1 (Debian 12's ros-core-dev and friends, installed by scripts/deps.sh). The ROS parts of
# omninav (src/ros: the navigator node, the simulator node; src/bag: reading recorded bags) are
# their own targets; the core libraries never link ROS. OMNINAV_WITH_ROS: AUTO builds them when
# the packages are found, ON requires them, OFF skips them.
set(OMNINAV_WITH_ROS AUTO CACHE STRING "Build the ROS 1 targets: AUTO, ON or OFF")
set_property(CACHE OMNINAV_WITH_ROS PROPERTY STRINGS AUTO ON OFF)
set(OMNINAV_HAVE_ROS FALSE)

if(NOT OMNINAV_WITH_ROS STREQUAL "OFF")
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(OMNINAV_ROSCPP IMPORTED_TARGET roscpp cv_bridge tf2_ros)
  endif()
  # rosbag_storage's pkg-config file requires pluginlib, which Debian ships without one; its
  # headers pull in pluginlib's, class_loader's, rcpputils', rcutils' and ament_index_cpp's.
  find_library(OMNINAV_ROSBAG_STORAGE_LIB rosbag_storage)
  find_library(OMNINAV_ROSLZ4_LIB roslz4)
  find_library(OMNINAV_CONSOLE_BRIDGE_LIB console_bridge)
  find_path(OMNINAV_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
  find_path(OMNINAV_CLASS_LOADER_INCLUDE class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
  find_path(OMNINAV_RCPPUTILS_INCLUDE rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
  find_path(OMNINAV_RCUTILS_INCLUDE rcutils/types.h PATH_SUFFIXES rcutils)
  find_path(OMNINAV_AMENT_INDEX_INCLUDE ament_index_cpp/get_package_prefix.hpp
            PATH_SUFFIXES ament_index_cpp)
  find_program(OMNINAV_ROSMASTER rosmaster)
  find_package(Boost COMPONENTS filesystem)
  set(rosbag_parts OMNINAV_ROSBAG_STORAGE_LIB OMNINAV_ROSLZ4_LIB OMNINAV_CONSOLE_BRIDGE_LIB
      OMNINAV_PLUGINLIB_INCLUDE OMNINAV_CLASS_LOADER_INCLUDE OMNINAV_RCPPUTILS_INCLUDE
      OMNINAV_RCUTILS_INCLUDE OMNINAV_AMENT_INDEX_INCLUDE OMNINAV_ROSMASTER)
  set(missing "")
  if(NOT OMNINAV_ROSCPP_FOUND)
    list(APPEND missing "roscpp/cv_bridge/tf2_ros (pkg-config)")
  endif()
  if(NOT Boost_FILESYSTEM_FOUND)
    list(APPEND missing "boost_filesystem")
  endif()
  foreach(part ${rosbag_parts})
    if(NOT ${part})
      list(APPEND missing ${part})
    endif()
  endforeach()

  if(missing STREQUAL "")
    set(OMNINAV_HAVE_ROS TRUE)
    add_library(omninav_ros_deps INTERFACE)  # roscpp, messages, cv_bridge, tf2
    # ROS headers are not ours to warn about.
    get_target_property(ros_includes PkgConfig::OMNINAV_ROSCPP INTERFACE_INCLUDE_DIRECTORIES)
    if(ros_includes)
      target_include_directories(omninav_ros_deps SYSTEM INTERFACE ${ros_includes})
    endif()
    target_link_libraries(omninav_ros_deps INTERFACE PkgConfig::OMNINAV_ROSCPP)
    add_library(omninav_rosbag_deps INTERFACE)  # reading and writing bags, without a master
    target_include_directories(omninav_rosbag_deps SYSTEM INTERFACE
      ${OMNINAV_PLUGINLIB_INCLUDE} ${OMNINAV_CLASS_LOADER_INCLUDE} ${OMNINAV_RCPPUTILS_INCLUDE}
      ${OMNINAV_RCUTILS_INCLUDE} ${OMNINAV_AMENT_INDEX_INCLUDE})
    target_link_libraries(omninav_rosbag_deps INTERFACE omninav_ros_deps
      ${OMNINAV_ROSBAG_STORAGE_LIB} ${OMNINAV_ROSLZ4_LIB} ${OMNINAV_CONSOLE_BRIDGE_LIB}
      Boost::filesystem)
    message(STATUS "omninav: building the ROS 1 targets")
  elseif(OMNINAV_WITH_ROS STREQUAL "ON")
    message(FATAL_ERROR "omninav: OMNINAV_WITH_ROS=ON but missing: ${missing} (scripts/deps.sh installs them)")
  else()
    message(STATUS "omninav: ROS 1 not found (missing: ${missing}); the ROS targets are skipped")
  endif()
endif()

# ROS 1's generated message headers use std::allocator<void>::rebind, which C++20 removed: the
# targets that include them are compiled as C++17 (omninav's headers they include are C++17-clean).
function(omninav_ros_target target)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17)
endfunction()
