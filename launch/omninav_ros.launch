<!-- The omninav navigator on a robot (docs/reference/ros.md):
       source build/release/ros/setup.bash
       roslaunch omninav omninav_ros.launch calib:=my_camera.yaml image_topic:=/camera/image_raw
     It subscribes the camera and the odometry, publishes cmd_vel, and per stop its point clouds,
     markers (RViz), the stop record (JSON) and its status under /omninav_ros/. -->
<launch>
  <arg name="calib" default="default" doc="calibration YAML file or built-in name"/>
  <arg name="image_topic" default="camera/image"/>
  <arg name="compressed" default="false" doc="the image topic is sensor_msgs/CompressedImage"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="leg_length_m" default="1.25"/>
  <arg name="images_per_leg" default="10"/>
  <arg name="strategy" default="sectors" doc="sectors or lines"/>
  <arg name="range_m" default="2.0"/>
  <arg name="robot_radius_m" default="0.25"/>
  <arg name="linear_speed_mps" default="0.4"/>
  <arg name="angular_speed_dps" default="60.0"/>
  <arg name="image_timeout_s" default="0.5" doc="no image for this long: the robot stops"/>
  <arg name="odometry_timeout_s" default="0.5"/>
  <arg name="max_stops" default="0" doc="0: until stopped"/>
  <arg name="method" default="full" doc="full or seeds (the papers' method)"/>
  <arg name="options" default=""
       doc="an options file (omninav options --yaml), loaded as the node's private parameters"/>

  <node pkg="omninav" type="omninav_ros" name="omninav_ros" output="screen">
    <param name="calib" value="$(arg calib)"/>
    <param name="image_topic" value="$(arg image_topic)"/>
    <param name="compressed" value="$(arg compressed)"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
    <param name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <param name="leg_length_m" value="$(arg leg_length_m)"/>
    <param name="images_per_leg" value="$(arg images_per_leg)"/>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="range_m" value="$(arg range_m)"/>
    <param name="robot_radius_m" value="$(arg robot_radius_m)"/>
    <param name="linear_speed_mps" value="$(arg linear_speed_mps)"/>
    <param name="angular_speed_dps" value="$(arg angular_speed_dps)"/>
    <param name="image_timeout_s" value="$(arg image_timeout_s)"/>
    <param name="odometry_timeout_s" value="$(arg odometry_timeout_s)"/>
    <param name="max_stops" value="$(arg max_stops)"/>
    <param name="method" value="$(arg method)"/>
    <rosparam if="$(eval arg('options') != '')" command="load" file="$(arg options)"/>
  </node>
</launch>
