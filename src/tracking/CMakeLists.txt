# Shi-Tomasi corners tracked with pyramidal Lucas-Kanade (OpenCV), turned into ray vectors.
omninav_add_library(tracking
  SOURCES tracker.cc
  DEPS omninav::camera omninav::common opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_video)
