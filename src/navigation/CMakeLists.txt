# The heading decision (seed 000 §V.A-B; seed 001 §5): empty areas around the robot among the
# plane points projected onto the floor.
omninav_add_library(navigation
  SOURCES heading_decision.cc local_path.cc unvisited.cc way_on.cc
  DEPS omninav::geometry omninav::common Eigen3::Eigen)
