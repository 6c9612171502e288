# Place recognition from one omnidirectional image (extension to the papers, toward closing
# loops): a turn-invariant panorama descriptor and its matching, and the geometric verification of
# a match from a trusted leg's landmarks. Perception: images, the calibration and the legs' own
# estimates only.
omninav_add_library(places
  SOURCES place_descriptor.cc place_verification.cc
  DEPS omninav::motion omninav::edges omninav::camera omninav::geometry omninav::common opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_video)
