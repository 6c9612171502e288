# Planes from 3-D edge points (after Tomono, as [Textureless-Nav] §IV / 001 §4 describe it): Delaunay
# candidate triangles, the visibility constraint, false-plane rejection by side density.
omninav_add_library(planes
  SOURCES plane_reconstruction.cc
  DEPS omninav::geometry omninav::common Eigen3::Eigen
  PRIVATE_DEPS opencv_imgproc OpenMP::OpenMP_CXX)
