# The per-stop perception pipeline (process_leg), its inputs from disk and its output files.
# Shared by `omninav process` (recorded images, videos; drive_legs.h cuts a recorded drive into
# legs) and the closed loop; it never links the simulator.
omninav_add_library(pipeline
  SOURCES process_leg.cc floor_check.cc swept_body.cc leg_io.cc drive_legs.cc
  DEPS omninav::navigation omninav::planes omninav::edges omninav::motion omninav::camera omninav::common opencv_core
       nlohmann_json::nlohmann_json
  PRIVATE_DEPS opencv_imgcodecs opencv_videoio)
