#include "pipeline/drive_legs.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/error.h"
#include "common/units.h"

namespace omninav {
namespace {

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

constexpr double kSameM = 1e-9;  // path lengths this close: the robot did not move

// The first reading stamped after `stamp_s`.
std::vector<OdometrySample>::const_iterator upper_stamp(const std::vector<OdometrySample>& s,
                                                        double stamp_s) {
  return std::upper_bound(s.begin(), s.end(), stamp_s, [](double t, const OdometrySample& sample) {
    return t < sample.stamp_s;
  });
}

// A straight stretch: the time span from its first forward step to its last.
struct Stretch {
  double begin_s = 0.0, end_s = 0.0;
};

std::vector<Stretch> straight_stretches(const OdometryPath& path,
                                        const DriveSplitOptions& options) {
  const std::vector<OdometrySample>& s = path.samples;
  const double max_turn_rad = options.max_heading_change_deg * kRadPerDeg;
  std::vector<Stretch> stretches;
  bool open = false;
  double reference_yaw = 0.0;
  Stretch current;
  const auto close = [&] {
    if (open) stretches.push_back(current);
    open = false;
  };
  for (size_t i = 0; i + 1 < s.size();) {
    // One step: from reading i to the first reading at least min_step_s later.
    size_t j = i + 1;
    while (j + 1 < s.size() && s[j].stamp_s - s[i].stamp_s < options.min_step_s) ++j;
    const double dt = s[j].stamp_s - s[i].stamp_s;
    const double forward_m = (s[j].x_m - s[i].x_m) * std::cos(s[i].yaw_rad) +
                             (s[j].y_m - s[i].y_m) * std::sin(s[i].yaw_rad);
    const bool forward = forward_m >= options.min_speed_m_s * dt;
    const bool backward = forward_m <= -options.min_speed_m_s * dt;
    if (open && (backward || std::abs(wrap_angle(s[j].yaw_rad - reference_yaw)) > max_turn_rad)) {
      close();
    }
    if (forward) {
      // Within the step, the robot drove from the last reading before its path grew to the
      // first reading where it stopped growing.
      const std::vector<double>& d = path.distance_m;
      size_t begin = i, end = j;
      while (begin + 1 < j && d[begin + 1] - d[i] <= kSameM) ++begin;
      while (end > i + 1 && d[j] - d[end - 1] <= kSameM) --end;
      if (!open) {
        open = true;
        reference_yaw = s[i].yaw_rad;
        current.begin_s = s[begin].stamp_s;
      }
      current.end_s = s[end].stamp_s;
    }
    i = j;
  }
  close();
  return stretches;
}

}  // namespace

void DriveSplitOptions::check() const {
  const auto bad = [](const char* field, const char* problem) {
    throw_input_error("drive split options", 0, field, problem);
  };
  // Shorter legs cut a stretch into ever more pieces (1e-9 m spent 15 s a stretch) and have no
  // parallax to measure.
  if (!(leg_length_m >= kMinLegLengthM && leg_length_m <= kMaxLegLengthM)) {
    bad("leg_length_m", "must be from 0.01 to 1000 metres");
  }
  if (!(min_leg_fraction >= 0.0 && min_leg_fraction <= 1.0)) {
    bad("min_leg_fraction", "must be in [0, 1]");
  }
  if (!(max_heading_change_deg > 0.0 && max_heading_change_deg <= 180.0)) {
    bad("max_heading_change_deg", "must be in (0, 180]");
  }
  if (!(min_step_s >= 0.0 && std::isfinite(min_step_s))) bad("min_step_s", "must be >= 0");
  if (!(min_speed_m_s > 0.0 && std::isfinite(min_speed_m_s))) bad("min_speed_m_s", "must be > 0");
  if (!(max_standing_turn_deg >= 0.0 && max_standing_turn_deg <= 180.0)) {
    bad("max_standing_turn_deg", "must be in [0, 180]");
  }
  if (!(min_image_spacing_m >= 0.0 && std::isfinite(min_image_spacing_m))) {
    bad("min_image_spacing_m", "must be >= 0");
  }
}

OdometryPath odometry_path(std::vector<OdometrySample> odometry) {
  std::stable_sort(
      odometry.begin(), odometry.end(),
      [](const OdometrySample& a, const OdometrySample& b) { return a.stamp_s < b.stamp_s; });
  odometry.erase(std::unique(odometry.begin(), odometry.end(),
                             [](const OdometrySample& a, const OdometrySample& b) {
                               return a.stamp_s == b.stamp_s;
                             }),
                 odometry.end());
  OdometryPath path;
  path.distance_m.reserve(odometry.size());
  for (size_t i = 0; i < odometry.size(); ++i) {
    path.distance_m.push_back(i == 0 ? 0.0
                                     : path.distance_m.back() +
                                           std::hypot(odometry[i].x_m - odometry[i - 1].x_m,
                                                      odometry[i].y_m - odometry[i - 1].y_m));
  }
  path.samples = std::move(odometry);
  return path;
}

double distance_at(const OdometryPath& path, double stamp_s) {
  const std::vector<OdometrySample>& s = path.samples;
  if (s.empty()) return 0.0;
  if (stamp_s <= s.front().stamp_s) return path.distance_m.front();
  if (stamp_s >= s.back().stamp_s) return path.distance_m.back();
  const size_t j = static_cast<size_t>(upper_stamp(s, stamp_s) - s.begin());
  const size_t i = j - 1;
  const double w = (stamp_s - s[i].stamp_s) / (s[j].stamp_s - s[i].stamp_s);
  return path.distance_m[i] + w * (path.distance_m[j] - path.distance_m[i]);
}

double yaw_at(const OdometryPath& path, double stamp_s) {
  const std::vector<OdometrySample>& s = path.samples;
  if (s.empty()) return 0.0;
  if (stamp_s <= s.front().stamp_s) return s.front().yaw_rad;
  if (stamp_s >= s.back().stamp_s) return s.back().yaw_rad;
  const size_t j = static_cast<size_t>(upper_stamp(s, stamp_s) - s.begin());
  const size_t i = j - 1;
  const double w = (stamp_s - s[i].stamp_s) / (s[j].stamp_s - s[i].stamp_s);
  return s[i].yaw_rad + w * wrap_angle(s[j].yaw_rad - s[i].yaw_rad);
}

std::vector<DriveLeg> split_drive(const std::vector<double>& image_stamps_s,
                                  const std::vector<OdometrySample>& odometry,
                                  const DriveSplitOptions& options) {
  options.check();
  const OdometryPath path = odometry_path(odometry);
  std::vector<int> by_time(image_stamps_s.size());
  std::iota(by_time.begin(), by_time.end(), 0);
  std::stable_sort(by_time.begin(), by_time.end(),
                   [&](int a, int b) { return image_stamps_s[a] < image_stamps_s[b]; });
  const double min_leg_m = options.min_leg_fraction * options.leg_length_m;

  std::vector<DriveLeg> legs;
  for (const Stretch& stretch : straight_stretches(path, options)) {
    // The stretch's images: those stamped within it, and the last one before it and the first
    // one after it when the robot stood there as at its ends (an image taken at the stop before
    // driving off, or on arriving); those adding no distance left out.
    const auto stamp_of = [&](int k) { return image_stamps_s[k]; };
    auto first = std::lower_bound(by_time.begin(), by_time.end(), stretch.begin_s,
                                  [&](int k, double t) { return stamp_of(k) < t; });
    auto last = std::upper_bound(by_time.begin(), by_time.end(), stretch.end_s,
                                 [&](double t, int k) { return t < stamp_of(k); });
    const auto standing = [&](double a_s, double b_s) {
      return a_s >= path.samples.front().stamp_s && b_s <= path.samples.back().stamp_s &&
             distance_at(path, b_s) - distance_at(path, a_s) <
                 options.min_speed_m_s * options.min_step_s + 1e-9 &&
             std::abs(wrap_angle(yaw_at(path, b_s) - yaw_at(path, a_s))) <=
                 options.max_standing_turn_deg * kRadPerDeg;
    };
    if (first != by_time.begin() && standing(stamp_of(*(first - 1)), stretch.begin_s)) --first;
    if (last != by_time.end() && standing(stretch.end_s, stamp_of(*last))) ++last;
    std::vector<int> images;
    std::vector<double> along_m;  // path length at each image
    for (auto it = first; it != last; ++it) {
      const int k = *it;
      const double d = distance_at(path, image_stamps_s[k]);
      if (!along_m.empty() && d - along_m.back() < options.min_image_spacing_m) {
        // Standing before driving off, the last image is the one to keep; elsewhere (at a stop
        // within the stretch, or on arriving) the first.
        if (images.size() == 1) {
          images[0] = k;
          along_m[0] = d;
        }
        continue;
      }
      images.push_back(k);
      along_m.push_back(d);
    }
    if (images.size() < 2) continue;
    const double length_m = along_m.back() - along_m.front();
    const int parts = std::max(1, static_cast<int>(std::lround(length_m / options.leg_length_m)));
    // Cut at the images nearest k / parts of the stretch.
    std::vector<size_t> cuts = {0};
    for (int k = 1; k < parts; ++k) {
      const double target = along_m.front() + length_m * k / parts;
      const auto above = std::lower_bound(along_m.begin(), along_m.end(), target);
      size_t c = static_cast<size_t>(above - along_m.begin());
      if (c > 0 && (c == along_m.size() || target - along_m[c - 1] < along_m[c] - target)) --c;
      if (c > cuts.back() && c + 1 < along_m.size()) cuts.push_back(c);
    }
    cuts.push_back(along_m.size() - 1);
    for (size_t p = 0; p + 1 < cuts.size(); ++p) {
      DriveLeg leg;
      for (size_t k = cuts[p]; k <= cuts[p + 1]; ++k) {
        leg.images.push_back(images[k]);
        leg.odometry_m.push_back(along_m[k] - along_m[cuts[p]]);
      }
      if (leg.images.size() >= 2 && leg.odometry_m.back() >= min_leg_m && leg.odometry_m.back() > 0)
        legs.push_back(std::move(leg));
    }
  }
  return legs;
}

std::vector<DriveLeg> split_by_frames(int num_images, int frames_per_leg,
                                      std::optional<double> distance_m) {
  if (frames_per_leg < 2) {
    throw_input_error("", 0, "frames per leg",
                      "must be at least 2, got " + std::to_string(frames_per_leg));
  }
  std::vector<DriveLeg> legs;
  for (int first = 0; first + 1 < num_images; first += frames_per_leg) {
    DriveLeg leg;
    for (int k = first; k < std::min(num_images, first + frames_per_leg); ++k) {
      leg.images.push_back(k);
      if (distance_m) leg.odometry_m.push_back(*distance_m * (k - first) / (frames_per_leg - 1));
    }
    if (leg.images.size() >= 2) legs.push_back(std::move(leg));
  }
  return legs;
}

DriveLeg every_nth_image(const DriveLeg& leg, int every) {
  if (every < 1) throw_input_error("", 0, "every", "must be at least 1");
  DriveLeg thin;
  const size_t n = leg.images.size();
  for (size_t k = 0; k < n; ++k) {
    if (k % static_cast<size_t>(every) != 0 && k + 1 != n) continue;
    thin.images.push_back(leg.images[k]);
    if (!leg.odometry_m.empty()) thin.odometry_m.push_back(leg.odometry_m[k]);
  }
  return thin;
}

}  // namespace omninav
