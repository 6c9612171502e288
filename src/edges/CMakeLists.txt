# 3-D edge points: Canny edges of the first frame followed along epipolar curves through the leg
# by template matching, then triangulated with the estimated camera motion.
omninav_add_library(edges
  SOURCES canny.cc edge_points.cc edge_steps.cc floor_boundary.cc floor_reflections.cc floor_parallax.cc
  DEPS omninav::camera omninav::geometry omninav::common opencv_core
  PRIVATE_DEPS opencv_imgproc OpenMP::OpenMP_CXX)
