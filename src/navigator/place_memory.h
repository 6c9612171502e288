#pragma once

#include <optional>
#include <vector>

#include "common/options.h"
#include "geometry/rigid3.h"
#include "places/place_descriptor.h"
#include "places/place_verification.h"

namespace omninav {

// Loop-closure candidates (extension to the papers, the first step of closing loops;
// docs/design/map.md, "Recognising a place"): every stop's last image is described as a place
// (places/place_descriptor.h) and compared with the earlier stops' whose estimated position lies
// within the drift the chain may have gathered since. A candidate says "this may be the place of
// stop k, turned by yaw"; its geometric verification (places/place_verification.h) measures the
// pose from the earlier stop's landmarks, and only an accepted one says where the robot is.
struct LoopCandidateOptions {
  bool enabled = true;
  PlaceOptions panorama;
  double min_score = 0.6;        // PlaceMatch::score at least (the verification decides)
  int min_gap_stops = 8;         // an earlier stop this many stops back or more
  double search_radius_m = 1.0;  // ... whose estimate lies within this of the current one
  double drift_share = 0.05;     // ... plus this share of the distance driven since it
  // The best-scoring candidates, up to this many, are verified in turn; the first accepted is the
  // stop's candidate (else the best-scoring one, with its refusal).
  int max_verified = 3;
  PlaceVerifyOptions verify;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, LoopCandidateOptions& o);

struct LoopCandidate {
  int stop = -1;            // the earlier stop (StopRecord::index)
  double score = 0.0;       // PlaceMatch::score
  double yaw_rad = 0.0;     // PlaceMatch::yaw_rad: the turn from that stop's image to this one's
  double distance_m = 0.0;  // between the two estimated positions
  // Unset when verification is off; else what it found (accepted or why not).
  std::optional<PlaceVerification> verification;
  bool accepted() const { return verification && verification->accepted(); }
};

class PlaceMemory {
 public:
  PlaceMemory(const Calibration& calib, const LoopCandidateOptions& options);
  // The best earlier place the image of `stop` (taken at `estimate`, `driven_m` along the run)
  // matches, if any, verified; then the image is remembered as that stop's place, with its
  // landmarks (place_landmarks of a trusted leg; empty otherwise: it cannot be verified against).
  std::optional<LoopCandidate> observe(int stop, const Pose2& estimate, double driven_m,
                                       const cv::Mat& image, PlaceLandmarks landmarks = {});
  size_t size() const { return places_.size(); }
  // A stop's place moved to a corrected estimate (a loop closed); unknown stops are ignored.
  void set_estimate(int stop, const Pose2& estimate);
  // A leg's landmarks for its place (place_landmarks with the verification's options).
  PlaceLandmarks landmarks(const LegMotion& motion, const EdgeResult& edges) const;

 private:
  struct Place {
    int stop = 0;
    Pose2 estimate;
    double driven_m = 0.0;
    PlaceDescriptor descriptor;
    // For the verification: the landmarks, and for their corners (kept only with enough of them)
    // the grey image, PNG-encoded (an indoor image packs several times smaller).
    std::vector<unsigned char> png;
    PlaceLandmarks landmarks;
  };
  // The candidate `p` verified against the current image.
  LoopCandidate verified(const Place& p, const PlaceMatch& m, const Pose2& estimate,
                         const cv::Mat& image) const;
  Calibration calib_;
  LoopCandidateOptions options_;
  std::optional<PanoramaSampler> sampler_;  // unset when off
  std::vector<Place> places_;
};

}  // namespace omninav
