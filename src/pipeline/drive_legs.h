#pragma once

#include <optional>
#include <vector>

namespace omninav {

// A recorded drive (a ROS bag, a video) cut into the forward legs the pipeline takes: which
// images make a leg and how far the robot had driven at each of them. Plain data in, plain data
// out; the readers live elsewhere (bag/, leg_io.h).

// One planar odometry reading (nav_msgs/Odometry's pose: x, y, yaw), odometry frame.
struct OdometrySample {
  double stamp_s = 0.0;
  double x_m = 0.0, y_m = 0.0;
  double yaw_rad = 0.0;  // counter-clockwise from the odometry frame's +x
};

// The legs a drive is cut into, metres.
inline constexpr double kMinLegLengthM = 0.01;
inline constexpr double kMaxLegLengthM = 1000.0;

struct DriveSplitOptions {
  // A straight stretch of length S becomes max(1, round(S / leg_length_m)) legs of equal length.
  double leg_length_m = 1.25;  // kMinLegLengthM to kMaxLegLengthM
  // Legs shorter than this fraction of leg_length_m (small manoeuvres, a nudge while turning)
  // are left out; a leg a bump cut short is longer.
  double min_leg_fraction = 0.25;
  // A stretch is straight while the heading stays within this of its heading where it began; a
  // larger change (an in-place turn, or a bend) ends it.
  double max_heading_change_deg = 10.0;
  // Motion is judged over steps of at least this long (so that a fast odometry's jitter does not
  // count), and the robot moves when it advances at least `min_speed_m_s` along its heading; a
  // step backwards ends a stretch (the pipeline takes forward legs).
  double min_step_s = 0.1;
  double min_speed_m_s = 0.01;
  // An image taken just before a stretch or just after it belongs to it when the robot stood
  // where the stretch begins or ends: it drove less than a forward step and turned at most this.
  double max_standing_turn_deg = 1.0;
  // Images closer than this to the leg's previous image add nothing (the robot stood still, as
  // in a stop-and-go leg) and are left out.
  double min_image_spacing_m = 1e-3;

  void check() const;  // InputError naming the field for nonsense
};

struct DriveLeg {
  std::vector<int> images;         // indices into the drive's images, in time order
  std::vector<double> odometry_m;  // per image, distance driven since the first (empty: unknown)
};

// The legs of a drive with odometry. `image_stamps_s` per image (any order; a leg lists its
// images by time), `odometry` any order (sorted here; readings sharing a stamp keep the first).
// A stretch is a maximal time span while the robot's heading stays within
// `max_heading_change_deg` of where it began and it does not back up, trimmed to its first and
// last forward step, so that stops and in-place turns at its ends are not part of it (a stop
// within it is, as in a leg driven stop-and-go). Its images are those stamped within it (and
// the last one before it and the first one after it when the robot stood there as at its ends:
// the image taken at the stop before driving off, the one on arriving), with
// the distance driven (the odometry's path length, linear in time between readings) since its
// first; a stretch of S metres is cut into max(1, round(S / leg_length_m)) legs of equal length
// at the images nearest the cuts (each such image ends one leg and begins the next). Images
// closer than `min_image_spacing_m` to the previous one are left out first. Legs shorter than
// `min_leg_fraction` of the leg length or with fewer than two images are left out.
std::vector<DriveLeg> split_drive(const std::vector<double>& image_stamps_s,
                                  const std::vector<OdometrySample>& odometry,
                                  const DriveSplitOptions& options);

// Without odometry: consecutive runs of `frames_per_leg` images (the last run may be shorter; a
// run of one image is no leg), equally spaced by distance_m / (frames_per_leg - 1) when the leg's
// distance is given.
std::vector<DriveLeg> split_by_frames(int num_images, int frames_per_leg,
                                      std::optional<double> distance_m);

// The odometry as the path it drove: the readings sorted by stamp (one per stamp, the first
// kept) and the path length at each since the first.
struct OdometryPath {
  std::vector<OdometrySample> samples;
  std::vector<double> distance_m;
};
OdometryPath odometry_path(std::vector<OdometrySample> odometry);
// The path length and the heading at `stamp_s`: linear in time between readings (the heading the
// short way round), held beyond the ends.
double distance_at(const OdometryPath& path, double stamp_s);
double yaw_at(const OdometryPath& path, double stamp_s);

// Every `every`-th of a leg's images from the first, and the last: a thinner leg over the same
// stretch.
DriveLeg every_nth_image(const DriveLeg& leg, int every);

}  // namespace omninav
