<?xml version="1.0"?>
<!-- The omninav ROS 1 package, as roslaunch and rospack see it: the build creates it in
     <build>/ros/omninav with this file, the launch files and the node executables
     (source <build>/ros/setup.bash to put it on ROS_PACKAGE_PATH). -->
<package format="2">
  <name>omninav</name>
  <version>0.1.0</version>
  <description>Navigation of a mobile robot with one omnidirectional camera in textureless
    indoor spaces: the omninav_ros navigator node and the omninav_sim_ros simulated robot.</description>
  <maintainer email="omninav@example.org">omninav developers</maintainer>
  <license>unspecified</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>tf2_ros</depend>
</package>
