omninav_embed_text(${CMAKE_CURRENT_BINARY_DIR}/builtin_calibrations.cc kBuiltinCalibrations
  ${PROJECT_SOURCE_DIR}/calib/default.yaml ${PROJECT_SOURCE_DIR}/calib/mei_1280x960.yaml
  ${PROJECT_SOURCE_DIR}/calib/ocam_1024x768.yaml ${PROJECT_SOURCE_DIR}/calib/mei_640x480.yaml)
omninav_add_library(camera
  SOURCES hyperboloid_model.cc mei_model.cc ocam_model.cc camera.cc foreign_calibration.cc
          calibration.cc image.cc ${CMAKE_CURRENT_BINARY_DIR}/builtin_calibrations.cc
  DEPS omninav::geometry omninav::common Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs OpenMP::OpenMP_CXX ZLIB::ZLIB
               JPEG::JPEG PNG::PNG)
