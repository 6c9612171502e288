#include "navigator/place_memory.h"

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, LoopCandidateOptions& o) {
  t.add("enabled", &o.enabled, "describe every stop's place and look for loop-closure candidates");
  t.nest("panorama", &o.panorama);
  t.add("min_score", &o.min_score, "a candidate's place match scores at least this",
        Bounds::in(0.0, 1.0));
  t.add("min_gap_stops", &o.min_gap_stops, "a candidate is this many stops back or more",
        Bounds::in(1, 1000000));
  t.add("search_radius_m", &o.search_radius_m,
        "a candidate's estimate lies within this of the current one", Bounds::in(0.0, 1000.0));
  t.add("drift_share", &o.drift_share, "... plus this share of the distance driven since",
        Bounds::in(0.0, 1.0));
}

void LoopCandidateOptions::check() const {
  check_declared(*this, "loop candidate options");
  panorama.check();
}

PlaceMemory::PlaceMemory(const Calibration& calib, const LoopCandidateOptions& options)
    : options_(options) {
  options_.check();
  if (options_.enabled && calib.camera.width_px() > 0) sampler_.emplace(calib, options_.panorama);
}

std::optional<LoopCandidate> PlaceMemory::observe(int stop, const Pose2& estimate, double driven_m,
                                                  const cv::Mat& image) {
  if (!sampler_ || image.empty()) return std::nullopt;
  Place place{stop, estimate, driven_m, describe_place(image, *sampler_)};
  std::optional<LoopCandidate> best;
  for (const Place& p : places_) {
    if (stop - p.stop < options_.min_gap_stops) continue;
    const double distance = (p.estimate.position_m - estimate.position_m).norm();
    const double reach = options_.search_radius_m + options_.drift_share * (driven_m - p.driven_m);
    if (distance > reach) continue;
    const PlaceMatch m = match_places(p.descriptor, place.descriptor);
    if (m.score < options_.min_score || (best && m.score <= best->score)) continue;
    best = LoopCandidate{p.stop, m.score, m.yaw_rad, distance};
  }
  places_.push_back(std::move(place));
  return best;
}

}  // namespace omninav
