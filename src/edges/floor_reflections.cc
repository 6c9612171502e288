#include "edges/floor_reflections.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "camera/image.h"
#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, ReflectionOptions& o) {
  t.add("enabled", &o.enabled, "edges explained as the floor's mirror images are not obstacles");
  t.add("min_height_above_camera_m", &o.min_height_above_camera_m,
        "the lowest source looked for, above the camera (m)", Bounds::above_to(0, 100));
  t.add("max_height_m", &o.max_height_m, "the highest source looked for, above the floor (m)",
        Bounds::above_to(0, 100));
  // At least 5 mm: 1e-9 made billions of heights to vote for (a fresh audit's hang).
  t.add("height_step_m", &o.height_step_m, "the step of the heights voted for (m)",
        Bounds::in(0.005, 1));
  t.add("cell_deg", &o.cell_deg, "the source table's cell, azimuth and elevation (deg)",
        Bounds::in(0.01, 5));
  t.add("max_floor_distance_m", &o.max_floor_distance_m,
        "only edge pixels whose ray meets the floor this near are tested (m)",
        Bounds::above_to(0, 1000));
  t.add("radial_deg", &o.radial_deg,
        "edges within this angle of the radial direction (vertical edges) are not tested (deg)",
        Bounds::from_below(0, 90));
  t.add("max_foot_distance_m", &o.max_foot_distance_m,
        "feet farther than this on the floor are not looked for (m)", Bounds::above_to(0, 1000));
  t.add("foot_radial_deg", &o.foot_radial_deg,
        "edges within this angle of the radial direction are no feet (deg)",
        Bounds::from_below(0, 90));
  t.add("min_votes", &o.min_votes, "a height needs at least these votes (reference scale)",
        Bounds::in(1, 1000000));
  t.add("peak_over_median", &o.peak_over_median,
        "a height needs this many times the median votes over all heights", Bounds::in(1, 1e6));
  t.add("peak_fraction", &o.peak_fraction, "heights with this fraction of the best's votes count",
        Bounds::above_to(0, 1));
  t.add("min_explained_fraction", &o.min_explained_fraction,
        "a chain is a reflection when this fraction of its tested pixels is explained",
        Bounds::above_to(0, 1));
  t.add("min_chain_pixels", &o.min_chain_pixels, "chains with fewer tested pixels are kept",
        Bounds::in(1, 1000000));
}

void ReflectionOptions::check() const {
  check_declared(*this, "floor reflection options");
  if (!(max_height_m > min_height_above_camera_m)) {
    throw_input_error("floor reflection options", 0, "max_height_m",
                      "must be above min_height_above_camera_m");
  }
}

namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

// Where the non-radial edge pixels below the horizon are, by azimuth and depression cells,
// widened by one cell either way (the azimuth wraps round): the feet a reflection is looked for
// against.
class FootTable {
 public:
  FootTable(double cell_rad) : cell_rad_(cell_rad) {
    cols_ = static_cast<int>(std::ceil(2.0 * M_PI / cell_rad));
    rows_ = static_cast<int>(std::ceil(0.5 * M_PI / cell_rad)) + 1;
    cells_ = cv::Mat::zeros(rows_, cols_, CV_8UC1);
  }
  void mark(double azimuth_rad, double depression_rad) {
    cells_.at<unsigned char>(row(depression_rad), col(azimuth_rad)) = 1;
  }
  void widen() {
    cv::Mat padded;
    cv::copyMakeBorder(cells_, padded, 1, 1, 1, 1, cv::BORDER_WRAP);
    cv::dilate(padded, padded, cv::Mat::ones(3, 3, CV_8UC1));
    cells_ = padded(cv::Rect(1, 1, cols_, rows_)).clone();
  }
  bool has(double azimuth_rad, double depression_rad) const {
    return cells_.at<unsigned char>(row(depression_rad), col(azimuth_rad)) != 0;
  }

 private:
  int col(double az) const {
    const int c = static_cast<int>(std::floor((az + M_PI) / cell_rad_));
    return std::clamp(c, 0, cols_ - 1);
  }
  int row(double el) const {
    return std::clamp(static_cast<int>(std::floor(el / cell_rad_)), 0, rows_ - 1);
  }
  double cell_rad_;
  int cols_ = 0, rows_ = 0;
  cv::Mat cells_;
};

// An edge pixel below the horizon that may be a reflection.
struct Candidate {
  cv::Point px;
  double azimuth_rad;
  double tan_depression;
  bool radial;
  int chain;
};

struct Looked {
  FootTable feet;
  std::vector<Candidate> candidates;
};

// Whether the edge at `px` runs within `radial_sin` (the sine of the angle) of the radial
// direction from `center`: its gradient is then nearly perpendicular to it.
bool is_radial(const cv::Mat& gx, const cv::Mat& gy, const cv::Point& px,
               const Eigen::Vector2d& center, double radial_sin) {
  const Eigen::Vector2d g(gx.at<short>(px), gy.at<short>(px));
  const Eigen::Vector2d r = Eigen::Vector2d(px.x, px.y) - center;
  const double gn = g.norm(), rn = r.norm();
  if (gn == 0.0 || rn == 0.0) return true;  // no direction: not evidence either way
  return std::abs(g.dot(r)) < radial_sin * gn * rn;
}

// Every edge pixel's ray below the horizon: non-radial ones into the foot table; far enough down
// and near enough on the floor, a candidate.
Looked look(const cv::Mat& image, const cv::Mat& edges, const cv::Mat& valid,
            const Calibration& calib, double min_depression_rad, const ReflectionOptions& o) {
  Looked out{FootTable(o.cell_deg * kRadPerDeg), {}};
  cv::Mat gx, gy, labels;
  const cv::Mat gray = to_gray8(image);
  cv::Sobel(gray, gx, CV_16S, 1, 0, 3);
  cv::Sobel(gray, gy, CV_16S, 0, 1, 3);
  cv::connectedComponents(edges, labels, 8, CV_32S);
  const Rigid3d robot_from_cam = calib.mount.robot_from_cam();
  const double h = calib.mount.height_m;
  const double min_tan = std::tan(min_depression_rad);
  const double radial_sin = std::sin(o.radial_deg * kRadPerDeg);
  const double foot_radial_sin = std::sin(o.foot_radial_deg * kRadPerDeg);
  const Eigen::Vector2d center = calib.camera.center_px();
  for (int row = 0; row < edges.rows; ++row) {
    const unsigned char* e = edges.ptr<unsigned char>(row);
    const unsigned char* ok = valid.ptr<unsigned char>(row);
    for (int col = 0; col < edges.cols; ++col) {
      if (!e[col] || !ok[col]) continue;
      const auto ray = calib.camera.unproject(Eigen::Vector2d(col, row));
      if (!ray) continue;
      const Eigen::Vector3d d = robot_from_cam.rotation * *ray;
      const double horizontal = std::hypot(d.x(), d.y());
      const double az = std::atan2(d.y(), d.x());
      if (!(d.z() < 0.0)) continue;
      const cv::Point px(col, row);
      const bool radial = is_radial(gx, gy, px, center, radial_sin);
      const double tan_depression = -d.z() / horizontal;
      const bool foot = h / tan_depression <= o.max_foot_distance_m &&
                        !is_radial(gx, gy, px, center, foot_radial_sin);
      if (foot) out.feet.mark(az, std::atan(tan_depression));
      if (!(tan_depression >= min_tan) || h / tan_depression > o.max_floor_distance_m) continue;
      out.candidates.push_back({px, az, tan_depression, radial, labels.at<int>(px)});
    }
  }
  out.feet.widen();
  return out;
}

// Whether the candidate is the reflection of a point `height_m` above a foot the table shows:
// the foot, on the same azimuth, at h / (H + h) of the candidate's tangent of depression.
bool explained_at(const Looked& looked, const Candidate& c, double h, double height_m) {
  const double foot_tan = c.tan_depression * h / (height_m + h);
  return looked.feet.has(c.azimuth_rad, std::atan(foot_tan));
}

// The heights looked for, ascending.
std::vector<double> height_grid(double h, const ReflectionOptions& o) {
  std::vector<double> heights;
  for (double H = h + o.min_height_above_camera_m; H <= o.max_height_m + 1e-9; H += o.height_step_m)
    heights.push_back(H);
  return heights;
}

// A chain's best explanation: the height (index into the grid) at which the most of its tested
// pixels are explained, a pixel counting when explained at that height or the next either way
// (the grid's step is coarser than the feet's tolerance near the robot).
struct ChainMirror {
  int tested = 0;
  int explained = 0;
  int height = -1;
};

std::vector<ChainMirror> chain_mirrors(const Looked& looked, double h,
                                       const std::vector<double>& heights, int chains) {
  const int n = static_cast<int>(heights.size());
  std::vector<std::vector<int>> hits(chains, std::vector<int>(n, 0));
  std::vector<ChainMirror> out(chains);
  std::vector<char> at(n);
  for (const Candidate& c : looked.candidates) {
    if (c.radial) continue;
    ++out[c.chain].tested;
    for (int j = 0; j < n; ++j) at[j] = explained_at(looked, c, h, heights[j]);
    for (int j = 0; j < n; ++j) {
      hits[c.chain][j] += at[j] || (j > 0 && at[j - 1]) || (j + 1 < n && at[j + 1]);
    }
  }
  for (int k = 0; k < chains; ++k) {
    for (int j = 0; j < n; ++j) {
      if (hits[k][j] > out[k].explained) {
        out[k].explained = hits[k][j];
        out[k].height = j;
      }
    }
  }
  return out;
}

// Whether a chain is a mirror image by itself: enough tested pixels, most explained at one height.
bool mirror_chain(const ChainMirror& m, const ReflectionOptions& o) {
  return m.tested >= o.min_chain_pixels && m.height >= 0 &&
         m.explained >= o.min_explained_fraction * m.tested;
}

// The heights found: a height where mirror chains (within one step) of at least `min_votes`
// explained pixels in all agree.
std::vector<bool> found_heights(const std::vector<ChainMirror>& mirrors, int n,
                                const ReflectionOptions& o) {
  std::vector<int> pixels(n, 0);
  for (const ChainMirror& m : mirrors) {
    if (!mirror_chain(m, o)) continue;
    for (int j = std::max(0, m.height - 1); j <= std::min(n - 1, m.height + 1); ++j) {
      pixels[j] += m.explained;
    }
  }
  std::vector<bool> found(n, false);
  for (int j = 0; j < n; ++j) found[j] = pixels[j] >= o.min_votes;
  return found;
}

}  // namespace

FloorReflections find_floor_reflections(const cv::Mat& image, const cv::Mat& edges,
                                        const cv::Mat& valid, const Calibration& calib,
                                        double min_depression_rad,
                                        const ReflectionOptions& options) {
  FloorReflections out;
  if (!options.enabled || edges.empty()) return out;
  const double h = calib.mount.height_m;
  const Looked looked = look(image, edges, valid, calib, min_depression_rad, options);
  const std::vector<double> heights = height_grid(h, options);
  int chains = 0;
  for (const Candidate& c : looked.candidates) chains = std::max(chains, c.chain + 1);
  const std::vector<ChainMirror> mirrors = chain_mirrors(looked, h, heights, chains);
  const std::vector<bool> found = found_heights(mirrors, static_cast<int>(heights.size()), options);
  const auto reflection = [&](int chain) {
    const ChainMirror& m = mirrors[chain];
    return mirror_chain(m, options) && found[m.height];
  };
  std::vector<bool> counted(chains, false);
  for (int k = 0; k < chains; ++k) {
    if (!reflection(k)) continue;
    const double H = heights[mirrors[k].height];
    if (std::find(out.heights_m.begin(), out.heights_m.end(), H) == out.heights_m.end())
      out.heights_m.push_back(H);
  }
  std::sort(out.heights_m.begin(), out.heights_m.end());
  if (out.heights_m.empty()) return out;
  out.mask = cv::Mat::zeros(edges.size(), CV_8UC1);
  for (const Candidate& c : looked.candidates) {
    if (!reflection(c.chain)) continue;
    // A mirror chain's radial pixels go with it; its unexplained ones stay (a wall's foot that
    // touches its own reflection).
    const ChainMirror& m = mirrors[c.chain];
    const int n = static_cast<int>(heights.size());
    bool explained = c.radial;
    for (int j = std::max(0, m.height - 1); j <= std::min(n - 1, m.height + 1) && !explained; ++j)
      explained = explained_at(looked, c, h, heights[j]);
    if (!explained) continue;
    out.mask.at<unsigned char>(c.px) = 255;
    ++out.pixels;
    if (!counted[c.chain]) ++out.chains;
    counted[c.chain] = true;
  }
  return out;
}

}  // namespace omninav
