#include "sim/world_generator.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "common/units.h"
#include "sim/free_path.h"

namespace omninav::sim {
namespace {

// Door panels exactly as in worlds/corner.yaml, relative to the frame's start along the wall.
constexpr double kFrameWidth = 1.02, kFrameTop = 2.06, kFrameAlbedo = 0.30;
constexpr double kLeafFrom = 0.06, kLeafTo = 0.96, kLeafTop = 2.0, kLeafAlbedo = 0.45;
constexpr double kHandleFrom = 0.78, kHandleTo = 0.90, kHandleBottom = 0.98, kHandleTop = 1.03;
constexpr double kHandleAlbedo = 0.15;
constexpr double kBaseboardTop = 0.08, kBaseboardAlbedo = 0.25;
constexpr double kWallEndMargin = 0.2;  // wall end to the nearest door or poster
constexpr double kItemGap = 0.3;        // between doors and posters on one wall
constexpr double kMaxBoxWallOffset = 0.3;
constexpr double kMinBoxSize = 0.3, kMaxBoxSize = 0.7;
constexpr double kPersonLaneMarginM = 0.5;  // a person's way leaves 2 robot radii + this free
constexpr double kMinPersonWayM = 0.2;

// Uniform draws of our own: std::uniform_real_distribution differs between standard libraries,
// the engine's output does not.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int integer(int lo, int hi) {  // in [lo, hi]
    return lo + std::min(hi - lo, static_cast<int>(unit() * (hi - lo + 1)));
  }
  bool chance(double p) { return unit() < p; }

 private:
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 engine_;
};

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Drawn quantities are whole millimetres, derived coordinates whole tenths of a millimetre: both
// print exactly in world_to_yaml's 10 digits, so the file reads back to the same doubles.
double mm(double v) {
  return std::round(v * 1000.0) / 1000.0;
}
double fine(double v) {
  return std::round(v * 10000.0) / 10000.0;
}
Eigen::Vector2d fine(const Eigen::Vector2d& v) {
  return {fine(v.x()), fine(v.y())};
}
double hundredth(double v) {
  return std::round(v * 100.0) / 100.0;
}

// A straight stretch of corridor along an axis: points origin + t dir + s left, t in
// [0, length_m], |s| <= width_m / 2.
struct Leg {
  Eigen::Vector2d origin;
  Eigen::Vector2d dir;
  double length_m;
  double width_m;
};

struct Rect {
  Eigen::Vector2d lo;
  Eigen::Vector2d hi;
};

Rect rect_of(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {a.cwiseMin(b), a.cwiseMax(b)};
}

double rect_distance(const Rect& a, const Rect& b) {
  const double dx = std::max({0.0, a.lo.x() - b.hi.x(), b.lo.x() - a.hi.x()});
  const double dy = std::max({0.0, a.lo.y() - b.hi.y(), b.lo.y() - a.hi.y()});
  return std::hypot(dx, dy);
}

struct Layout {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> walls;
  std::vector<Leg> legs;
  std::vector<Rect> junctions;
  std::vector<Eigen::Vector2d> goals;
};

struct LegLengths {
  double first;
  std::vector<double> branches;
};

LegLengths draw_leg_lengths(Rng& rng, int branches, const WorldGeneratorOptions& o) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    LegLengths l{mm(rng.uniform(o.min_leg_length_m, o.max_leg_length_m)), {}};
    double total = l.first;
    for (int b = 0; b < branches; ++b) {
      l.branches.push_back(mm(rng.uniform(o.min_leg_length_m, o.max_leg_length_m)));
      total += l.branches.back();
    }
    if (total >= o.min_total_length_m - 1e-9 && total <= o.max_total_length_m + 1e-9) return l;
  }
  throw_input_error("world generator", 0, "min/max_total_length_m",
                    "leaves almost no room for the leg lengths");
}

// Corridors with the start at the origin heading +y and the start end wall `behind` metres back.
Layout straight_layout(double behind, double length, double w, double goal_back) {
  const double h = w / 2, y0 = -behind, y1 = fine(length - behind);
  Layout l;
  l.walls = {{{-h, y0}, {-h, y1}}, {{h, y0}, {h, y1}}, {{-h, y0}, {h, y0}}, {{-h, y1}, {h, y1}}};
  l.legs = {{{0.0, y0}, {0.0, 1.0}, length, w}};
  l.goals = {{0.0, fine(y1 - goal_back)}};
  return l;
}

// s = +1: the branch turns right (+x), -1: left. As worlds/corner.yaml, mirrored for s = -1.
Layout l_layout(double behind, double first, double branch, double w1, double w2, double s,
                double goal_back) {
  const double h1 = w1 / 2, h2 = w2 / 2, y0 = -behind, yc = fine(first - behind);
  const double xe = s * branch;
  Layout l;
  l.walls = {{{-s * h1, y0}, {-s * h1, fine(yc + h2)}},        // outer wall of the first leg
             {{-s * h1, fine(yc + h2)}, {xe, fine(yc + h2)}},  // its end, outer wall of the branch
             {{s * h1, y0}, {s * h1, fine(yc - h2)}},          // inner wall of the first leg
             {{s * h1, fine(yc - h2)}, {xe, fine(yc - h2)}},   // inner wall of the branch
             {{-h1, y0}, {h1, y0}},                            // start end wall
             {{xe, fine(yc - h2)}, {xe, fine(yc + h2)}}};      // far end wall
  l.legs = {{{0.0, y0}, {0.0, 1.0}, first, w1}, {{0.0, yc}, {s, 0.0}, branch, w2}};
  l.junctions = {rect_of({-h1, fine(yc - h2)}, {h1, fine(yc + h2)})};
  l.goals = {{fine(s * (branch - goal_back)), yc}};
  return l;
}

Layout t_layout(double behind, double first, double left, double right, double w1, double w2,
                double goal_back_left, double goal_back_right) {
  const double h1 = w1 / 2, h2 = w2 / 2, y0 = -behind, yc = fine(first - behind);
  const double yn = fine(yc - h2), yf = fine(yc + h2);
  Layout l;
  l.walls = {{{-h1, y0}, {-h1, yn}},     {{h1, y0}, {h1, yn}},         // the first leg
             {{-h1, y0}, {h1, y0}},                                    // start end wall
             {{-left, yf}, {right, yf}},                               // far wall of the crossing
             {{-left, yn}, {-h1, yn}},   {{h1, yn}, {right, yn}},      // near walls of the crossing
             {{-left, yn}, {-left, yf}}, {{right, yn}, {right, yf}}};  // end walls
  l.legs = {{{0.0, y0}, {0.0, 1.0}, first, w1},
            {{0.0, yc}, {-1.0, 0.0}, left, w2},
            {{0.0, yc}, {1.0, 0.0}, right, w2}};
  l.junctions = {rect_of({-h1, yn}, {h1, yf})};
  l.goals = {{fine(-(left - goal_back_left)), yc}, {fine(right - goal_back_right), yc}};
  return l;
}

// --- Building floors (CorridorKind::kBuilding) ---

constexpr double kPlanCellM = 0.1;     // the floor plan's grid: every dimension is whole decimetres
constexpr double kRoomWallM = 0.1;     // between a room and the corridor it opens on
constexpr double kBuildingPadM = 8.0;  // the plan's bounds beyond the runs (side corridors fit)

// Whole decimetres.
double dm(double v) {
  return std::round(v * 10.0) / 10.0;
}

// A floor plan on a kPlanCellM grid: cells of floor (opened rectangles) or solid; its walls are the
// borders between the two, in maximal straight runs.
class FloorPlan {
 public:
  FloorPlan(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi)
      : lo_(lo),
        nx_(static_cast<int>(std::lround((hi.x() - lo.x()) / kPlanCellM))),
        ny_(static_cast<int>(std::lround((hi.y() - lo.y()) / kPlanCellM))),
        floor_(static_cast<size_t>(nx_) * ny_, 0) {}

  void open(const Rect& r) {
    const int i0 = std::max(0, index(r.lo.x(), lo_.x())),
              i1 = std::min(nx_, index(r.hi.x(), lo_.x()));
    const int j0 = std::max(0, index(r.lo.y(), lo_.y())),
              j1 = std::min(ny_, index(r.hi.y(), lo_.y()));
    for (int j = j0; j < j1; ++j) {
      for (int i = i0; i < i1; ++i) floor_[static_cast<size_t>(j) * nx_ + i] = 1;
    }
  }

  // Each wall once, as a maximal run of border with the floor on the same side.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> walls() const {
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> out;
    const auto x = [&](int i) { return fine(lo_.x() + i * kPlanCellM); };
    const auto y = [&](int j) { return fine(lo_.y() + j * kPlanCellM); };
    for (int j = 0; j <= ny_; ++j) {  // horizontal borders, between rows j - 1 and j
      runs(
          nx_, [&](int i) { return at(i, j - 1) - at(i, j); },
          [&](int a, int b) {
            out.push_back({{x(a), y(j)}, {x(b), y(j)}});
          });
    }
    for (int i = 0; i <= nx_; ++i) {  // vertical borders, between columns i - 1 and i
      runs(
          ny_, [&](int j) { return at(i - 1, j) - at(i, j); },
          [&](int a, int b) {
            out.push_back({{x(i), y(a)}, {x(i), y(b)}});
          });
    }
    return out;
  }

 private:
  static int index(double v, double origin) {
    return static_cast<int>(std::lround((v - origin) / kPlanCellM));
  }
  int at(int i, int j) const {
    return i >= 0 && j >= 0 && i < nx_ && j < ny_ ? floor_[static_cast<size_t>(j) * nx_ + i] : 0;
  }
  // Calls emit(a, b) for each maximal run [a, b) of k in [0, n) where side(k) is the same non-zero.
  template <typename Side, typename Emit>
  static void runs(int n, Side&& side, Emit&& emit) {
    int start = 0, current = 0;
    for (int k = 0; k <= n; ++k) {
      const int s = k < n ? side(k) : 0;
      if (s == current) continue;
      if (current != 0) emit(start, k);
      start = k;
      current = s;
    }
  }

  Eigen::Vector2d lo_;
  int nx_, ny_;
  std::vector<char> floor_;
};

bool overlaps(const Rect& a, const Rect& b, double margin) {
  return a.lo.x() < b.hi.x() + margin && b.lo.x() < a.hi.x() + margin &&
         a.lo.y() < b.hi.y() + margin && b.lo.y() < a.hi.y() + margin;
}

// A building's parallel runs: centrelines x = xs[i] from the connectors' centreline y = 0 to
// y = run, each of its width.
struct Runs {
  std::vector<double> xs, widths;
  double run = 0.0;
  int n() const { return static_cast<int>(xs.size()); }
  // Run i's cross-section over [y_lo, y_hi]: where a passage or a side corridor meets it.
  Rect band(int i, double y_lo, double y_hi) const {
    return rect_of({dm(xs[i] - 0.5 * widths[i]), dm(y_lo)},
                   {dm(xs[i] + 0.5 * widths[i]), dm(y_hi)});
  }
};

// Runs of the same length, as many as bring the main corridor near the wanted length.
Runs draw_runs(Rng& rng, const WorldGeneratorOptions& o) {
  const auto draw = [&](double lo, double hi) { return dm(rng.uniform(lo, hi)); };
  const double spacing_mean = 10.0;
  Runs r;
  r.run = std::round(rng.uniform(25.0, 45.0));
  const int n = std::max(1, static_cast<int>(std::lround((o.building_length_m + spacing_mean) /
                                                         (r.run + spacing_mean))));
  r.run = std::clamp(std::round((o.building_length_m - (n - 1) * spacing_mean) / n), 25.0, 45.0);
  r.xs = {0.0};
  r.widths = {draw(1.8, 2.6)};
  for (int i = 1; i < n; ++i) {
    r.xs.push_back(dm(r.xs.back() + rng.uniform(9.0, 11.0)));
    r.widths.push_back(draw(1.8, 2.6));
  }
  return r;
}

// The runs and the connectors joining them at alternate ends into `open` and `l` (legs,
// junctions, the goal), the start end wall `behind` metres back.
void lay_main_corridor(const Runs& r, double behind, double goal_back, std::vector<Rect>* open,
                       Layout* l, GeneratedWorld* g) {
  const int n = r.n();
  const double dead_end = 1.0;  // the last run's end wall beyond its connector line
  const double last_y = n % 2 == 1 ? r.run + dead_end : -dead_end;
  const auto connector_width = [&](int a, int b) { return std::min(r.widths[a], r.widths[b]); };
  for (int i = 0; i < n; ++i) {
    // Even runs go up (+y): the previous run joins at the bottom (y = 0), the next at the top
    // (y = run); odd runs go down: the previous joins at the top, the next at the bottom. A run
    // reaches half its connector's width past the connector's centreline; the first starts at
    // the start end wall, the last ends at its dead end.
    const double to_prev = i > 0 ? 0.5 * connector_width(i - 1, i) : 0.0;
    const double to_next = i + 1 < n ? 0.5 * connector_width(i, i + 1) : 0.0;
    const bool up = i % 2 == 0;
    const double bottom = up ? (i == 0 ? -behind : -to_prev) : (i + 1 < n ? -to_next : last_y);
    const double top = up ? (i + 1 < n ? r.run + to_next : last_y) : r.run + to_prev;
    open->push_back(r.band(i, bottom, top));
    l->legs.push_back({{r.xs[i], up ? 0.0 : r.run}, {0.0, up ? 1.0 : -1.0}, r.run, r.widths[i]});
    g->leg_lengths_m.push_back(r.run);
    g->widths_m.push_back(r.widths[i]);
    if (i + 1 == n) break;
    const double cy = up ? r.run : 0.0, cw = connector_width(i, i + 1);
    open->push_back({{r.xs[i], dm(cy - 0.5 * cw)}, {r.xs[i + 1], dm(cy + 0.5 * cw)}});
    l->legs.push_back({{r.xs[i], cy}, {1.0, 0.0}, r.xs[i + 1] - r.xs[i], cw});
    l->junctions.push_back(r.band(i, cy - 0.5 * cw, cy + 0.5 * cw));
    g->leg_lengths_m.push_back(r.xs[i + 1] - r.xs[i]);
  }
  l->goals = {fine(Eigen::Vector2d{r.xs.back(), last_y + (n % 2 == 1 ? -goal_back : goal_back)})};
}

// Between runs i and i + 1: a cross passage (two gaps in three) and 1-3 rooms, apart from each
// other and the connectors by half a metre.
void furnish_gap(const Runs& r, int i, Rng& rng, std::vector<Rect>* open, Layout* l,
                 GeneratedWorld* g) {
  const auto draw = [&](double lo, double hi) { return dm(rng.uniform(lo, hi)); };
  const double gap_lo = r.xs[i] + 0.5 * r.widths[i], gap_hi = r.xs[i + 1] - 0.5 * r.widths[i + 1];
  std::vector<Rect> taken = {{{gap_lo, -1e9}, {gap_hi, 3.0}},
                             {{gap_lo, r.run - 3.0}, {gap_hi, 1e9}}};
  if (rng.chance(2.0 / 3.0)) {
    const double w = draw(1.6, 2.2), y = draw(6.0, r.run - 6.0);
    const Rect passage{{gap_lo, dm(y - 0.5 * w)}, {gap_hi, dm(y + 0.5 * w)}};
    open->push_back(passage);
    taken.push_back(passage);
    l->legs.push_back({{gap_lo, y}, {1.0, 0.0}, gap_hi - gap_lo, w});
    l->junctions.push_back(r.band(i, passage.lo.y(), passage.hi.y()));
    l->junctions.push_back(r.band(i + 1, passage.lo.y(), passage.hi.y()));
    ++g->junctions;
  }
  const int rooms = rng.integer(1, 3);
  for (int k = 0; k < rooms; ++k) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const double along = draw(3.0, 5.0), depth = draw(3.0, 4.0), door = draw(1.0, 1.2);
      const double y0 = draw(0.0, r.run - along);
      const bool on_left_run = rng.chance(0.5);  // opens on run i (else on run i + 1)
      const double wall = on_left_run ? gap_lo : gap_hi;
      const double sign = on_left_run ? 1.0 : -1.0;
      const double inner = dm(wall + sign * kRoomWallM), outer = dm(inner + sign * depth);
      const Rect room = rect_of({inner, y0}, {outer, dm(y0 + along)});
      // Half a metre of solid left before the other run.
      bool free = on_left_run ? room.hi.x() <= gap_hi - 0.5 : room.lo.x() >= gap_lo + 0.5;
      for (const Rect& t : taken) free = free && !overlaps(room, t, 0.5);
      if (!free) continue;
      const double yd = draw(y0 + 0.3, y0 + along - 0.3 - door);
      open->push_back(room);
      open->push_back(rect_of({wall, yd}, {inner, dm(yd + door)}));
      taken.push_back(room);
      ++g->rooms;
      break;
    }
  }
}

// 1-2 dead-end side corridors off the outer side of the first or the last run.
void add_side_corridors(const Runs& r, Rng& rng, std::vector<Rect>* open, Layout* l,
                        GeneratedWorld* g) {
  const auto draw = [&](double lo, double hi) { return dm(rng.uniform(lo, hi)); };
  const int n = r.n();
  const int sides = rng.integer(1, 2);
  std::vector<std::pair<int, double>> side_at;  // (run, y) of those placed
  for (int k = 0; k < sides; ++k) {
    const bool first = n == 1 || rng.chance(0.5);
    const int i = first ? 0 : n - 1;
    const double sign = first ? -1.0 : 1.0;
    const double length = draw(3.0, 6.0), w = draw(1.6, 2.2), y = draw(5.0, r.run - 5.0);
    bool apart = true;  // from another one on the same run
    for (const auto& [ri, yi] : side_at) apart = apart && (ri != i || std::abs(yi - y) >= 4.0);
    if (!apart) continue;
    side_at.emplace_back(i, y);
    const double face = dm(r.xs[i] + sign * 0.5 * r.widths[i]);
    open->push_back(rect_of({face, dm(y - 0.5 * w)}, {dm(face + sign * length), dm(y + 0.5 * w)}));
    l->legs.push_back({{face, y}, {sign, 0.0}, length, w});
    l->junctions.push_back(r.band(i, y - 0.5 * w, y + 0.5 * w));
    ++g->junctions;
  }
}

// A building floor (WorldGeneratorOptions::building_length_m): runs along y joined at alternate
// ends, cross passages, rooms and side corridors, laid out as open rectangles of a FloorPlan. The
// start is at the origin heading +y, the start end wall `behind` metres back.
Layout building_layout(Rng& rng, double behind, double goal_back, const WorldGeneratorOptions& o,
                       GeneratedWorld* g) {
  const Runs runs = draw_runs(rng, o);
  Layout l;
  std::vector<Rect> open;
  lay_main_corridor(runs, behind, goal_back, &open, &l, g);
  for (int i = 0; i + 1 < runs.n(); ++i) furnish_gap(runs, i, rng, &open, &l, g);
  add_side_corridors(runs, rng, &open, &l, g);
  FloorPlan plan({-kBuildingPadM, -kBuildingPadM},
                 {dm(runs.xs.back() + kBuildingPadM), runs.run + kBuildingPadM});
  for (const Rect& r : open) plan.open(r);
  l.walls = plan.walls();
  return l;
}

void add_panel(World& world, const Wall& wall, double from, double to, double bottom, double top,
               double albedo) {
  const Eigen::Vector2d u = (wall.to - wall.from).normalized();  // exact: walls are axis-aligned
  world.panels.push_back(
      {fine(wall.from + from * u), fine(wall.from + to * u), bottom, top, albedo});
}

// Doors and posters at random non-overlapping places along the wall, and maybe a baseboard.
void decorate_wall(World& world, const Wall& wall, Rng& rng, const WorldGeneratorOptions& o) {
  const double length = (wall.to - wall.from).norm();
  if (rng.chance(o.baseboard_probability)) {
    const double stretch = mm(rng.uniform(std::min(1.0, length), length));
    const double from = std::max(0.0, mm(rng.uniform(0.0, length - stretch)));
    add_panel(world, wall, from, std::min(length, from + stretch), 0.0, kBaseboardTop,
              kBaseboardAlbedo);
  }
  struct Item {
    bool door;
    double width;
  };
  std::vector<Item> items;
  const int doors = rng.integer(0, o.max_doors_per_wall);
  for (int k = 0; k < doors; ++k) items.push_back({true, kFrameWidth});
  if (rng.chance(o.poster_probability)) {
    items.insert(items.begin() + rng.integer(0, static_cast<int>(items.size())),
                 {false, mm(rng.uniform(0.4, 1.0))});
  }
  const auto needed = [&] {
    double sum =
        2 * kWallEndMargin + kItemGap * std::max<int>(0, static_cast<int>(items.size()) - 1);
    for (const Item& it : items) sum += it.width;
    return sum;
  };
  while (!items.empty() && needed() > length) items.pop_back();
  if (items.empty()) return;
  // Uniformly random spacings: sorted uniform draws share the slack among the gaps.
  const double slack = length - needed();
  std::vector<double> shifts;
  for (size_t k = 0; k < items.size(); ++k) shifts.push_back(rng.uniform(0.0, slack));
  std::sort(shifts.begin(), shifts.end());
  double cursor = kWallEndMargin;
  for (size_t k = 0; k < items.size(); ++k) {
    const double at = mm(cursor + shifts[k]);
    const Item& it = items[k];
    if (it.door) {
      add_panel(world, wall, at, at + kFrameWidth, 0.0, kFrameTop, kFrameAlbedo);
      add_panel(world, wall, at + kLeafFrom, at + kLeafTo, 0.0, kLeafTop, kLeafAlbedo);
      add_panel(world, wall, at + kHandleFrom, at + kHandleTo, kHandleBottom, kHandleTop,
                kHandleAlbedo);
    } else {
      const double bottom = mm(rng.uniform(0.9, 1.2));
      const double top = mm(bottom + rng.uniform(0.5, 0.9));
      add_panel(world, wall, at, at + it.width, bottom, top, hundredth(rng.uniform(0.3, 0.6)));
    }
    cursor += it.width + kItemGap;
  }
}

// A box against (or near) a side wall of a random leg, or nothing when 100 draws find no place
// that keeps the options' distances.
std::optional<Box> place_box(const World& world, const Layout& layout, Rng& rng,
                             const WorldGeneratorOptions& o) {
  double total = 0.0;
  for (const Leg& leg : layout.legs) total += leg.length_m;
  for (int attempt = 0; attempt < 100; ++attempt) {
    double pick = rng.uniform(0.0, total);
    size_t li = 0;
    while (li + 1 < layout.legs.size() && pick > layout.legs[li].length_m) {
      pick -= layout.legs[li].length_m;
      ++li;
    }
    const Leg& leg = layout.legs[li];
    const double side = rng.chance(0.5) ? 1.0 : -1.0;
    const double offset = mm(rng.uniform(
        0.0, std::clamp(leg.width_m - o.min_box_passage_m - kMinBoxSize, 0.0, kMaxBoxWallOffset)));
    const double max_across = std::min(kMaxBoxSize, leg.width_m - o.min_box_passage_m - offset);
    const double along = mm(rng.uniform(kMinBoxSize, kMaxBoxSize));
    const double across = mm(rng.uniform(kMinBoxSize, std::max(kMinBoxSize, max_across)));
    const double t = rng.uniform(0.5 * along, leg.length_m - 0.5 * along);
    const double height = mm(rng.uniform(0.4, 1.0));
    const double albedo = hundredth(rng.uniform(0.4, 0.6));
    if (across > max_across + 1e-9) continue;
    const Eigen::Vector2d left(-leg.dir.y(), leg.dir.x());
    Box box;
    box.center =
        fine(leg.origin + t * leg.dir + side * (0.5 * leg.width_m - offset - 0.5 * across) * left);
    box.size_m =
        leg.dir.x() != 0.0 ? Eigen::Vector2d(along, across) : Eigen::Vector2d(across, along);
    box.height_m = height;
    box.albedo = albedo;
    const Rect r{box.center - 0.5 * box.size_m, box.center + 0.5 * box.size_m};
    const auto far_from = [&](const Eigen::Vector2d& p, double d) {
      return rect_distance(r, {p, p}) >= d;
    };
    bool ok = far_from(world.start.position_m, o.min_box_start_distance_m);
    for (const Goal& g : world.goals) ok = ok && far_from(g.position, o.min_box_goal_distance_m);
    for (const Rect& j : layout.junctions) {
      ok = ok && rect_distance(r, j) >= o.min_box_junction_distance_m;
    }
    for (const Box& other : world.boxes) {
      const Rect q{other.center - 0.5 * other.size_m, other.center + 0.5 * other.size_m};
      ok = ok && rect_distance(r, q) >= o.min_box_passage_m - 1e-9;
    }
    // Only the box's own wall may be nearer than the passage width.
    int near_walls = 0;
    for (const Wall& w : world.walls) {
      near_walls += rect_distance(r, rect_of(w.from, w.to)) < o.min_box_passage_m - 1e-9;
    }
    if (ok && near_walls == 1) return box;
  }
  return std::nullopt;
}

// A random point on a random leg (chosen in proportion to its length): t along, s across.
struct LegPoint {
  const Leg* leg;
  double t, s;
};

LegPoint random_leg_point(const Layout& layout, Rng& rng, double margin_along,
                          double margin_across) {
  double total = 0.0;
  for (const Leg& leg : layout.legs) total += leg.length_m;
  double pick = rng.uniform(0.0, total);
  size_t li = 0;
  while (li + 1 < layout.legs.size() && pick > layout.legs[li].length_m) {
    pick -= layout.legs[li].length_m;
    ++li;
  }
  const Leg& leg = layout.legs[li];
  const double half = std::max(0.0, 0.5 * leg.width_m - margin_across);
  return {&leg, rng.uniform(margin_along, std::max(margin_along, leg.length_m - margin_along)),
          rng.uniform(-half, half)};
}

Eigen::Vector2d leg_point(const Leg& leg, double t, double s) {
  const Eigen::Vector2d left(-leg.dir.y(), leg.dir.x());
  return leg.origin + t * leg.dir + s * left;
}

// Clutter (WorldGeneratorOptions::clutter_per_10m): each obstacle drawn until the world keeps a
// free path to a goal.
void place_clutter(World& w, const Layout& layout, double length_m, Rng& rng,
                   const WorldGeneratorOptions& o) {
  const long count = std::lround(o.clutter_per_10m * length_m / 10.0);
  for (long k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const int kind = rng.integer(0, 3);
      Cylinder cylinder;
      Table table;
      double extent = 0.0;  // radius of a circle around the centre holding the obstacle
      if (kind <= 1) {
        cylinder.radius_m = mm(kind == 0 ? rng.uniform(0.12, 0.25) : rng.uniform(0.15, 0.25));
        cylinder.height_m = kind == 0 ? w.ceiling_height_m : mm(rng.uniform(0.5, 0.9));
        cylinder.albedo = hundredth(rng.uniform(0.4, 0.7));
        extent = cylinder.radius_m;
      } else {
        if (kind == 2) {
          table.size_m = {mm(rng.uniform(0.8, 1.6)), mm(rng.uniform(0.6, 0.9))};
          table.height_m = mm(rng.uniform(0.72, 0.76));
        } else {
          const double side = mm(rng.uniform(0.40, 0.50));
          table.size_m = {side, side};
          table.height_m = 0.45;
          table.leg_radius_m = 0.015;
        }
        table.yaw_rad = mm(rng.uniform(-20.0, 20.0)) * kRadPerDeg;
        table.albedo = hundredth(rng.uniform(0.4, 0.7));
        extent = 0.5 * table.size_m.norm();
      }
      const LegPoint at = random_leg_point(layout, rng, extent, extent + 0.05);
      const Eigen::Vector2d centre = fine(leg_point(*at.leg, at.t, at.s));
      bool ok = (centre - w.start.position_m).norm() >= o.min_box_start_distance_m + extent &&
                clearance_m(w, centre) >= extent + 0.05;
      for (const Goal& g : w.goals) {
        ok = ok && (centre - g.position).norm() >= g.radius_m + extent + 0.3;
      }
      if (!ok) continue;
      if (kind <= 1) {
        cylinder.center = centre;
        w.cylinders.push_back(cylinder);
      } else {
        table.center = centre;
        w.tables.push_back(table);
      }
      if (shortest_free_path_m(w, w.start.position_m, 0.5 * o.min_clutter_passage_m, o.path_cell_m))
        break;
      if (kind <= 1) {
        w.cylinders.pop_back();
      } else {
        w.tables.pop_back();
      }
    }
  }
}

// The person's whole way, added to `world` as cylinders spaced one radius apart, 5 cm wider than
// the person (which covers the band between two of them).
void add_swept_way(World& world, const Person& person) {
  const Eigen::Vector2d a = person.path[0];
  const Eigen::Vector2d b = person.path[1];
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / person.radius_m)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    world.cylinders.push_back(
        {a + t * (b - a), person.radius_m + 0.05, person.height_m, person.albedo});
  }
}

// Whether a robot can still reach a goal through passages `passage_m` wide when the ways of the
// people placed and of `person` are all taken at once.
bool passable_with(const World& w, const Person& person, double passage_m, double cell_m) {
  World blocked = w;
  blocked.people.clear();
  for (const Person& placed : w.people) add_swept_way(blocked, placed);
  add_swept_way(blocked, person);
  return shortest_free_path_m(blocked, w.start.position_m, 0.5 * passage_m, cell_m).has_value();
}

// People (WorldGeneratorOptions::people) walking across the corridor from one wall (0.1 m short
// of it) and back, leaving a lane free on the other side: a person pacing from wall to wall at
// constant speed would be a barrier no robot at 0.4 m/s can cross without being walked into
// (the corridor is free for less time than the robot takes to cross the person's way).
void place_people(World& w, const Layout& layout, Rng& rng, const WorldGeneratorOptions& o) {
  const std::vector<Segment2> obstacles = obstacle_segments(w);
  const double lane = 2.0 * w.robot_radius_m + kPersonLaneMarginM;
  for (int k = 0; k < o.people; ++k) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      Person person;
      person.radius_m = mm(rng.uniform(0.2, 0.3));
      person.speed_mps = mm(rng.uniform(0.5, 1.4));
      person.height_m = mm(rng.uniform(1.5, 1.85));
      person.albedo = hundredth(rng.uniform(0.3, 0.6));
      const LegPoint at = random_leg_point(layout, rng, 0.5, 0.0);
      const double side = rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
      const double near = side * (0.5 * at.leg->width_m - person.radius_m - 0.1);
      const double far = -side * (0.5 * at.leg->width_m - lane - person.radius_m);
      if (std::abs(near - far) < kMinPersonWayM || side * (near - far) < 0.0) continue;
      person.path = {fine(leg_point(*at.leg, at.t, near)), fine(leg_point(*at.leg, at.t, far))};
      person.start_offset_m = mm(rng.uniform(0.0, 2.0 * person.path_length_m()));
      const bool clear =
          segment_is_clear(person.path[0], person.path[1], obstacles, person.radius_m) &&
          distance_to_segment(w.start.position_m, person.path[0], person.path[1]) >= 1.5 &&
          passable_with(w, person, o.min_clutter_passage_m, o.path_cell_m);
      if (!clear) continue;
      w.people.push_back(person);
      break;
    }
  }
}

}  // namespace

std::string_view corridor_kind_name(CorridorKind kind) {
  switch (kind) {
    case CorridorKind::kStraight:
      return "straight";
    case CorridorKind::kLTurn:
      return "L";
    case CorridorKind::kTJunction:
      return "T";
    case CorridorKind::kBuilding:
      return "building";
  }
  return "?";
}

void WorldGeneratorOptions::check() const {
  const auto require = [](bool ok, const char* field, const std::string& problem) {
    if (!ok) throw_input_error("world generator", 0, field, problem);
  };
  require(min_width_m > 2 * robot_radius_m && min_width_m <= max_width_m, "min_width_m",
          "must exceed the robot's diameter and be <= max_width_m");
  require(min_straight_length_m >= 4.0 && min_straight_length_m <= max_straight_length_m,
          "min_straight_length_m", "must be >= 4 and <= max_straight_length_m");
  require(min_leg_length_m >= max_width_m + 2.0 && min_leg_length_m <= max_leg_length_m,
          "min_leg_length_m", "must be >= max_width_m + 2 and <= max_leg_length_m");
  require(min_total_length_m <= max_total_length_m && 3 * min_leg_length_m <= max_total_length_m &&
              min_total_length_m <= 2 * max_leg_length_m,
          "min/max_total_length_m",
          "must admit two and three legs (3 min_leg <= max_total, min_total <= 2 max_leg)");
  require(min_ceiling_height_m > kFrameTop && min_ceiling_height_m <= max_ceiling_height_m,
          "min_ceiling_height_m", "must exceed a door's 2.06 m and be <= max_ceiling_height_m");
  require(max_doors_per_wall >= 0 && max_doors_per_wall <= 20, "max_doors_per_wall",
          "must be in [0, 20]");
  require(poster_probability >= 0 && poster_probability <= 1, "poster_probability",
          "must be in [0, 1]");
  require(baseboard_probability >= 0 && baseboard_probability <= 1, "baseboard_probability",
          "must be in [0, 1]");
  require(box_world_fraction >= 0 && box_world_fraction <= 1, "box_world_fraction",
          "must be in [0, 1]");
  require(max_boxes >= 1 && max_boxes <= 20, "max_boxes", "must be in [1, 20]");
  require(min_box_passage_m > 2 * robot_radius_m, "min_box_passage_m",
          "must exceed the robot's diameter");
  require(min_box_start_distance_m >= 0 && min_box_goal_distance_m >= 0 &&
              min_box_junction_distance_m >= 0,
          "min_box_*_distance_m", "must be >= 0");
  require(robot_radius_m > 0, "robot_radius_m", "must be > 0");
  require(goal_radius_m > path_cell_m, "goal_radius_m", "must exceed path_cell_m");
  require(goal_setback_min_m > 0.0 && goal_setback_max_m >= goal_setback_min_m,
          "goal_setback_max_m", "must be >= goal_setback_min_m > 0");
  require(max_stops_path_factor > 0 && stop_advance_m > 0 && max_stops_margin >= 0, "max_stops_*",
          "factor and advance must be > 0, margin >= 0");
  require(path_cell_m > 0 && path_cell_m <= 0.2, "path_cell_m", "must be in (0, 0.2]");
  require(clutter_per_10m >= 0 && clutter_per_10m <= 20, "clutter_per_10m", "must be in [0, 20]");
  require(min_clutter_passage_m >= 2 * robot_radius_m, "min_clutter_passage_m",
          "must be at least the robot's diameter");
  require(building_length_m == 0.0 || (building_length_m >= 25.0 && building_length_m <= 2000.0),
          "building_length_m", "must be 0 (corridors) or in [25, 2000]");
  require(people >= 0 && people <= static_cast<int>(kMaxPeople), "people",
          "must be in [0, " + std::to_string(kMaxPeople) + "]");
}

GeneratedWorld generate_world(int index, std::uint64_t seed, const WorldGeneratorOptions& o) {
  o.check();
  if (index < 0) throw_input_error("world generator", 0, "index", "must be >= 0");
  Rng rng(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(index))));

  GeneratedWorld g;
  const int kind = rng.integer(0, 2);
  g.kind = o.building_length_m > 0.0 ? CorridorKind::kBuilding : static_cast<CorridorKind>(kind);
  const double behind = mm(rng.uniform(0.5, 1.0));
  const auto width = [&] { return mm(rng.uniform(o.min_width_m, o.max_width_m)); };
  const auto goal_back = [&] {
    return mm(rng.uniform(o.goal_setback_min_m, o.goal_setback_max_m));
  };
  Layout layout;
  if (g.kind == CorridorKind::kBuilding) {
    layout = building_layout(rng, dm(behind), goal_back(), o, &g);
  } else if (g.kind == CorridorKind::kStraight) {
    const double length = mm(rng.uniform(o.min_straight_length_m, o.max_straight_length_m));
    g.leg_lengths_m = {length};
    g.widths_m = {width()};
    layout = straight_layout(behind, length, g.widths_m[0], goal_back());
  } else if (g.kind == CorridorKind::kLTurn) {
    const LegLengths l = draw_leg_lengths(rng, 1, o);
    g.turns_left = rng.chance(0.5);
    g.leg_lengths_m = {l.first, l.branches[0]};
    g.widths_m = {width(), width()};
    layout = l_layout(behind, l.first, l.branches[0], g.widths_m[0], g.widths_m[1],
                      g.turns_left ? -1.0 : 1.0, goal_back());
  } else {
    const LegLengths l = draw_leg_lengths(rng, 2, o);
    g.leg_lengths_m = {l.first, l.branches[0], l.branches[1]};
    g.widths_m = {width(), width()};
    const double back_left = goal_back();
    layout = t_layout(behind, l.first, l.branches[0], l.branches[1], g.widths_m[0], g.widths_m[1],
                      back_left, goal_back());
  }
  for (double l : g.leg_lengths_m) g.length_m += l;

  World& w = g.world;
  std::ostringstream name;
  name << "gen_" << std::setw(4) << std::setfill('0') << index << "_"
       << (g.kind == CorridorKind::kStraight   ? "S"
           : g.kind == CorridorKind::kLTurn    ? "L"
           : g.kind == CorridorKind::kBuilding ? "B"
                                               : "T");
  w.name = name.str();
  w.source = "generated:seed=" + std::to_string(seed) + ":index=" + std::to_string(index);
  w.floor_albedo = hundredth(rng.uniform(0.30, 0.40));
  w.ceiling_height_m = mm(rng.uniform(o.min_ceiling_height_m, o.max_ceiling_height_m));
  w.ceiling_albedo = hundredth(rng.uniform(0.80, 0.90));
  const double shade = rng.uniform(0.65, 0.85);
  for (const auto& [from, to] : layout.walls) {
    const double albedo = hundredth(std::clamp(shade + rng.uniform(-0.03, 0.03), 0.65, 0.85));
    w.walls.push_back({fine(from), fine(to), w.ceiling_height_m, albedo});
  }
  w.start.position_m = Eigen::Vector2d::Zero();
  w.start.heading_rad = 90.0 * kRadPerDeg;  // as the loader converts "heading_deg: 90"
  for (const Eigen::Vector2d& p : layout.goals) w.goals.push_back({fine(p), o.goal_radius_m});
  w.robot_radius_m = o.robot_radius_m;

  for (const Wall& wall : w.walls) decorate_wall(w, wall, rng, o);
  if (rng.chance(o.box_world_fraction)) {
    const int boxes = rng.integer(1, o.max_boxes);
    for (int b = 0; b < boxes; ++b) {
      if (const auto box = place_box(w, layout, rng, o)) w.boxes.push_back(*box);
    }
  }
  if (!o.wall_features) w.panels.clear();
  if (o.clutter_per_10m > 0.0 || o.people > 0) {
    // A stream of their own: the walls, doors and boxes are those drawn without them.
    Rng extra(splitmix64(splitmix64(seed ^ 0x5DEECE66Dull) ^ static_cast<std::uint64_t>(index)));
    place_clutter(w, layout, g.length_m, extra, o);
    place_people(w, layout, extra, o);
  }

  const std::optional<double> path =
      shortest_free_path_m(w, w.start.position_m, w.robot_radius_m, o.path_cell_m);
  if (clearance_m(w, w.start.position_m) <= w.robot_radius_m || !path) {
    throw std::logic_error("world generator: " + w.name + " (seed " + std::to_string(seed) +
                           ") has no clear start or no reachable goal");
  }
  g.shortest_path_m = *path;
  w.max_stops = static_cast<int>(std::ceil(o.max_stops_path_factor * *path / o.stop_advance_m)) +
                o.max_stops_margin;
  w.lights = default_lights(w);  // what the loader sets for a file without lights
  w.default_lighting = true;
  return g;
}

std::vector<World> generate_worlds(int count, std::uint64_t seed, const WorldGeneratorOptions& o) {
  if (count < 0) throw_input_error("world generator", 0, "count", "must be >= 0");
  std::vector<World> worlds;
  worlds.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) worlds.push_back(generate_world(i, seed, o).world);
  return worlds;
}

}  // namespace omninav::sim
