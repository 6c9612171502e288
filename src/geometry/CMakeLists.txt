# Geometry on bearing vectors: rigid transforms, the 8-point essential matrix, its decomposition,
# triangulation and the generic RANSAC loop. Free functions over plain data; no camera model.
omninav_add_library(geometry
  SOURCES rigid3.cc bearing.cc essential.cc ransac.cc planar_motion.cc feature_count.cc
  DEPS omninav::common Eigen3::Eigen)
