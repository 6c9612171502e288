#pragma once

#include <optional>
#include <vector>

#include "common/options.h"
#include "geometry/rigid3.h"
#include "places/place_descriptor.h"

namespace omninav {

// Loop-closure candidates (extension to the papers, the first step of closing loops;
// docs/design/map.md, "Recognising a place"): every stop's last image is described as a place
// (places/place_descriptor.h) and compared with the earlier stops' whose estimated position lies
// within the drift the chain may have gathered since. A candidate says "this may be the place of
// stop k, turned by yaw": it is not used for any pose until a geometric verification accepts it,
// which is not built yet.
struct LoopCandidateOptions {
  bool enabled = true;
  PlaceOptions panorama;
  double min_score = 0.8;        // PlaceMatch::score at least
  int min_gap_stops = 8;         // an earlier stop this many stops back or more
  double search_radius_m = 1.0;  // ... whose estimate lies within this of the current one
  double drift_share = 0.05;     // ... plus this share of the distance driven since it

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, LoopCandidateOptions& o);

struct LoopCandidate {
  int stop = -1;            // the earlier stop (StopRecord::index)
  double score = 0.0;       // PlaceMatch::score
  double yaw_rad = 0.0;     // PlaceMatch::yaw_rad: the turn from that stop's image to this one's
  double distance_m = 0.0;  // between the two estimated positions
};

class PlaceMemory {
 public:
  PlaceMemory(const Calibration& calib, const LoopCandidateOptions& options);
  // The best earlier place the image of `stop` (taken at `estimate`, `driven_m` along the run)
  // matches, if any; then the image is remembered as that stop's place.
  std::optional<LoopCandidate> observe(int stop, const Pose2& estimate, double driven_m,
                                       const cv::Mat& image);
  size_t size() const { return places_.size(); }

 private:
  struct Place {
    int stop = 0;
    Pose2 estimate;
    double driven_m = 0.0;
    PlaceDescriptor descriptor;
  };
  LoopCandidateOptions options_;
  std::optional<PanoramaSampler> sampler_;  // unset when off
  std::vector<Place> places_;
};

}  // namespace omninav
