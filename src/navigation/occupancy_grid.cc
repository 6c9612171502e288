#include "navigation/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, OccupancyGridOptions& o) {
  t.add("cell_m", &o.cell_m, "the grid's cell, metres", Bounds::in(0.01, 1.0));
  t.add("hit_log_odds", &o.hit_log_odds, "log-odds an occupied observation adds",
        Bounds::above_to(0.0, 10.0));
  t.add("miss_log_odds", &o.miss_log_odds, "log-odds a free observation subtracts",
        Bounds::above_to(0.0, 10.0));
  t.add("min_log_odds", &o.min_log_odds, "a cell's log-odds are clamped from below here",
        Bounds::from_below(-20.0, 0.0));
  t.add("max_log_odds", &o.max_log_odds, "... and from above here", Bounds::above_to(0.0, 20.0));
  t.add("max_range_m", &o.max_range_m, "the floor boundary marks cells out to this far",
        Bounds::above_to(0.0, 20.0));
  t.add("occupied_half_life_stops", &o.occupied_half_life_stops,
        "occupied cells fade toward unknown with this half-life in stops (0: never)",
        Bounds::in(0, 100000));
  t.add("min_edge_height_m", &o.min_edge_height_m,
        "a trusted leg's edge points this high above the floor or more mark cells occupied",
        Bounds::in(0.0, 10.0));
  t.add("max_edge_height_m", &o.max_edge_height_m, "... up to this high", Bounds::in(0.0, 10.0));
  t.add("max_edge_sigma_m", &o.max_edge_sigma_m, "... when measured to this depth sigma",
        Bounds::above_to(0.0, 1.0));
}

void OccupancyGridOptions::check() const {
  check_declared(*this, "occupancy grid options");
  if (!(max_edge_height_m >= min_edge_height_m))
    throw_input_error("occupancy grid options", 0, "max_edge_height_m",
                      "must be >= min_edge_height_m");
}

namespace {

double logit(double p) {
  return std::log(p / (1.0 - p));
}

int64_t key_of(const Eigen::Vector2i& c) {
  return (static_cast<int64_t>(c.y()) << 32) ^ static_cast<uint32_t>(c.x());
}
Eigen::Vector2i cell_of_key(int64_t k) {
  return {static_cast<int32_t>(static_cast<uint32_t>(k & 0xffffffff)),
          static_cast<int32_t>(k >> 32)};
}
Eigen::Vector2i cell_at(const Eigen::Vector2d& p, double cell_m) {
  return {static_cast<int>(std::floor(p.x() / cell_m)),
          static_cast<int>(std::floor(p.y() / cell_m))};
}
std::vector<int64_t> unique_sorted(std::vector<int64_t> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}
// A cell's one grey level in a trinary map_server image.
constexpr unsigned char kFreeGrey = 254, kOccupiedGrey = 0, kUnknownGrey = 205;

}  // namespace

CellState cell_state(float log_odds) {
  static const float occupied = static_cast<float>(logit(kOccupiedProbability));
  static const float free = static_cast<float>(logit(kFreeProbability));
  if (log_odds > occupied) return CellState::kOccupied;
  if (log_odds < free) return CellState::kFree;
  return CellState::kUnknown;
}

void GridEvidence::free_ray(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  rays_.emplace_back(from, to);
}

void GridEvidence::free_swept(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius_m) {
  const Eigen::Vector2i lo = cell_at(a.cwiseMin(b).array() - radius_m, cell_m_);
  const Eigen::Vector2i hi = cell_at(a.cwiseMax(b).array() + radius_m, cell_m_);
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  for (int y = lo.y(); y <= hi.y(); ++y) {
    for (int x = lo.x(); x <= hi.x(); ++x) {
      const Eigen::Vector2d c = (Eigen::Vector2d(x, y).array() + 0.5) * cell_m_;
      const double t = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + t * ab - c).norm() <= radius_m) free_.push_back(key_of({x, y}));
    }
  }
}

void GridEvidence::occupied(const Eigen::Vector2d& at) {
  occupied_.push_back(key_of(cell_at(at, cell_m_)));
}

std::vector<Eigen::Vector2i> GridEvidence::free_cells() const {
  const std::vector<int64_t> occupied = unique_sorted(occupied_);
  const auto is_occupied = [&](int64_t k) {
    return std::binary_search(occupied.begin(), occupied.end(), k);
  };
  std::vector<int64_t> traced = free_;
  for (const auto& [from, to] : rays_) {
    const Eigen::Vector2i end = cell_at(to, cell_m_);
    // Samples every quarter cell: every cell the segment crosses is met.
    const int steps = static_cast<int>(std::ceil((to - from).norm() / (0.25 * cell_m_)));
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2i c =
          cell_at(from + (to - from) * (steps ? double(s) / steps : 0.0), cell_m_);
      const int64_t k = key_of(c);
      if (c == end || is_occupied(k)) break;
      traced.push_back(k);
    }
  }
  const std::vector<int64_t> free = unique_sorted(std::move(traced));
  std::vector<Eigen::Vector2i> cells;
  for (int64_t k : free)
    if (!is_occupied(k)) cells.push_back(cell_of_key(k));
  return cells;
}

std::vector<Eigen::Vector2i> GridEvidence::occupied_cells() const {
  std::vector<Eigen::Vector2i> cells;
  for (int64_t k : unique_sorted(occupied_)) cells.push_back(cell_of_key(k));
  return cells;
}

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options) : options_(options) {
  options_.check();
}

Eigen::Vector2i OccupancyGrid::cell_of(const Eigen::Vector2d& p_m) const {
  return cell_at(p_m, options_.cell_m);
}

Eigen::Vector2d OccupancyGrid::centre(const Eigen::Vector2i& cell) const {
  return (cell.cast<double>().array() + 0.5) * options_.cell_m;
}

std::optional<size_t> OccupancyGrid::index_of(const Eigen::Vector2i& cell) const {
  const Eigen::Vector2i r = cell - min_cell_;
  if (r.x() < 0 || r.y() < 0 || r.x() >= size_.x() || r.y() >= size_.y()) return std::nullopt;
  return static_cast<size_t>(r.y()) * size_.x() + r.x();
}

float OccupancyGrid::log_odds(const Eigen::Vector2i& cell) const {
  const auto i = index_of(cell);
  return i ? log_odds_[*i] : 0.0f;
}

bool OccupancyGrid::observed(const Eigen::Vector2i& cell) const {
  const auto i = index_of(cell);
  return i && observed_[*i] != 0;
}

void OccupancyGrid::cover(const Eigen::Vector2i& lo, const Eigen::Vector2i& hi) {
  const Eigen::Vector2i max_cell = min_cell_ + size_ - Eigen::Vector2i::Ones();
  if (!empty() && (lo.array() >= min_cell_.array()).all() && (hi.array() <= max_cell.array()).all())
    return;
  // Grown with a margin of 2 m a side, so that a robot driving on regrows it every few stops.
  const int margin = static_cast<int>(std::ceil(2.0 / options_.cell_m));
  const Eigen::Vector2i new_min = empty()
                                      ? Eigen::Vector2i(lo.array() - margin)
                                      : min_cell_.cwiseMin(lo - Eigen::Vector2i::Constant(margin));
  const Eigen::Vector2i new_max = empty()
                                      ? Eigen::Vector2i(hi.array() + margin)
                                      : max_cell.cwiseMax(hi + Eigen::Vector2i::Constant(margin));
  const Eigen::Vector2i new_size = new_max - new_min + Eigen::Vector2i::Ones();
  const size_t cells = static_cast<size_t>(new_size.x()) * new_size.y();
  std::vector<float> grown(cells, 0.0f);
  std::vector<uint8_t> grown_observed(cells, 0);
  for (int y = 0; y < size_.y(); ++y) {
    const Eigen::Vector2i row = min_cell_ + Eigen::Vector2i(0, y) - new_min;
    const size_t from = static_cast<size_t>(y) * size_.x();
    const size_t to = static_cast<size_t>(row.y()) * new_size.x() + row.x();
    std::copy_n(log_odds_.begin() + from, size_.x(), grown.begin() + to);
    std::copy_n(observed_.begin() + from, size_.x(), grown_observed.begin() + to);
  }
  log_odds_ = std::move(grown);
  observed_ = std::move(grown_observed);
  min_cell_ = new_min;
  size_ = new_size;
}

void OccupancyGrid::add(const GridEvidence& evidence) {
  expect_checked(evidence.cell_m() == options_.cell_m, "OccupancyGrid::add", "evidence.cell_m");
  const std::vector<Eigen::Vector2i> free = evidence.free_cells();
  const std::vector<Eigen::Vector2i> occupied = evidence.occupied_cells();
  if (free.empty() && occupied.empty()) return;
  Eigen::Vector2i lo = Eigen::Vector2i::Constant(INT32_MAX),
                  hi = Eigen::Vector2i::Constant(INT32_MIN);
  for (const auto* cells : {&free, &occupied}) {
    for (const Eigen::Vector2i& c : *cells) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  }
  cover(lo, hi);
  const auto lo_clamp = static_cast<float>(options_.min_log_odds);
  const auto hi_clamp = static_cast<float>(options_.max_log_odds);
  // Every cell is inside now (cover).
  for (const Eigen::Vector2i& c : free) {
    const size_t i = *index_of(c);
    log_odds_[i] = std::max(lo_clamp, log_odds_[i] - static_cast<float>(options_.miss_log_odds));
    observed_[i] = 1;
  }
  for (const Eigen::Vector2i& c : occupied) {
    const size_t i = *index_of(c);
    log_odds_[i] = std::min(hi_clamp, log_odds_[i] + static_cast<float>(options_.hit_log_odds));
    observed_[i] = 1;
  }
}

void OccupancyGrid::fade() {
  if (options_.occupied_half_life_stops <= 0) return;
  const auto factor = static_cast<float>(std::pow(0.5, 1.0 / options_.occupied_half_life_stops));
  for (float& l : log_odds_)
    if (l > 0.0f) l *= factor;
}

double OccupancyGrid::area_m2(CellState state) const {
  return static_cast<double>(cells(state).size()) * options_.cell_m * options_.cell_m;
}

std::vector<Eigen::Vector2i> OccupancyGrid::cells(CellState state) const {
  std::vector<Eigen::Vector2i> out;
  for (int y = 0; y < size_.y(); ++y) {
    for (int x = 0; x < size_.x(); ++x) {
      if (cell_state(log_odds_[static_cast<size_t>(y) * size_.x() + x]) == state)
        out.push_back(min_cell_ + Eigen::Vector2i(x, y));
    }
  }
  return out;
}

std::string map_server_pgm(const OccupancyGrid& grid) {
  const Eigen::Vector2i size = grid.empty() ? Eigen::Vector2i(1, 1) : grid.size();
  std::string out = "P5\n# omninav occupancy grid\n" + std::to_string(size.x()) + " " +
                    std::to_string(size.y()) + "\n255\n";
  for (int row = 0; row < size.y(); ++row) {
    const int y = grid.min_cell().y() + size.y() - 1 - row;  // row 0: the top
    for (int x = grid.min_cell().x(); x < grid.min_cell().x() + size.x(); ++x) {
      const CellState s = grid.state({x, y});
      out.push_back(static_cast<char>(s == CellState::kFree       ? kFreeGrey
                                      : s == CellState::kOccupied ? kOccupiedGrey
                                                                  : kUnknownGrey));
    }
  }
  return out;
}

std::string map_server_yaml(const OccupancyGrid& grid, const std::string& pgm_name) {
  const Eigen::Vector2d origin = grid.min_cell().cast<double>() * grid.cell_m();
  std::ostringstream s;
  s.precision(10);
  s << "image: " << pgm_name << "\n"
    << "resolution: " << grid.cell_m() << "\n"
    << "origin: [" << origin.x() << ", " << origin.y() << ", 0.0]\n"
    << "negate: 0\n"
    << "occupied_thresh: 0.65\n"
    << "free_thresh: 0.196\n"
    << "mode: trinary\n";
  return s.str();
}

}  // namespace omninav
