#The robot boundary : what the navigator may ask of a robot.The simulator implements it; a real
#driver would too.Perception and navigation see only this.
omninav_add_library(robot SOURCES robot.cc robot_geometry.cc DEPS omninav::common opencv_core)
