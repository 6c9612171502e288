#pragma once

#include <opencv2/core.hpp>

#include "camera/calibration.h"
#include "common/options.h"

namespace omninav {

// Place recognition from one omnidirectional image (extension to the papers, toward closing
// loops; docs/design/map.md, "Recognising a place"): the image unwrapped into a panorama of the
// robot's surroundings, azimuth by elevation, each elevation row normalised. The camera's axis is
// vertical, so a turn of the robot about it is a shift of the panorama along the azimuth: two
// descriptors are compared at every shift at once (a circular cross-correlation through the DFT)
// and the best shift is the turn between the two images. Nothing here says where the robot is:
// a match is a candidate for geometric verification, never a pose.
struct PlaceOptions {
  int azimuth_bins = 256;            // the panorama's columns over 360 degrees
  int elevation_bins = 24;           // its rows between the elevations below
  double min_elevation_deg = -40.0;  // below the horizon: the floor near the walls, their feet
  double max_elevation_deg = 20.0;   // above it: the walls, door tops, the ceiling's edge
  // The panorama is blurred by this many bins (Gaussian sigma) along the azimuth before each row
  // is normalised: a small translation does not move what is seen by more.
  double blur_bins = 1.5;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, PlaceOptions& o);

// Where each panorama cell samples the image: built once per calibration.
class PanoramaSampler {
 public:
  PanoramaSampler(const Calibration& calib, const PlaceOptions& options);
  // The panorama of a grey (8-bit) or colour image of the calibration's size: CV_32F, rows the
  // elevations from the highest down, columns the azimuths from the robot's forward
  // counter-clockwise; cells whose ray has no valid pixel are 0 in `valid` (CV_8U, 255 valid).
  cv::Mat sample(const cv::Mat& image, cv::Mat* valid = nullptr) const;
  const PlaceOptions& options() const { return options_; }

 private:
  PlaceOptions options_;
  cv::Mat map_x_, map_y_;  // CV_32F, the pixel of each cell (-1 outside the valid region)
  cv::Size image_size_;
};

struct PlaceDescriptor {
  // The normalised panorama (rows zero-mean, unit norm over their valid cells, 0 elsewhere) and
  // each row's DFT (CV_32FC2, the same size), which the matching multiplies.
  cv::Mat rows, spectrum;
  bool empty() const { return rows.empty(); }
};

PlaceDescriptor describe_place(const cv::Mat& image, const PanoramaSampler& sampler);

struct PlaceMatch {
  // The mean over rows of the normalised cross-correlation at the best shift: 1 for the same
  // panorama, about 0 for unrelated ones.
  double score = 0.0;
  // The robot's turn from `a`'s image to `b`'s (counter-clockwise positive), radians in
  // (-pi, pi]: what b sees at azimuth x, a saw at x + yaw.
  double yaw_rad = 0.0;
};

// The best circular shift between two descriptors of the same options (an InputError when their
// sizes differ or one is empty).
PlaceMatch match_places(const PlaceDescriptor& a, const PlaceDescriptor& b);

}  // namespace omninav
