#include "navigator/place_memory.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/image.h"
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
  t.add("max_verified", &o.max_verified, "the best-scoring candidates verified, at most",
        Bounds::in(1, 100));
  t.nest("verify", &o.verify);
}

void LoopCandidateOptions::check() const {
  check_declared(*this, "loop candidate options");
  panorama.check();
  verify.check();
}

PlaceMemory::PlaceMemory(const Calibration& calib, const LoopCandidateOptions& options)
    : calib_(calib), options_(options) {
  options_.check();
  if (options_.enabled && calib.camera.width_px() > 0) sampler_.emplace(calib, options_.panorama);
}

void PlaceMemory::set_estimate(int stop, const Pose2& estimate) {
  for (Place& p : places_)
    if (p.stop == stop) p.estimate = estimate;
}

PlaceLandmarks PlaceMemory::landmarks(const LegMotion& motion, const EdgeResult& edges) const {
  if (!sampler_ || !options_.verify.enabled) return {};
  const PlaceVerifyOptions& v = options_.verify;
  return place_landmarks(motion, edges, calib_.mount, v.edge_max_range_m,
                         v.edge_max_relative_depth_sigma, v.max_edge_points);
}

LoopCandidate PlaceMemory::verified(const Place& p, const PlaceMatch& m, const Pose2& estimate,
                                    const cv::Mat& image) const {
  const double distance = (p.estimate.position_m - estimate.position_m).norm();
  LoopCandidate c{p.stop, m.score, m.yaw_rad, distance, std::nullopt};
  if (!options_.verify.enabled) return c;
  const cv::Mat earlier = p.png.empty() ? cv::Mat() : cv::imdecode(p.png, cv::IMREAD_GRAYSCALE);
  c.verification = verify_place(earlier, p.landmarks, image, p.estimate.inverse() * estimate,
                                m.yaw_rad, calib_, options_.verify);
  return c;
}

std::optional<LoopCandidate> PlaceMemory::observe(int stop, const Pose2& estimate, double driven_m,
                                                  const cv::Mat& image, PlaceLandmarks landmarks) {
  if (!sampler_ || image.empty()) return std::nullopt;
  Place place{stop, estimate, driven_m, describe_place(image, *sampler_), {}, {}};
  struct Match {
    const Place* place;
    PlaceMatch match;
  };
  std::vector<Match> matches;
  for (const Place& p : places_) {
    if (stop - p.stop < options_.min_gap_stops) continue;
    const double distance = (p.estimate.position_m - estimate.position_m).norm();
    const double reach = options_.search_radius_m + options_.drift_share * (driven_m - p.driven_m);
    if (distance > reach) continue;
    const PlaceMatch m = match_places(p.descriptor, place.descriptor);
    if (m.score >= options_.min_score) matches.push_back({&p, m});
  }
  std::sort(matches.begin(), matches.end(),
            [](const Match& a, const Match& b) { return a.match.score > b.match.score; });
  std::optional<LoopCandidate> best;
  for (size_t i = 0; i < matches.size() && i < static_cast<size_t>(options_.max_verified); ++i) {
    LoopCandidate c = verified(*matches[i].place, matches[i].match, estimate, image);
    if (!best || c.accepted()) best = std::move(c);
    if (best->accepted() || !options_.verify.enabled) break;
  }
  // The image is kept for its corners only.
  if (static_cast<int>(landmarks.robot_xyz.size()) >= options_.verify.min_landmarks)
    cv::imencode(".png", to_gray8(image), place.png);
  place.landmarks = std::move(landmarks);
  places_.push_back(std::move(place));
  return best;
}

}  // namespace omninav
