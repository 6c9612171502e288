#include "planes/plane_reconstruction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <parallel/algorithm>
#include <unordered_map>
#include <unordered_set>

#include "common/error.h"
#include "common/stopwatch.h"

namespace omninav {

void declare_options(OptionTable& t, PlaneOptions& o) {
  t.add("density_cells_deg", &o.density_cells_deg,
        "candidate triangulations: one point per grid cell of this many degrees, per density "
        "(0: every point, Bounds::in(0, 90)); at least one",
        Bounds::in(0, 90));
  t.add("max_side_m", &o.max_side_m, "longer triangle sides are not considered",
        Bounds::above_to(0, 100));
  t.add("min_height_ratio", &o.min_height_ratio,
        "slivers: a candidate lower than this fraction of its longest side is not considered "
        "(0: off)",
        Bounds::from_below(0, 1));
  // At least 5 mm: 1e-9 sampled every triangle's sides without end (a fresh audit's hang).
  t.add("side_sample_m", &o.side_sample_m, "density test: sample spacing along each side",
        Bounds::in(0.005, 10));
  t.add("min_support_radius_m", &o.min_support_radius_m,
        "density test: a sample is supported by an edge point within this radius at least",
        Bounds::above_to(0, 10));
  t.add("support_radius_per_m", &o.support_radius_per_m,
        "density test: the radius grown per metre of distance from the camera", Bounds::in(0, 10));
  t.add("min_side_density", &o.min_side_density,
        "density test: a side is dense when at least this fraction of its samples is supported",
        Bounds::in(0, 1));
  t.add("min_dense_sides", &o.min_dense_sides, "density test: dense sides needed, of the three",
        Bounds::in(0, 3));
  t.add("visibility_margin_m", &o.visibility_margin_m,
        "visibility: a point seen through a triangle this far in front of it rejects it",
        Bounds::in(0, 10));
  t.add("visibility_margin_per_m", &o.visibility_margin_per_m,
        "visibility: the margin grown per metre of the point's distance", Bounds::in(0, 10));
  t.add("grid_cells_per_deg", &o.grid_cells_per_deg,
        "resolution of the direction grid used to find such points", Bounds::in(1, 10));
  t.add("interpolation_spacing_m", &o.interpolation_spacing_m,
        "sampling of kept triangles for the dense map", Bounds::in(0.005, 10));
  t.add("test_every_candidate", &o.test_every_candidate,
        "run the visibility test on every candidate (statistics per stage); else only on the "
        "dense ones");
}

void PlaneOptions::check() const {
  if (density_cells_deg.empty()) {
    throw_input_error("plane options", 0, "density_cells_deg", "needs at least one density");
  }
  check_declared(*this, "plane options");
}

namespace {

// The cell of the hash grid that support queries search, in metres: a few support radii
// (min_support_radius_m, support_radius_per_m * a few metres), so that a query visits few cells.
constexpr double kPointGridCellM = 0.1;

struct Direction {
  double azimuth_deg;
  double elevation_deg;
};

Direction direction_of(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return {std::atan2(v.y(), v.x()) * 180.0 / M_PI,
          std::asin(std::clamp(v.z() / n, -1.0, 1.0)) * 180.0 / M_PI};
}

// Uniform 3-D hash grid for "is there an edge point within r of x" queries: the points copied
// cell by cell into one array (a query reads contiguous memory), a hash from cell to its range.
class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell) : cell_(cell) {
    std::vector<std::pair<int64_t, int>> keyed(points.size());
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < points.size(); ++i)
      keyed[i] = {key(cell_index(points[i])), static_cast<int>(i)};
    __gnu_parallel::sort(keyed.begin(), keyed.end());
    sorted_.resize(points.size());
    ids_.resize(points.size());
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < keyed.size(); ++k) {
      sorted_[k] = points[keyed[k].second];
      ids_[k] = keyed[k].second;
    }
    for (size_t k = 0, end = 0; k < keyed.size(); k = end) {  // each cell's run, once
      for (end = k + 1; end < keyed.size() && keyed[end].first == keyed[k].first;) ++end;
      cells_[keyed[k].first] = {static_cast<int>(k), static_cast<int>(end)};
    }
  }

  template <typename F>
  void for_each_within(const Eigen::Vector3d& x, double r, F&& f) const {
    const Eigen::Vector3i lo = cell_index(x - Eigen::Vector3d::Constant(r));
    const Eigen::Vector3i hi = cell_index(x + Eigen::Vector3d::Constant(r));
    const double r2 = r * r;
    for (int i = lo.x(); i <= hi.x(); ++i) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const auto it = cells_.find(key({i, j, k}));
          if (it == cells_.end()) continue;
          for (int e = it->second.first; e < it->second.second; ++e) {
            if ((sorted_[e] - x).squaredNorm() <= r2 && !f(ids_[e])) return;
          }
        }
      }
    }
  }

  bool any_within(const Eigen::Vector3d& x, double r) const {
    bool found = false;
    for_each_within(x, r, [&](int) {
      found = true;
      return false;
    });
    return found;
  }

 private:
  Eigen::Vector3i cell_index(const Eigen::Vector3d& x) const {
    return (x / cell_).array().floor().cast<int>();
  }
  static int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<int64_t>(c.x() + (1 << 20)) << 42) ^
           (static_cast<int64_t>(c.y() + (1 << 20)) << 21) ^
           static_cast<int64_t>(c.z() + (1 << 20));
  }
  double cell_;
  std::vector<Eigen::Vector3d> sorted_;                     // the points, cell by cell
  std::vector<int> ids_;                                    // their indices in the input
  std::unordered_map<int64_t, std::pair<int, int>> cells_;  // cell -> [begin, end) of sorted_
};

// Points binned by their direction from one camera centre, for the visibility test: the bins
// stored flat (one offset per bin into one index array), each bin's points farthest first.
class DirectionGrid {
 public:
  DirectionGrid(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre,
                int per_deg)
      : centre_(centre), per_deg_(per_deg), cols_(360 * per_deg), rows_(180 * per_deg) {
    std::vector<int> bin_of(points.size());
    std::vector<float> length(points.size());
    start_.assign(static_cast<size_t>(cols_) * rows_ + 1, 0);
    directions_.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d v = points[i] - centre;
      const Direction d = directions_[i] = direction_of(v);
      bin_of[i] = row(d.elevation_deg) * cols_ + col(d.azimuth_deg);
      length[i] = static_cast<float>(v.norm());
      ++start_[bin_of[i] + 1];
    }
    for (size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    order_.resize(points.size());
    std::vector<int> next(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < points.size(); ++i) order_[next[bin_of[i]]++] = static_cast<int>(i);
    for (size_t b = 0; b + 1 < start_.size(); ++b) {
      if (start_[b + 1] - start_[b] < 2) continue;
      std::sort(order_.begin() + start_[b], order_.begin() + start_[b + 1],
                [&](int p, int q) { return length[p] > length[q]; });
    }
    length_.resize(points.size());
    for (size_t k = 0; k < order_.size(); ++k) length_[k] = length[order_[k]];
  }

  // Calls f(point) for the points farther than `min_length` from the centre whose direction may
  // fall inside the triangle of the points `v` seen from the centre: the angular bounding box of
  // its vertices and, in elevation, its edges' midpoints (an edge bulges in elevation between its
  // ends; in azimuth it stays between them), with the azimuth wrap handled. When the centre's
  // vertical passes under or over the triangle, its directions surround the pole: all azimuths
  // are scanned from the pole to the lowest (or highest) elevation. Stops when f returns false.
  template <typename F>
  void for_each_behind(const std::vector<Eigen::Vector3d>& points, const std::array<int, 3>& v,
                       double min_length, F&& f) const {
    const Eigen::Vector3d& a = points[v[0]];
    const Eigen::Vector3d& b = points[v[1]];
    const Eigen::Vector3d& c = points[v[2]];
    double az[3], el[6];
    for (int i = 0; i < 3; ++i) {
      az[i] = directions_[v[i]].azimuth_deg;
      el[i] = directions_[v[i]].elevation_deg;
      const Eigen::Vector3d mid = 0.5 * (points[v[i]] + points[v[(i + 1) % 3]]) - centre_;
      el[3 + i] = std::asin(std::clamp(mid.z() / mid.norm(), -1.0, 1.0)) * 180.0 / M_PI;
    }
    const double el_lo = *std::min_element(el, el + 6), el_hi = *std::max_element(el, el + 6);
    // Does the triangle's floor-plan footprint contain the centre (winding of the vertices)?
    const auto cross = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      return (p.x() - centre_.x()) * (q.y() - centre_.y()) -
             (p.y() - centre_.y()) * (q.x() - centre_.x());
    };
    const double s1 = cross(a, b), s2 = cross(b, c), s3 = cross(c, a);
    const bool surrounds = (s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0);
    int c_lo = 0, c_hi = cols_ - 1, r_lo = row(el_lo), r_hi = row(el_hi);
    if (surrounds) {
      // Above the camera the triangle covers the zenith side, below it the nadir side.
      if (el_hi > 0) r_hi = rows_ - 1;
      if (el_lo < 0) r_lo = 0;
    } else {
      double lo = az[0], hi = az[0];
      for (int i = 1; i < 3; ++i) {
        lo = std::min(lo, az[i]);
        hi = std::max(hi, az[i]);
      }
      if (hi - lo > 180.0) {
        for (double& x : az) {
          if (x < 0) x += 360.0;
        }
      }
      lo = *std::min_element(az, az + 3);
      hi = *std::max_element(az, az + 3);
      c_lo = static_cast<int>(std::floor((lo + 180.0) * per_deg_));
      c_hi = static_cast<int>(std::floor((hi + 180.0) * per_deg_));
    }
    for (int r = r_lo; r <= r_hi; ++r) {
      for (int cc = c_lo; cc <= c_hi; ++cc) {
        const int bin = r * cols_ + ((cc % cols_) + cols_) % cols_;
        for (int k = start_[bin]; k < start_[bin + 1] && length_[k] > min_length; ++k) {
          if (!f(order_[k])) return;
        }
      }
    }
  }

  const Eigen::Vector3d& centre() const { return centre_; }

 private:
  int col(double azimuth_deg) const {
    return std::clamp(static_cast<int>(std::floor((azimuth_deg + 180.0) * per_deg_)), 0, cols_ - 1);
  }
  int row(double elevation_deg) const {
    return std::clamp(static_cast<int>(std::floor((elevation_deg + 90.0) * per_deg_)), 0,
                      rows_ - 1);
  }
  Eigen::Vector3d centre_;
  int per_deg_, cols_, rows_;
  std::vector<int> start_;             // per bin, into order_ (one more: the end)
  std::vector<int> order_;             // point indices, bin by bin, each bin farthest first
  std::vector<float> length_;          // distance from the centre, per entry of order_
  std::vector<Direction> directions_;  // per point
};

// The distance from `p` to the triangle (a, b, c): to its closest point (Ericson, Real-Time
// Collision Detection, 5.1.5).
double distance_to_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// Segment from o to o + d (t in [0, 1]) against triangle (a, b, c), Moller-Trumbore. Returns the
// parameter t of the crossing, or a negative value when there is none.
double segment_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return -1.0;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  const double t = e2.dot(q) * inv;
  return t > 0.0 && t < 1.0 ? t : -1.0;
}

// The index along a Hilbert curve over a 2^16 x 2^16 grid: neighbours on the curve are neighbours
// in the plane.
uint64_t hilbert_index(uint32_t x, uint32_t y) {
  constexpr uint32_t n = 1u << 16;
  uint64_t d = 0;
  for (uint32_t s = n / 2; s > 0; s /= 2) {
    const uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += static_cast<uint64_t>(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

// Delaunay triangulation of the directions of `subset` seen from `centre`, over the whole circle
// of azimuth: points near +-180 deg are repeated on the other side, and only triangles whose
// centroid lies in [-180, 180) are kept. Adds sorted vertex triples to `out`.
void delaunay_directions(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& subset,
                         const Eigen::Vector3d& centre, std::vector<std::array<int, 3>>* out) {
  if (subset.size() < 3) return;
  cv::Subdiv2D subdiv(cv::Rect(-400, -100, 800, 200));
  std::unordered_map<uint64_t, int> owner;  // inserted coordinates -> point index
  const auto add = [&](float az, float el, int index) {
    const cv::Point2f q(az, el);
    uint32_t bx, by;
    std::memcpy(&bx, &q.x, 4);
    std::memcpy(&by, &q.y, 4);
    const uint64_t k = (static_cast<uint64_t>(bx) << 32) | by;
    if (owner.count(k)) return;
    // Where the point location cannot place a point (directions crowded within float precision:
    // a leg whose odometry counts 400 times the distance driven puts every point hundreds of
    // metres away), Subdiv2D throws before it changes anything: that point is left out.
    try {
      subdiv.insert(q);
    } catch (const cv::Exception&) {
      return;
    }
    owner[k] = index;
  };
  // Inserted along a Hilbert curve over the inserted coordinates (the repeats too, where they
  // are inserted): each insertion's point location starts next to the last one (in arbitrary
  // order it walks across the triangulation, and the cost grows as N^1.5).
  struct Site {
    uint64_t key;
    float az, el;
    int index;
  };
  std::vector<Site> sites;
  sites.reserve(subset.size() + subset.size() / 4);
  const auto site = [](float az, float el, int index) {
    const auto x = static_cast<uint32_t>((az + 210.0f) / 420.0f * 65535.0f);
    const auto y = static_cast<uint32_t>((el + 90.0f) / 180.0f * 65535.0f);
    return Site{hilbert_index(std::min(x, 65535u), std::min(y, 65535u)), az, el, index};
  };
  for (int i : subset) {
    const Direction d = direction_of(points[i] - centre);
    const auto az = static_cast<float>(d.azimuth_deg);
    const auto el = static_cast<float>(d.elevation_deg);
    // A point at the view's centre has no direction (Subdiv2D throws for what lies outside its
    // rectangle, NaN included).
    if (!(std::abs(az) <= 180.0f && std::abs(el) <= 90.0f)) continue;
    sites.push_back(site(az, el, i));
    if (az > 150.0f) sites.push_back(site(az - 360.0f, el, i));
    if (az < -150.0f) sites.push_back(site(az + 360.0f, el, i));
  }
  std::sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) { return a.key < b.key; });
  for (const Site& s : sites) add(s.az, s.el, s.index);
  std::vector<cv::Vec6f> triangles;
  subdiv.getTriangleList(triangles);
  const auto lookup = [&](float x, float y) {
    uint32_t bx, by;
    std::memcpy(&bx, &x, 4);
    std::memcpy(&by, &y, 4);
    const auto it = owner.find((static_cast<uint64_t>(bx) << 32) | by);
    return it == owner.end() ? -1 : it->second;
  };
  for (const cv::Vec6f& t : triangles) {
    const float cx = (t[0] + t[2] + t[4]) / 3.0f;
    if (cx < -180.0f || cx >= 180.0f) continue;
    std::array<int, 3> v = {lookup(t[0], t[1]), lookup(t[2], t[3]), lookup(t[4], t[5])};
    if (v[0] < 0 || v[1] < 0 || v[2] < 0) continue;
    std::sort(v.begin(), v.end());
    if (v[0] == v[1] || v[1] == v[2]) continue;
    out->push_back(v);
  }
}

// How near a side an edge point must lie to support it, at `x` seen from the first camera centre.
double support_radius_m(const Eigen::Vector3d& x, const Eigen::Vector3d& first_centre,
                        const PlaneOptions& options) {
  return std::max(options.min_support_radius_m,
                  options.support_radius_per_m * (x - first_centre).norm());
}

// counts[i] points per item i, written side by side in item order: fill(i, first) writes item
// i's from `first` on, items in parallel.
template <typename Fill>
std::vector<Eigen::Vector3d> concatenated(const std::vector<size_t>& counts, Fill&& fill) {
  std::vector<size_t> begin(counts.size() + 1, 0);
  for (size_t i = 0; i < counts.size(); ++i) begin[i + 1] = begin[i] + counts[i];
  std::vector<Eigen::Vector3d> out(begin.back());
#pragma omp parallel for schedule(dynamic, 1024)
  for (size_t i = 0; i < counts.size(); ++i) fill(i, out.data() + begin[i]);
  return out;
}

// The samples along the sides of `triangles` (each side once: neighbours share theirs), every
// side_sample_m or closer.
std::vector<Eigen::Vector3d> side_samples(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<Triangle>& triangles,
                                          const PlaneOptions& options) {
  std::vector<std::pair<int, int>> sides;
  sides.reserve(3 * triangles.size());
  for (const Triangle& t : triangles) {
    for (int s = 0; s < 3; ++s) {
      const int u = t.vertices[s], v = t.vertices[(s + 1) % 3];
      sides.emplace_back(std::min(u, v), std::max(u, v));
    }
  }
  __gnu_parallel::sort(sides.begin(), sides.end());
  sides.erase(std::unique(sides.begin(), sides.end()), sides.end());
  // k steps along each side.
  std::vector<int> steps(sides.size());
  std::vector<size_t> counts(sides.size());
  for (size_t si = 0; si < sides.size(); ++si) {
    const double length = (points[sides[si].second] - points[sides[si].first]).norm();
    steps[si] = std::max(2, static_cast<int>(std::ceil(length / options.side_sample_m)));
    counts[si] = steps[si] + 1;
  }
  return concatenated(counts, [&](size_t si, Eigen::Vector3d* out) {
    const Eigen::Vector3d& p = points[sides[si].first];
    const Eigen::Vector3d& q = points[sides[si].second];
    const int k = steps[si];
    for (int j = 0; j <= k; ++j) out[j] = p + (static_cast<double>(j) / k) * (q - p);
  });
}

// The points of one per cell of `cell_deg` degrees of direction from `centre` (0: every point).
std::vector<int> density_subset(const std::vector<Eigen::Vector3d>& points,
                                const Eigen::Vector3d& centre, double cell_deg) {
  std::vector<int> subset;
  if (cell_deg <= 0.0) {
    subset.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) subset[i] = static_cast<int>(i);
    return subset;
  }
  std::unordered_set<int64_t> taken;
  for (size_t i = 0; i < points.size(); ++i) {
    const Direction d = direction_of(points[i] - centre);
    const int64_t key =
        static_cast<int64_t>(std::floor((d.azimuth_deg + 180.0) / cell_deg)) * 100000 +
        static_cast<int64_t>(std::floor((d.elevation_deg + 90.0) / cell_deg));
    if (taken.insert(key).second) subset.push_back(static_cast<int>(i));
  }
  return subset;
}

// The candidates' vertex triples (sorted, each once): the Delaunay triangulations from every
// view at every density, computed side by side.
std::vector<std::array<int, 3>> candidate_triples(const std::vector<Eigen::Vector3d>& points,
                                                  const std::vector<Eigen::Vector3d>& views,
                                                  const PlaneOptions& options) {
  const size_t densities = options.density_cells_deg.size();
  std::vector<std::vector<std::array<int, 3>>> per_task(views.size() * densities);
  // No exception may leave a parallel region (it terminates the process): each task's is kept
  // and the first rethrown after it.
  std::vector<std::exception_ptr> failed(per_task.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t task = 0; task < per_task.size(); ++task) {
    try {
      const Eigen::Vector3d& centre = views[task / densities];
      const double cell = options.density_cells_deg[task % densities];
      delaunay_directions(points, density_subset(points, centre, cell), centre, &per_task[task]);
    } catch (...) {
      failed[task] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : failed) {
    if (e) std::rethrow_exception(e);
  }
  std::vector<std::array<int, 3>> triples;
  for (const auto& t : per_task) triples.insert(triples.end(), t.begin(), t.end());
  __gnu_parallel::sort(triples.begin(), triples.end());
  triples.erase(std::unique(triples.begin(), triples.end()), triples.end());
  return triples;
}

}  // namespace

PlaneMapPoints plane_map_points(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<Triangle>& triangles,
                                const Eigen::Vector3d& first_centre, const PlaneOptions& options) {
  PlaneMapPoints out;
  // Dense map: samples on the triangles ([IAS-12] §1's interpolation of textureless areas), n
  // steps along two sides of each.
  std::vector<int> steps(triangles.size());
  std::vector<size_t> counts(triangles.size());
  for (size_t ti = 0; ti < triangles.size(); ++ti) {
    const Triangle& t = triangles[ti];
    const Eigen::Vector3d& a = points[t.vertices[0]];
    const Eigen::Vector3d& b = points[t.vertices[1]];
    const Eigen::Vector3d& c = points[t.vertices[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    steps[ti] =
        std::clamp(static_cast<int>(std::ceil(longest / options.interpolation_spacing_m)), 1, 60);
    counts[ti] = static_cast<size_t>(steps[ti] + 1) * (steps[ti] + 2) / 2;
  }
  out.samples = concatenated(counts, [&](size_t ti, Eigen::Vector3d* at) {
    const Triangle& t = triangles[ti];
    const Eigen::Vector3d& a = points[t.vertices[0]];
    const Eigen::Vector3d& b = points[t.vertices[1]];
    const Eigen::Vector3d& c = points[t.vertices[2]];
    const int n = steps[ti];
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        *at++ = a + (static_cast<double>(i) / n) * (b - a) + (static_cast<double>(j) / n) * (c - a);
      }
    }
  });
  // The edge points on the sides (the 2-D line segments of [Textureless-Nav] Fig. 5): a point is on
  // one when a sample of it lies within the support radius at the point. Asked per point of the
  // samples (the first one found answers), not per sample of the points: where edge points
  // crowd, hundreds lie within each sample's radius.
  const PointGrid samples(side_samples(points, triangles, options), kPointGridCellM);
  std::vector<char> on_side(points.size(), 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (size_t i = 0; i < points.size(); ++i) {
    on_side[i] = samples.any_within(points[i], support_radius_m(points[i], first_centre, options));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (on_side[i]) out.support.push_back(static_cast<int>(i));
  }
  return out;
}

PlaneResult reconstruct_planes(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Rigid3d>& cameras, const PlaneOptions& options) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  PlaneResult result;
  if (points.size() < 3 || cameras.empty()) return result;

  // Candidates from the first and the last viewpoint, at every density.
  std::vector<Eigen::Vector3d> centres;
  for (const Rigid3d& c : cameras) centres.push_back(c.translation);
  std::vector<Eigen::Vector3d> views = {centres.front()};
  if ((centres.back() - centres.front()).norm() > 1e-9) views.push_back(centres.back());
  std::vector<std::array<int, 3>> triples = candidate_triples(points, views, options);
  for (const auto& v : triples) {
    const Eigen::Vector3d& a = points[v[0]];
    const Eigen::Vector3d& b = points[v[1]];
    const Eigen::Vector3d& c = points[v[2]];
    if ((b - a).norm() > options.max_side_m || (c - b).norm() > options.max_side_m ||
        (a - c).norm() > options.max_side_m) {
      continue;
    }
    Triangle t;
    t.vertices = v;
    const Eigen::Vector3d n = (b - a).cross(c - a);
    t.area = 0.5 * n.norm();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if (2.0 * t.area < options.min_height_ratio * longest * longest) continue;  // a sliver
    t.normal = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
    result.candidates.push_back(t);
  }

  const size_t m = result.candidates.size();
  result.visible_ok.assign(m, 1);
  result.dense_ok.assign(m, 0);
  const PointGrid grid(points, kPointGridCellM);
  std::vector<std::optional<DirectionGrid>> grids_of(centres.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t k = 0; k < centres.size(); ++k)
    grids_of[k].emplace(points, centres[k], options.grid_cells_per_deg);
  std::vector<DirectionGrid> direction_grids;
  for (auto& g : grids_of) direction_grids.push_back(std::move(*g));
  const auto support_radius = [&](const Eigen::Vector3d& x) {
    return support_radius_m(x, centres.front(), options);
  };

#pragma omp parallel for schedule(dynamic, 32)
  for (size_t ti = 0; ti < m; ++ti) {
    const Triangle& t = result.candidates[ti];
    const Eigen::Vector3d& a = points[t.vertices[0]];
    const Eigen::Vector3d& b = points[t.vertices[1]];
    const Eigen::Vector3d& c = points[t.vertices[2]];
    // Fit and density ([Textureless-Nav] §II): the edge points must lie along the triangle's sides.
    int dense = 0;
    const Eigen::Vector3d corners[3] = {a, b, c};
    for (int s = 0; s < 3; ++s) {
      const Eigen::Vector3d& p = corners[s];
      const Eigen::Vector3d& q = corners[(s + 1) % 3];
      const int n =
          std::max(2, static_cast<int>(std::ceil((q - p).norm() / options.side_sample_m)));
      int supported = 0;
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector3d x = p + (j + 0.5) / n * (q - p);
        supported += grid.any_within(x, support_radius(x));
      }
      dense += supported >= options.min_side_density * n;
    }
    result.dense_ok[ti] = dense >= options.min_dense_sides;
    if (!result.dense_ok[ti] && !options.test_every_candidate) {
      result.visible_ok[ti] = 0;  // not tested: rejected already
      continue;
    }
    // Visibility ([Textureless-Nav] §IV): no observed point may be seen through the triangle.
    bool visible_ok = true;
    for (const DirectionGrid& dg : direction_grids) {
      const Eigen::Vector3d& o = dg.centre();
      // A point is seen through the triangle when it lies more than the margin behind it, so
      // farther than (margin_m + nearest) / (1 - margin_per_m) from the centre: the nearer
      // ones need no test.
      const double nearest = distance_to_triangle(o, a, b, c);
      const double min_length =
          options.visibility_margin_per_m < 1.0
              ? (options.visibility_margin_m + nearest) / (1.0 - options.visibility_margin_per_m)
              : std::numeric_limits<double>::infinity();
      dg.for_each_behind(points, t.vertices, min_length, [&](int p) {
        if (p == t.vertices[0] || p == t.vertices[1] || p == t.vertices[2]) return true;
        const Eigen::Vector3d d = points[p] - o;
        const double hit = segment_triangle(o, d, a, b, c);
        if (hit < 0.0) return true;
        const double length = d.norm();
        const double margin =
            options.visibility_margin_m + options.visibility_margin_per_m * length;
        if ((1.0 - hit) * length > margin) {
          visible_ok = false;
          return false;
        }
        return true;
      });
      if (!visible_ok) break;
    }
    result.visible_ok[ti] = visible_ok;
  }

  for (size_t ti = 0; ti < m; ++ti) {
    if (result.visible_ok[ti] && result.dense_ok[ti]) result.kept.push_back(result.candidates[ti]);
  }
  PlaneMapPoints map = plane_map_points(points, result.kept, centres.front(), options);
  result.samples = std::move(map.samples);
  result.support = std::move(map.support);
  result.ms = ms_since(start);
  return result;
}

}  // namespace omninav
