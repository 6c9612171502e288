# Camera motion over one leg: tracking -> 8-point RANSAC -> bundle adjustment (Ceres).
omninav_add_library(motion
  SOURCES bundle_adjustment.cc leg_motion.cc
  DEPS omninav::tracking omninav::geometry omninav::camera omninav::common opencv_core
  PRIVATE_DEPS Ceres::ceres opencv_imgproc)
