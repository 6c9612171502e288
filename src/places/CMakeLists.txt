# Place recognition from one omnidirectional image (extension to the papers, toward closing
# loops): a turn-invariant panorama descriptor and its matching. Perception: images and the
# calibration only.
omninav_add_library(places
  SOURCES place_descriptor.cc
  DEPS omninav::camera omninav::common opencv_core
  PRIVATE_DEPS opencv_imgproc)
