<!-- The whole robot in simulation: the built-in simulator as a ROS robot and the navigator,
     on simulation time (docs/reference/ros.md). scripts/ros-sim.sh does the same on a private master and
     collects run.json; this launch file is for watching it in RViz:
       source build/release/ros/setup.bash
       roslaunch omninav sim_robot.launch world:=corner out:=/tmp/ros-run -->
<launch>
  <arg name="world" default="corridor_20m"/>
  <arg name="calib" default="default"/>
  <arg name="seed" default="0"/>
  <arg name="speedup" default="1.0" doc="simulation seconds per wall-clock second"/>
  <arg name="out" default="" doc="run.json goes here at the end of the run"/>
  <arg name="robot_radius_m" default="0.25" doc="the world's robot radius"/>
  <param name="/use_sim_time" value="true"/>

  <!-- The run ends with the simulator (goal, collision, stops used up): everything stops. -->
  <node pkg="omninav" type="omninav_sim_ros" name="omninav_sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="calib" value="$(arg calib)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="speedup" value="$(arg speedup)"/>
    <param name="out" value="$(arg out)"/>
  </node>
  <include file="$(find omninav)/launch/omninav_ros.launch">
    <arg name="calib" value="$(arg calib)"/>
    <arg name="robot_radius_m" value="$(arg robot_radius_m)"/>
  </include>
</launch>
