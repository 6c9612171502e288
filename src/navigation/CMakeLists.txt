# The heading decision ([Textureless-Nav] §V.A-B; [IAS-12] §5): empty areas around the robot among the
# plane points projected onto the floor.
omninav_add_library(navigation
  SOURCES frontiers.cc grid_planner.cc heading_decision.cc local_path.cc occupancy_grid.cc
    pose_graph.cc unvisited.cc way_on.cc
  DEPS omninav::robot omninav::geometry omninav::common Eigen3::Eigen
  PRIVATE_DEPS Ceres::ceres)
