#include "navigation/unvisited.h"

#include <cmath>
#include <limits>

#include "common/error.h"

namespace omninav {

void UnvisitedOptions::check() const {
  const auto positive = [](const char* field, double v) {
    if (!(v > 0.0)) throw_input_error("unvisited options", 0, field, "must be > 0");
  };
  positive("back_look_m", back_look_m);
  positive("back_radius_m", back_radius_m);
  positive("recent_m", recent_m);
  positive("new_look_m", new_look_m);
  positive("seen_radius_m", seen_radius_m);
  if (!(seen_radius_m < new_look_m)) {
    throw_input_error("unvisited options", 0, "seen_radius_m",
                      "must be < new_look_m (nothing would lead anywhere new)");
  }
}

namespace {

Eigen::Vector2d look_point(const Eigen::Vector2d& from_m, double heading_rad, double look_m) {
  return from_m + look_m * Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad));
}

double distance_to_track(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& track_m) {
  if (track_m.size() == 1) return (p - track_m[0]).norm();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < track_m.size(); ++i)
    best = std::min(best, distance_to_segment(p, track_m[i], track_m[i + 1]));
  return best;
}

}  // namespace

std::vector<Eigen::Vector2d> recent_track(const std::vector<Eigen::Vector2d>& track_m,
                                          double length_m) {
  if (track_m.empty()) return {};
  std::vector<Eigen::Vector2d> recent = {track_m.back()};
  double left = length_m;
  for (size_t i = track_m.size() - 1; i > 0 && left > 0.0; --i) {
    const Eigen::Vector2d step = track_m[i - 1] - track_m[i];
    const double len = step.norm();
    recent.push_back(len <= left ? track_m[i - 1]
                                 : Eigen::Vector2d(track_m[i] + step * left / len));
    left -= len;
  }
  return {recent.rbegin(), recent.rend()};
}

bool leads_back(const std::vector<Eigen::Vector2d>& track_m, const Eigen::Vector2d& from_m,
                double heading_rad, const UnvisitedOptions& options) {
  const auto recent = recent_track(track_m, options.recent_m);
  if (recent.empty()) return false;
  const Eigen::Vector2d look = look_point(from_m, heading_rad, options.back_look_m);
  return distance_to_track(look, recent) < options.back_radius_m;
}

bool leads_somewhere_new(const std::vector<Eigen::Vector2d>& track_m, const Eigen::Vector2d& from_m,
                         double heading_rad, const UnvisitedOptions& options) {
  if (track_m.empty()) return true;
  const Eigen::Vector2d look = look_point(from_m, heading_rad, options.new_look_m);
  return distance_to_track(look, track_m) > options.seen_radius_m;
}

std::optional<int> closest_new_area(const std::vector<EmptyArea>& areas,
                                    const std::vector<Eigen::Vector2d>& track_m, const Pose2& pose,
                                    const UnvisitedOptions& options) {
  std::optional<int> best;
  for (size_t i = 0; i < areas.size(); ++i) {
    const double centre = areas[i].centre_rad;
    if (!leads_somewhere_new(track_m, pose.position_m, pose.heading_rad + centre, options))
      continue;
    if (!best || std::abs(centre) < std::abs(areas[*best].centre_rad)) best = static_cast<int>(i);
  }
  return best;
}

}  // namespace omninav
