#include "sim/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/error.h"

namespace omninav::sim {

void RenderOptions::check() const {
  const auto bad = [](const std::string& field, const std::string& why) {
    throw_input_error("render options", 0, field, why);
  };
  if (samples_per_pixel != 1 && samples_per_pixel != 4 && samples_per_pixel != 16) {
    bad("samples_per_pixel", "must be 1, 4 or 16 (got " + std::to_string(samples_per_pixel) + ")");
  }
  if (!(noise_sigma >= 0.0 && noise_sigma < 100.0)) bad("noise_sigma", "must be in [0, 100)");
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px < 20.0)) bad("blur_sigma_px", "must be in [0, 20)");
  if (!(ambient >= 0.0 && ambient <= 10.0)) bad("ambient", "must be in [0, 10]");
  if (!(exposure > 0.0 && exposure <= 100.0)) bad("exposure", "must be in (0, 100]");
  if (!(exposure_jitter >= 0.0 && exposure_jitter < 1.0))
    bad("exposure_jitter", "must be in [0, 1)");
  if (!(vignetting >= 0.0 && vignetting <= 1.0)) bad("vignetting", "must be in [0, 1]");
  if (!(motion_blur_m >= 0.0 && motion_blur_m <= 0.5)) {
    bad("motion_blur_m", "must be in [0, 0.5] metres");
  }
  if (jpeg_quality < 0 || jpeg_quality > 100) {
    bad("jpeg_quality", "must be 0 (off) or 1-100 (got " + std::to_string(jpeg_quality) + ")");
  }
  if (!(texture_contrast >= 0.0 && texture_contrast <= 1.0)) {
    bad("texture_contrast", "must be in [0, 1]");
  }
  if (!(floor_gloss >= 0.0 && floor_gloss <= 1.0)) bad("floor_gloss", "must be in [0, 1]");
}

namespace {

// Irradiance over a planar surface on a regular (u, v) grid, sampled bilinearly.
struct LightMap {
  float u0 = 0, v0 = 0, inv_texel = 1;
  int nu = 1, nv = 1;
  std::vector<float> irradiance;

  // Texel coordinate clamped to [0, n - 1]; a NaN (a point at infinity) maps to 0.
  static float texel_coordinate(float t, int n) {
    return t > 0.0f ? std::min(t, static_cast<float>(n - 1)) : 0.0f;
  }

  // Inlined into the per-sample shading (the compiler would call it otherwise, at a cost).
  [[gnu::always_inline]] float sample(float u, float v) const {
    const float fu = texel_coordinate((u - u0) * inv_texel, nu);
    const float fv = texel_coordinate((v - v0) * inv_texel, nv);
    const int iu = std::min(static_cast<int>(fu), nu - 2 < 0 ? 0 : nu - 2);
    const int iv = std::min(static_cast<int>(fv), nv - 2 < 0 ? 0 : nv - 2);
    const float wu = nu > 1 ? fu - iu : 0.0f;
    const float wv = nv > 1 ? fv - iv : 0.0f;
    const int iu1 = nu > 1 ? iu + 1 : iu;
    const int iv1 = nv > 1 ? iv + 1 : iv;
    const float* row0 = &irradiance[static_cast<size_t>(iv) * nu];
    const float* row1 = &irradiance[static_cast<size_t>(iv1) * nu];
    const float top = row0[iu] + wu * (row0[iu1] - row0[iu]);
    const float bottom = row1[iu] + wu * (row1[iu1] - row1[iu]);
    return top + wv * (bottom - top);
  }
};

// A vertical rectangle over the floor-plan segment p0 -> p0 + e, z in [z0, z1]: a wall or a box
// side. Panels on it are albedo decals in its (s, z) coordinates, s in metres along e.
struct Quad {
  float p0x, p0y, ex, ey, length, z0, z1, albedo;
  int lightmap[2];  // side 0: the side to the left of e; side 1: the other
  int panel_begin, panel_end;
};

struct Decal {
  float s0, s1, z0, z1, albedo;
};

// A horizontal rectangle (box top, table top or its underside) at height z: centre, unit axis
// (cx, sx), half extents; normal_z says which way it faces (for its light map).
struct TopRect {
  float x, y, cx, sx, hx, hy, z, albedo;
  int lightmap;
  float normal_z = 1.0f;
};

// The curved side of a vertical cylinder around (x, y), z in [z0, z1]: a pillar, a table leg, a
// person. Its light map's coordinates are (arc length from the angle -pi, z).
struct CylinderSide {
  float x, y, r, z0, z1, albedo;
  int lightmap;
};

// A horizontal disk (a cylinder's top) at height z.
struct Disk {
  float x, y, r, z, albedo;
  int lightmap;
};

enum SurfaceKind : int { kNone = 0, kFloor, kCeiling, kQuad, kTop, kCylinder, kDisk };

struct Hit {
  float t = std::numeric_limits<float>::infinity();
  int kind = kNone;
  int index = -1;
  float s = 0;  // along a quad, metres
};

struct Scene {
  float ceiling_z = 2.6f;
  float floor_albedo = 0.35f, ceiling_albedo = 0.85f;
  std::vector<Quad> quads;
  std::vector<Decal> decals;
  std::vector<TopRect> tops;
  std::vector<CylinderSide> cylinders;
  std::vector<Disk> disks;
  LightMap floor_map, ceiling_map;
  std::vector<LightMap> maps;  // quads (two per quad), tops, cylinders and disks
};

// The ray parameters (t0 <= t1) where o + t d crosses the vertical cylinder's infinite side;
// false when it misses it or runs parallel to its axis.
inline bool cylinder_crossings(const CylinderSide& c, float ox, float oy, float dx, float dy,
                               float& t0, float& t1) {
  const float a = dx * dx + dy * dy;
  if (a == 0.0f) return false;
  const float wx = ox - c.x, wy = oy - c.y;
  const float b = wx * dx + wy * dy;  // half the linear coefficient
  const float disc = b * b - a * (wx * wx + wy * wy - c.r * c.r);
  if (disc < 0.0f) return false;
  const float root = std::sqrt(disc);
  t0 = (-b - root) / a;
  t1 = (-b + root) / a;
  return true;
}

// Occlusion test for a shadow ray from p to the light at p + d (t in (0, 1)).
bool occluded(const Scene& scene, const Eigen::Vector3f& p, const Eigen::Vector3f& d, int skip_quad,
              int skip_top) {
  for (size_t i = 0; i < scene.quads.size(); ++i) {
    if (static_cast<int>(i) == skip_quad) continue;
    const Quad& q = scene.quads[i];
    const float denom = d.x() * q.ey - d.y() * q.ex;
    if (std::abs(denom) < 1e-12f) continue;
    const float wx = q.p0x - p.x(), wy = q.p0y - p.y();
    const float t = (wx * q.ey - wy * q.ex) / denom;
    if (t <= 1e-4f || t >= 1.0f - 1e-4f) continue;
    const float s = (wx * d.y() - wy * d.x()) / denom;
    if (s < 0.0f || s > 1.0f) continue;
    const float z = p.z() + t * d.z();
    if (z >= q.z0 && z <= q.z1) return true;
  }
  for (size_t i = 0; i < scene.tops.size(); ++i) {
    if (static_cast<int>(i) == skip_top) continue;
    const TopRect& r = scene.tops[i];
    if (std::abs(d.z()) < 1e-12f) continue;
    const float t = (r.z - p.z()) / d.z();
    if (t <= 1e-4f || t >= 1.0f - 1e-4f) continue;
    const float lx = p.x() + t * d.x() - r.x, ly = p.y() + t * d.y() - r.y;
    if (std::abs(r.cx * lx + r.sx * ly) <= r.hx && std::abs(-r.sx * lx + r.cx * ly) <= r.hy) {
      return true;
    }
  }
  // Cylinders are convex and a shaded point sits just outside its own surface, facing the lamp:
  // its own side and top are never in the way, so none is skipped.
  for (const CylinderSide& c : scene.cylinders) {
    float t0, t1;
    if (!cylinder_crossings(c, p.x(), p.y(), d.x(), d.y(), t0, t1)) continue;
    for (const float t : {t0, t1}) {
      if (t <= 1e-4f || t >= 1.0f - 1e-4f) continue;
      const float z = p.z() + t * d.z();
      if (z >= c.z0 && z <= c.z1) return true;
    }
  }
  for (const Disk& k : scene.disks) {
    if (std::abs(d.z()) < 1e-12f) continue;
    const float t = (k.z - p.z()) / d.z();
    if (t <= 1e-4f || t >= 1.0f - 1e-4f) continue;
    const float lx = p.x() + t * d.x() - k.x, ly = p.y() + t * d.y() - k.y;
    if (lx * lx + ly * ly <= k.r * k.r) return true;
  }
  return false;
}

// The fraction of a lamp's square panel visible from p (soft shadows). The panel's four corners
// are tested first; when they agree (the common case, fully lit or fully shadowed) that is the
// answer, otherwise a 4 x 4 grid over the panel is.
float lamp_visibility(const Scene& scene, const Eigen::Vector3f& p, const Light& light,
                      int skip_quad, int skip_top) {
  const Eigen::Vector3f centre = light.position.cast<float>();
  if (light.size_m <= 0.0) return occluded(scene, p, centre - p, skip_quad, skip_top) ? 0.0f : 1.0f;
  const float h = 0.5f * static_cast<float>(light.size_m);
  int corners_visible = 0;
  for (const auto& [cx, cy] :
       {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, 1.0f}}) {
    const Eigen::Vector3f q = centre + Eigen::Vector3f(cx * h, cy * h, 0.0f);
    corners_visible += !occluded(scene, p, q - p, skip_quad, skip_top);
  }
  if (corners_visible == 0) return 0.0f;
  if (corners_visible == 4) return 1.0f;
  constexpr int kGrid = 4;
  int visible = 0;
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      const Eigen::Vector3f q =
          centre + Eigen::Vector3f((2.0f * (i + 0.5f) / kGrid - 1.0f) * h,
                                   (2.0f * (j + 0.5f) / kGrid - 1.0f) * h, 0.0f);
      visible += !occluded(scene, p, q - p, skip_quad, skip_top);
    }
  }
  return static_cast<float>(visible) / (kGrid * kGrid);
}

constexpr float kLampCutoffM = 12.0f;  // lamps farther than 12 m contribute < 1 %

// The light maps' texels: 5 cm on walls and objects; on floor and ceiling, which cover the floor
// plan's bounds plus kPlanMarginM (a map of x_len by y_len metres), 10 cm or coarser, so that a
// large world's bake stays bounded (~1M texels per horizontal map).
constexpr float kWallTexelM = 0.05f;
constexpr float kPlanMarginM = 1.0f;
float flat_texel_m(float x_len, float y_len) {
  return std::max(0.10f, std::sqrt(x_len * y_len / 1.0e6f));
}

// The lamps binned on a floor-plan grid of kLampCutoffM cells, so that a point gathers only the
// lamps of the 3 x 3 cells around it (a 200 m hall has thousands of lamps).
class LampGrid {
 public:
  explicit LampGrid(const std::vector<Light>& lights) : lights_(lights) {
    if (lights.empty()) return;
    Eigen::Vector2f lo = lights[0].position.head<2>().cast<float>(), hi = lo;
    for (const Light& l : lights) {
      lo = lo.cwiseMin(l.position.head<2>().cast<float>());
      hi = hi.cwiseMax(l.position.head<2>().cast<float>());
    }
    x0_ = lo.x();
    y0_ = lo.y();
    nx_ = static_cast<int>((hi.x() - lo.x()) / kLampCutoffM) + 1;
    ny_ = static_cast<int>((hi.y() - lo.y()) / kLampCutoffM) + 1;
    cells_.resize(static_cast<size_t>(nx_) * ny_);
    for (size_t k = 0; k < lights.size(); ++k) {
      const auto [cx, cy] = cell_of(lights[k].position.x(), lights[k].position.y());
      cells_[static_cast<size_t>(cy) * nx_ + cx].push_back(static_cast<int>(k));
    }
  }

  // Calls f(light) for every lamp in the cells around (x, y): all those within kLampCutoffM.
  template <typename F>
  void for_each_near(float x, float y, F&& f) const {
    if (cells_.empty()) return;
    const auto [cx, cy] = cell_of(x, y);
    for (int j = std::max(0, cy - 1); j <= std::min(ny_ - 1, cy + 1); ++j) {
      for (int i = std::max(0, cx - 1); i <= std::min(nx_ - 1, cx + 1); ++i) {
        for (int k : cells_[static_cast<size_t>(j) * nx_ + i]) f(lights_[k]);
      }
    }
  }

 private:
  std::pair<int, int> cell_of(double x, double y) const {
    const auto index = [](double t, int n) {
      return t > 0.0 ? static_cast<int>(std::min(t / kLampCutoffM, n - 1.0)) : 0;
    };
    return {index(x - x0_, nx_), index(y - y0_, ny_)};
  }

  const std::vector<Light>& lights_;
  float x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
};

// Bakes irradiance (ambient + direct light with shadows) on a planar grid: texel (i, j) is at
// world point origin + (i + 0.5) * du + (j + 0.5) * dv, with the given unit normal.
// `texel(i, j, p, normal)` sets texel (i, j)'s point, just off the surface, and unit normal.
template <typename TexelPoint>
void bake_texels(const Scene& scene, const LampGrid& lamps, double ambient, LightMap& map,
                 TexelPoint&& texel, int skip_quad, int skip_top) {
  constexpr float kCutoff2 = kLampCutoffM * kLampCutoffM;
  map.irradiance.assign(static_cast<size_t>(map.nu) * map.nv, 0.0f);
#pragma omp parallel for schedule(dynamic, 4)
  for (int j = 0; j < map.nv; ++j) {
    for (int i = 0; i < map.nu; ++i) {
      Eigen::Vector3f p, normal;
      texel(i, j, p, normal);
      float e = static_cast<float>(ambient);
      lamps.for_each_near(p.x(), p.y(), [&](const Light& light) {
        const Eigen::Vector3f d = light.position.cast<float>() - p;
        const float dist2 = d.squaredNorm();
        if (dist2 > kCutoff2 || dist2 < 1e-8f) return;
        const float cos_in = normal.dot(d);
        if (cos_in <= 0.0f) return;
        const float visible = lamp_visibility(scene, p, light, skip_quad, skip_top);
        if (visible <= 0.0f) return;
        e += visible * static_cast<float>(light.intensity) * cos_in / (dist2 * std::sqrt(dist2));
      });
      map.irradiance[static_cast<size_t>(j) * map.nu + i] = e;
    }
  }
  // Texel centres just behind a wall (the texel straddles the wall's base) see no lamp; their
  // bilinear weight would draw a dark seam along every floor-wall boundary. Give each unlit texel
  // the mean of its lit neighbours (real shadows lose at most one texel of sharpness).
  const float unlit = static_cast<float>(ambient) + 1e-6f;
  std::vector<float> fixed = map.irradiance;
  for (int j = 0; j < map.nv; ++j) {
    for (int i = 0; i < map.nu; ++i) {
      if (map.irradiance[static_cast<size_t>(j) * map.nu + i] > unlit) continue;
      float sum = 0.0f;
      int count = 0;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || jj < 0 || ii >= map.nu || jj >= map.nv) continue;
          const float v = map.irradiance[static_cast<size_t>(jj) * map.nu + ii];
          if (v > unlit) {
            sum += v;
            ++count;
          }
        }
      }
      if (count > 0) fixed[static_cast<size_t>(j) * map.nu + i] = sum / count;
    }
  }
  map.irradiance = std::move(fixed);
}

// A planar grid: texel (i, j) at origin + (i + 0.5) du + (j + 0.5) dv, facing `normal`.
void bake(const Scene& scene, const LampGrid& lamps, double ambient, LightMap& map,
          const Eigen::Vector3f& origin, const Eigen::Vector3f& du, const Eigen::Vector3f& dv,
          const Eigen::Vector3f& normal, int skip_quad, int skip_top) {
  bake_texels(
      scene, lamps, ambient, map,
      [&](int i, int j, Eigen::Vector3f& p, Eigen::Vector3f& n) {
        p = origin + (i + 0.5f) * du + (j + 0.5f) * dv + 1e-3f * normal;  // off the surface
        n = normal;
      },
      skip_quad, skip_top);
}

// A cylinder's side: texel (i, j) at arc length (i + 0.5) texel from the angle -pi, height
// z0 + (j + 0.5) texel.
void bake_cylinder(const Scene& scene, const LampGrid& lamps, double ambient, LightMap& map,
                   const CylinderSide& c) {
  const float texel = 1.0f / map.inv_texel;
  bake_texels(
      scene, lamps, ambient, map,
      [&](int i, int j, Eigen::Vector3f& p, Eigen::Vector3f& n) {
        const float angle = (i + 0.5f) * texel / c.r - static_cast<float>(M_PI);
        n = Eigen::Vector3f(std::cos(angle), std::sin(angle), 0.0f);
        p = Eigen::Vector3f(c.x, c.y, c.z0 + (j + 0.5f) * texel) + (c.r + 1e-3f) * n;
      },
      -1, -1);
}

LightMap make_grid(float u0, float v0, float u_len, float v_len, float texel) {
  LightMap map;
  map.nu = std::max(2, static_cast<int>(std::ceil(u_len / texel)));
  map.nv = std::max(2, static_cast<int>(std::ceil(v_len / texel)));
  map.inv_texel = 1.0f / texel;
  // Texel (i, j) is centred at (u0, v0) + (i + 0.5, j + 0.5) * texel; sample() measures from the
  // first centre.
  map.u0 = u0 + 0.5f * texel;
  map.v0 = v0 + 0.5f * texel;
  return map;
}

// Adds a cylinder's side (and its top disk when `with_top`) to the scene, light maps unbaked.
void add_cylinder(Scene& scene, const Cylinder& c, double z0, bool with_top) {
  const float x = static_cast<float>(c.center.x()), y = static_cast<float>(c.center.y());
  const float r = static_cast<float>(c.radius_m), z1 = static_cast<float>(c.height_m);
  const float albedo = static_cast<float>(c.albedo);
  scene.cylinders.push_back({x, y, r, static_cast<float>(z0), z1, albedo, -1});
  if (with_top) scene.disks.push_back({x, y, r, z1, albedo, -1});
}

// Bakes the light maps of cylinders [cylinder_begin, end) and disks [disk_begin, end).
void bake_round(Scene& scene, const LampGrid& lamps, double ambient, float texel,
                size_t cylinder_begin, size_t disk_begin) {
  for (size_t ci = cylinder_begin; ci < scene.cylinders.size(); ++ci) {
    CylinderSide& c = scene.cylinders[ci];
    LightMap map = make_grid(0.0f, c.z0, 2.0f * static_cast<float>(M_PI) * c.r, c.z1 - c.z0, texel);
    bake_cylinder(scene, lamps, ambient, map, c);
    c.lightmap = static_cast<int>(scene.maps.size());
    scene.maps.push_back(std::move(map));
  }
  for (size_t di = disk_begin; di < scene.disks.size(); ++di) {
    Disk& k = scene.disks[di];
    LightMap map = make_grid(-k.r, -k.r, 2 * k.r, 2 * k.r, texel);
    const float t = 1.0f / map.inv_texel;
    bake(scene, lamps, ambient, map, Eigen::Vector3f(k.x - k.r, k.y - k.r, k.z), {t, 0, 0},
         {0, t, 0}, {0, 0, 1}, -1, -1);
    k.lightmap = static_cast<int>(scene.maps.size());
    scene.maps.push_back(std::move(map));
  }
}

Scene build_scene(const World& world, const RenderOptions& options) {
  Scene scene;
  scene.ceiling_z = static_cast<float>(world.ceiling_height_m);
  scene.floor_albedo = static_cast<float>(world.floor_albedo);
  scene.ceiling_albedo = static_cast<float>(world.ceiling_albedo);

  const auto add_quad = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z1,
                            double albedo, double z0 = 0.0) {
    Quad q{};
    q.p0x = static_cast<float>(a.x());
    q.p0y = static_cast<float>(a.y());
    q.ex = static_cast<float>(b.x() - a.x());
    q.ey = static_cast<float>(b.y() - a.y());
    q.length = static_cast<float>((b - a).norm());
    q.z0 = static_cast<float>(z0);
    q.z1 = static_cast<float>(z1);
    q.albedo = static_cast<float>(albedo);
    q.panel_begin = q.panel_end = static_cast<int>(scene.decals.size());
    scene.quads.push_back(q);
    return scene.quads.size() - 1;
  };

  for (const Wall& w : world.walls) {
    const size_t qi = add_quad(w.from, w.to, w.height_m, w.albedo);
    Quad& q = scene.quads[qi];
    const Eigen::Vector2d e = (w.to - w.from) / (w.to - w.from).norm();
    for (const Panel& p : world.panels) {
      if (distance_to_segment(p.from, w.from, w.to) > 0.01 ||
          distance_to_segment(p.to, w.from, w.to) > 0.01) {
        continue;
      }
      const float s_a = static_cast<float>((p.from - w.from).dot(e));
      const float s_b = static_cast<float>((p.to - w.from).dot(e));
      scene.decals.push_back({std::min(s_a, s_b), std::max(s_a, s_b),
                              static_cast<float>(p.bottom_m), static_cast<float>(p.top_m),
                              static_cast<float>(p.albedo)});
    }
    q.panel_end = static_cast<int>(scene.decals.size());
  }
  for (const Box& box : world.boxes) {
    const auto c = box.corners();
    for (size_t i = 0; i < 4; ++i) add_quad(c[i], c[(i + 1) % 4], box.height_m, box.albedo);
    scene.tops.push_back(
        {static_cast<float>(box.center.x()), static_cast<float>(box.center.y()),
         static_cast<float>(std::cos(box.yaw_rad)), static_cast<float>(std::sin(box.yaw_rad)),
         static_cast<float>(0.5 * box.size_m.x()), static_cast<float>(0.5 * box.size_m.y()),
         static_cast<float>(box.height_m), static_cast<float>(box.albedo), -1});
  }
  for (const Cylinder& c : world.cylinders) add_cylinder(scene, c, 0.0, true);
  for (const Table& table : world.tables) {
    // The top: a slab (four sides, the upper face and the underside) on four legs (no top disk:
    // the slab hides it).
    const double bottom = table.height_m - table.top_thickness_m;
    const auto c = table.footprint().corners();
    for (size_t i = 0; i < 4; ++i) {
      add_quad(c[i], c[(i + 1) % 4], table.height_m, table.albedo, bottom);
    }
    for (const double z : {table.height_m, bottom}) {
      scene.tops.push_back(
          {static_cast<float>(table.center.x()), static_cast<float>(table.center.y()),
           static_cast<float>(std::cos(table.yaw_rad)), static_cast<float>(std::sin(table.yaw_rad)),
           static_cast<float>(0.5 * table.size_m.x()), static_cast<float>(0.5 * table.size_m.y()),
           static_cast<float>(z), static_cast<float>(table.albedo), -1,
           z == bottom ? -1.0f : 1.0f});
    }
    for (const Cylinder& leg : table.legs()) add_cylinder(scene, leg, 0.0, false);
  }

  // Light maps. Floor and ceiling cover the floor plan's bounds plus a margin; beyond it the
  // edge texel is repeated (only ever seen at a great distance).
  const auto [lo, hi] = floor_plan_bounds(world);
  const float margin = kPlanMarginM;
  const float fx0 = static_cast<float>(lo.x()) - margin, fy0 = static_cast<float>(lo.y()) - margin;
  const float fxl = static_cast<float>(hi.x() - lo.x()) + 2 * margin;
  const float fyl = static_cast<float>(hi.y() - lo.y()) + 2 * margin;
  const float flat_texel = flat_texel_m(fxl, fyl);
  const float wall_texel = kWallTexelM;
  const double ambient = options.ambient;
  const LampGrid lights(world.lights);

  scene.floor_map = make_grid(fx0, fy0, fxl, fyl, flat_texel);
  bake(scene, lights, ambient, scene.floor_map, {fx0, fy0, 0.0f},
       {1.0f / scene.floor_map.inv_texel, 0, 0}, {0, 1.0f / scene.floor_map.inv_texel, 0},
       {0, 0, 1}, -1, -1);
  scene.ceiling_map = make_grid(fx0, fy0, fxl, fyl, flat_texel);
  bake(scene, lights, ambient, scene.ceiling_map, {fx0, fy0, scene.ceiling_z},
       {1.0f / scene.ceiling_map.inv_texel, 0, 0}, {0, 1.0f / scene.ceiling_map.inv_texel, 0},
       {0, 0, -1}, -1, -1);

  for (size_t qi = 0; qi < scene.quads.size(); ++qi) {
    Quad& q = scene.quads[qi];
    const Eigen::Vector3f along(q.ex / q.length, q.ey / q.length, 0.0f);
    const Eigen::Vector3f left(-along.y(), along.x(), 0.0f);
    for (int side = 0; side < 2; ++side) {
      LightMap map = make_grid(0.0f, q.z0, q.length, q.z1 - q.z0, wall_texel);
      const float texel = 1.0f / map.inv_texel;
      bake(scene, lights, ambient, map, {q.p0x, q.p0y, q.z0}, along * texel, {0, 0, texel},
           side == 0 ? left : Eigen::Vector3f(-left), static_cast<int>(qi), -1);
      q.lightmap[side] = static_cast<int>(scene.maps.size());
      scene.maps.push_back(std::move(map));
    }
  }
  for (size_t ti = 0; ti < scene.tops.size(); ++ti) {
    TopRect& r = scene.tops[ti];
    LightMap map = make_grid(-r.hx, -r.hy, 2 * r.hx, 2 * r.hy, wall_texel);
    const float texel = 1.0f / map.inv_texel;
    const Eigen::Vector3f ax(r.cx, r.sx, 0.0f), ay(-r.sx, r.cx, 0.0f);
    const Eigen::Vector3f origin = Eigen::Vector3f(r.x, r.y, r.z) - r.hx * ax - r.hy * ay;
    bake(scene, lights, ambient, map, origin, ax * texel, ay * texel, {0, 0, r.normal_z}, -1,
         static_cast<int>(ti));
    r.lightmap = static_cast<int>(scene.maps.size());
    scene.maps.push_back(std::move(map));
  }
  bake_round(scene, lights, ambient, wall_texel, 0, 0);
  return scene;
}

}  // namespace

double estimated_bake_tests(const World& world) {
  // The occluders every shadow ray is tested against (occluded(): no spatial index).
  const double occluders = static_cast<double>(world.walls.size()) + 5.0 * world.boxes.size() +
                           2.0 * world.cylinders.size() + 10.0 * world.tables.size();
  // The lamps near each floor-plan cell of kLampCutoffM (its 3 x 3 neighbourhood, as LampGrid).
  const auto [lo, hi] = floor_plan_bounds(world);
  const int nx = static_cast<int>((hi.x() - lo.x()) / kLampCutoffM) + 1;
  const int ny = static_cast<int>((hi.y() - lo.y()) / kLampCutoffM) + 1;
  const auto cell = [&](const Eigen::Vector2d& p) {
    const int i = std::clamp(static_cast<int>((p.x() - lo.x()) / kLampCutoffM), 0, nx - 1);
    const int j = std::clamp(static_cast<int>((p.y() - lo.y()) / kLampCutoffM), 0, ny - 1);
    return static_cast<size_t>(j) * nx + i;
  };
  std::vector<double> lamps(static_cast<size_t>(nx) * ny, 0.0), near(lamps.size(), 0.0);
  for (const Light& l : world.lights) lamps[cell(l.position.head<2>())] += 1.0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      for (int b = std::max(0, j - 1); b <= std::min(ny - 1, j + 1); ++b) {
        for (int a = std::max(0, i - 1); a <= std::min(nx - 1, i + 1); ++a)
          near[static_cast<size_t>(j) * nx + i] += lamps[static_cast<size_t>(b) * nx + a];
      }
    }
  }
  // The texels of each cell times its lamps: floor and ceiling spread over the plan (at most
  // ~1M texels each, as build_scene), the walls' and the objects' sides where they stand.
  const double x_len = hi.x() - lo.x() + 2.0 * kPlanMarginM;
  const double y_len = hi.y() - lo.y() + 2.0 * kPlanMarginM;
  const double area = x_len * y_len;
  const double flat_texel = flat_texel_m(static_cast<float>(x_len), static_cast<float>(y_len));
  const double cell_area = kLampCutoffM * kLampCutoffM;
  double work = 0.0;
  for (double n : near) work += 2.0 * std::min(area, cell_area) / (flat_texel * flat_texel) * n;
  const auto side = [&](const Eigen::Vector2d& at, double length_m, double height_m) {
    work += 2.0 * std::ceil(length_m / kWallTexelM) * std::ceil(height_m / kWallTexelM) *
            near[cell(at)];
  };
  for (const Wall& w : world.walls) side(0.5 * (w.from + w.to), (w.to - w.from).norm(), w.height_m);
  for (const Box& b : world.boxes) side(b.center, 2.0 * (b.size_m.x() + b.size_m.y()), b.height_m);
  for (const Table& t : world.tables) side(t.center, 4.0 * (t.size_m.x() + t.size_m.y()), 1.0);
  for (const Cylinder& c : world.cylinders) side(c.center, 2.0 * M_PI * c.radius_m, c.height_m);
  // Four corner rays per lamp (the soft-shadow grid only where they disagree).
  return work * 4.0 * occluders;
}

namespace {

// The effects of RenderOptions that act on shading (0: off).
struct SurfaceEffects {
  float texture_contrast = 0.0f;
  float pixel_angle_rad = 0.0f;  // one pixel's angular size, for the texture's footprint
  float floor_gloss = 0.0f;
};

inline uint32_t lattice_hash(int x, int y, uint32_t octave) {
  uint32_t h = octave * 0x9E3779B9u ^ static_cast<uint32_t>(x) * 0x8DA6B343u ^
               static_cast<uint32_t>(y) * 0xD8163841u;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}

// Value noise in [-1, 1] on the unit lattice of the plane: random values at the lattice points,
// interpolated with the quintic fade (continuous first and second derivatives: no creases).
inline float value_noise(float x, float y, uint32_t octave) {
  // floor() by truncation (std::floor is a library call without SSE4.1).
  const auto lattice = [](float t) {
    const int i = static_cast<int>(t);
    return i - (t < static_cast<float>(i));
  };
  const int ix = lattice(x), iy = lattice(y);
  const auto fade = [](float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); };
  const float u = fade(x - ix), v = fade(y - iy);
  const auto at = [&](int dx, int dy) {
    return static_cast<float>(lattice_hash(ix + dx, iy + dy, octave)) * (2.0f / 4294967295.0f) -
           1.0f;
  };
  const float bottom = at(0, 0) + u * (at(1, 0) - at(0, 0));
  const float top = at(0, 1) + u * (at(1, 1) - at(0, 1));
  return bottom + v * (top - bottom);
}

// 1 + c * n(p), n a sum of value-noise octaves (weights summing to 1, so n stays in [-1, 1]) of
// the surface point p in the surface's plane: (a, b) = A p, A a 2 x 3 map from the world that
// depends on the plane only (shade() below), so planes that coincide share one texture and
// parallel ones get unrelated ones. An octave fades out where the pixel's footprint on the
// surface exceeds a quarter of its wavelength (gone at half of it), so distant and grazing
// surfaces do not shimmer from frame to frame.
inline float texture_factor(float contrast, float a, float b, float footprint_m) {
  constexpr float kWavelength[] = {0.20f, 0.07f, 0.025f};
  constexpr float kWeight[] = {0.5f, 0.3f, 0.2f};
  float n = 0.0f;
  for (int o = 0; o < 3; ++o) {
    const float keep = std::clamp(2.0f - 4.0f * footprint_m / kWavelength[o], 0.0f, 1.0f);
    if (keep <= 0.0f) continue;
    const float inv = 1.0f / kWavelength[o];
    n += kWeight[o] * keep * value_noise(a * inv, b * inv, static_cast<uint32_t>(o));
  }
  return 1.0f + contrast * n;
}

// trace() for the cylinders' sides and top disks, out of line so that trace(), the default
// worlds' path, stays as it was.
[[gnu::noinline]] void trace_round(const Scene& scene, float ox, float oy, float oz, float dx,
                                   float dy, float dz, Hit& hit) {
  for (size_t i = 0; i < scene.cylinders.size(); ++i) {
    const CylinderSide& c = scene.cylinders[i];
    float t, t_exit;
    if (!cylinder_crossings(c, ox, oy, dx, dy, t, t_exit)) continue;
    if (!(t > 0.0f && t < hit.t)) continue;  // only the outside is ever seen
    const float z = oz + t * dz;
    if (z < c.z0 || z > c.z1) continue;
    hit.t = t;
    hit.kind = kCylinder;
    hit.index = static_cast<int>(i);
  }
  if (dz != 0.0f) {
    for (size_t i = 0; i < scene.disks.size(); ++i) {
      const Disk& k = scene.disks[i];
      const float t = (k.z - oz) / dz;
      if (!(t > 0.0f && t < hit.t)) continue;
      const float lx = ox + t * dx - k.x, ly = oy + t * dy - k.y;
      if (lx * lx + ly * ly <= k.r * k.r) {
        hit.t = t;
        hit.kind = kDisk;
        hit.index = static_cast<int>(i);
      }
    }
  }
}

// A frame's quads nearest first, seen from a point of the floor plan (the camera's): a ray from
// within `slack` of that point that has found a hit at floor-plan distance D cannot hit a quad
// whose nearest point is farther than D + slack, so trace() stops there. Exact, and in a
// building of many walls a ray tests the few around the camera instead of all of them.
struct QuadOrder {
  std::vector<int> index;     // into Scene::quads
  std::vector<float> near_m;  // each one's floor-plan distance from the point, increasing
};

QuadOrder quad_order(const Scene& scene, const Eigen::Vector2d& point) {
  std::vector<std::pair<float, int>> by_distance(scene.quads.size());
  for (size_t i = 0; i < scene.quads.size(); ++i) {
    const Quad& q = scene.quads[i];
    const Eigen::Vector2d a(q.p0x, q.p0y), b(q.p0x + q.ex, q.p0y + q.ey);
    by_distance[i] = {static_cast<float>(distance_to_segment(point, a, b)), static_cast<int>(i)};
  }
  std::sort(by_distance.begin(), by_distance.end());
  QuadOrder order;
  for (const auto& [d, i] : by_distance) {
    order.near_m.push_back(d);
    order.index.push_back(i);
  }
  return order;
}

// Nearest intersection of the ray o + t d (t > 0) with the scene; `order` is the scene's quads
// ordered from a point within `slack_m` of o (floor plan).
// kRound: the scene has cylinders or disks (chosen once per frame, so that samples in worlds
// without any never test for them).
template <bool kRound>
inline Hit trace(const Scene& scene, const QuadOrder& order, float slack_m, float ox, float oy,
                 float oz, float dx, float dy, float dz) {
  Hit hit;
  if (dz < 0.0f) {
    hit.t = -oz / dz;
    hit.kind = kFloor;
  } else if (dz > 0.0f) {
    hit.t = (scene.ceiling_z - oz) / dz;
    hit.kind = kCeiling;
  }
  const Quad* quads = scene.quads.data();
  const float plan_speed = std::hypot(dx, dy);  // floor-plan distance per unit of t
  const int n = static_cast<int>(order.index.size());
  for (int k = 0; k < n; ++k) {
    if (order.near_m[k] - slack_m > hit.t * plan_speed) break;
    const int i = order.index[k];
    const Quad& q = quads[i];
    const float denom = dx * q.ey - dy * q.ex;
    if (denom == 0.0f) continue;
    const float inv = 1.0f / denom;
    const float wx = q.p0x - ox, wy = q.p0y - oy;
    const float t = (wx * q.ey - wy * q.ex) * inv;
    if (!(t > 0.0f && t < hit.t)) continue;
    const float s = (wx * dy - wy * dx) * inv;
    if (s < 0.0f || s > 1.0f) continue;
    const float z = oz + t * dz;
    if (z < q.z0 || z > q.z1) continue;
    hit.t = t;
    hit.kind = kQuad;
    hit.index = i;
    hit.s = s * q.length;
  }
  if (dz != 0.0f) {
    for (size_t i = 0; i < scene.tops.size(); ++i) {
      const TopRect& r = scene.tops[i];
      const float t = (r.z - oz) / dz;
      if (!(t > 0.0f && t < hit.t)) continue;
      const float lx = ox + t * dx - r.x, ly = oy + t * dy - r.y;
      if (std::abs(r.cx * lx + r.sx * ly) <= r.hx && std::abs(-r.sx * lx + r.cx * ly) <= r.hy) {
        hit.t = t;
        hit.kind = kTop;
        hit.index = static_cast<int>(i);
      }
    }
  }
  if constexpr (kRound) trace_round(scene, ox, oy, oz, dx, dy, dz, hit);
  return hit;
}

// shade() for a cylinder's side or top disk at (x, y, z), kept out of line so that shade(), the
// default worlds' path, stays as small as it was.
[[gnu::noinline]] float shade_round(const Scene& scene, const Hit& hit, float x, float y, float z,
                                    float dx, float dy, float dz, const SurfaceEffects& fx,
                                    float path_m) {
  // As shade()'s texture: the footprint is the pixel's angular size times the distance, stretched
  // by the obliquity.
  const auto texture = [&](float a, float b, float plane_offset, float cos_incidence) {
    if (fx.texture_contrast <= 0.0f) return 1.0f;
    const float footprint =
        (path_m + hit.t) * fx.pixel_angle_rad / std::max(std::abs(cos_incidence), 0.05f);
    return texture_factor(fx.texture_contrast, a + 7.3f * plane_offset, b + 11.9f * plane_offset,
                          footprint);
  };
  if (hit.kind == kDisk) {
    const Disk& k = scene.disks[hit.index];
    return k.albedo * texture(x, y, k.z, dz) * scene.maps[k.lightmap].sample(x - k.x, y - k.y);
  }
  // Texture coordinates: arc length and height (the plane offset tells cylinders apart).
  const CylinderSide& c = scene.cylinders[hit.index];
  const float nx = (x - c.x) / c.r, ny = (y - c.y) / c.r;
  const float arc = (std::atan2(ny, nx) + static_cast<float>(M_PI)) * c.r;
  return c.albedo * texture(arc, z, 0.37f * c.x + 0.61f * c.y, dx * nx + dy * ny) *
         scene.maps[c.lightmap].sample(arc, z);
}

// Radiance (albedo times irradiance) at a hit of the unit ray o + t d; `quad_side` says which
// side of each quad o is on (nullptr: decided here from o). `path_m` is the distance the ray
// travelled before o (a reflection's), for the texture's footprint.
template <bool kRound>
[[gnu::always_inline]] inline float shade(const Scene& scene, const Hit& hit, float ox, float oy,
                                          float oz, float dx, float dy, float dz,
                                          const unsigned char* quad_side, const SurfaceEffects& fx,
                                          float path_m = 0.0f) {
  const float x = ox + hit.t * dx, y = oy + hit.t * dy;
  // The texture at plane coordinates (a, b) and, to tell parallel planes apart, the plane's
  // offset along its normal. The pixel's footprint on the surface is its angular size times the
  // distance, stretched by the obliquity (capped at 20x).
  const auto texture = [&](float a, float b, float plane_offset, float cos_incidence) {
    if (fx.texture_contrast <= 0.0f) return 1.0f;
    const float footprint =
        (path_m + hit.t) * fx.pixel_angle_rad / std::max(std::abs(cos_incidence), 0.05f);
    return texture_factor(fx.texture_contrast, a + 7.3f * plane_offset, b + 11.9f * plane_offset,
                          footprint);
  };
  switch (hit.kind) {
    case kFloor:
      return scene.floor_albedo * texture(x, y, 0.0f, dz) * scene.floor_map.sample(x, y);
    case kCeiling:
      return scene.ceiling_albedo * texture(x, y, scene.ceiling_z, dz) *
             scene.ceiling_map.sample(x, y);
    case kQuad: {
      const Quad& q = scene.quads[hit.index];
      const float z = oz + hit.t * dz;
      float albedo = q.albedo;
      for (int k = q.panel_begin; k < q.panel_end; ++k) {
        const Decal& p = scene.decals[k];
        if (hit.s >= p.s0 && hit.s <= p.s1 && z >= p.z0 && z <= p.z1) albedo = p.albedo;
      }
      if (fx.texture_contrast > 0.0f) {
        // Plane coordinates: along the quad's direction and up; offset: the plane's distance
        // from the origin (its left normal).
        const float inv_length = 1.0f / q.length;
        const float along = (x * q.ex + y * q.ey) * inv_length;
        const float offset = (q.p0y * q.ex - q.p0x * q.ey) * inv_length;
        albedo *= texture(along, z, offset, (dx * q.ey - dy * q.ex) * inv_length);
      }
      const int side = quad_side != nullptr
                           ? quad_side[hit.index]
                           : ((q.ex * (oy - q.p0y) - q.ey * (ox - q.p0x)) > 0.0f ? 0 : 1);
      return albedo * scene.maps[q.lightmap[side]].sample(hit.s, z);
    }
    case kTop: {
      const TopRect& r = scene.tops[hit.index];
      const float lx = x - r.x, ly = y - r.y;
      return r.albedo * texture(x, y, r.z, dz) *
             scene.maps[r.lightmap].sample(r.cx * lx + r.sx * ly, -r.sx * lx + r.cx * ly);
    }
    default:
      if constexpr (kRound) {
        if (hit.kind == kCylinder || hit.kind == kDisk) {
          return shade_round(scene, hit, x, y, oz + hit.t * dz, dx, dy, dz, fx, path_m);
        }
      }
      return 0.0f;
  }
}

// The radiance a sample sees: the surface it hits and, on a glossy floor, `floor_gloss` times
// what the ray mirrored about the floor plane sees from the hit point (a mirror reflection,
// anti-aliased by the pixel's samples only).
// `order` is ordered from within `slack_m` of o.
template <bool kRound>
inline float sample_radiance(const Scene& scene, const QuadOrder& order, float slack_m, float ox,
                             float oy, float oz, float dx, float dy, float dz,
                             const unsigned char* quad_side, const SurfaceEffects& fx) {
  const Hit hit = trace<kRound>(scene, order, slack_m, ox, oy, oz, dx, dy, dz);
  float v = shade<kRound>(scene, hit, ox, oy, oz, dx, dy, dz, quad_side, fx);
  if (fx.floor_gloss > 0.0f && hit.kind == kFloor) {
    const float hx = ox + hit.t * dx, hy = oy + hit.t * dy;
    // The reflection starts at the floor hit, hit.t * |d_xy| farther from the order's point.
    const float moved = hit.t * std::hypot(dx, dy);
    const Hit mirrored = trace<kRound>(scene, order, slack_m + moved, hx, hy, 0.0f, dx, dy, -dz);
    v += fx.floor_gloss *
         shade<kRound>(scene, mirrored, hx, hy, 0.0f, dx, dy, -dz, nullptr, fx, hit.t);
  }
  return v;
}

// Sub-pixel sample offsets (pixel units, around the pixel centre).
std::vector<std::array<double, 2>> sample_pattern(int spp) {
  if (spp == 1) return {{0.0, 0.0}};
  if (spp == 4) {
    // Rotated grid: no two samples share a row or column, so near-horizontal and near-vertical
    // edges get four distinct coverage levels.
    return {{-0.125, -0.375}, {0.375, -0.125}, {0.125, 0.375}, {-0.375, 0.125}};
  }
  // 4x4 stratified grid, deterministically jittered (n-rooks within strata).
  std::vector<std::array<double, 2>> pattern;
  const int perm[4] = {2, 0, 3, 1};
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      pattern.push_back(
          {(i + (perm[j] + 0.5) / 4.0) / 4.0 - 0.5, (j + (perm[i] + 0.5) / 4.0) / 4.0 - 0.5});
    }
  }
  return pattern;
}

inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

struct Renderer::Impl {
  Calibration calib;
  RenderOptions options;
  Scene scene;
  // Precomputed rays of the annulus pixels, row-major: pixel p is at (pixel_col[p], row), its
  // samples are rays[sample_begin[p] .. sample_begin[p + 1]), rows start at row_begin[row].
  std::vector<int> row_begin;
  std::vector<int> pixel_col;
  std::vector<int> sample_begin;
  std::vector<Eigen::Vector3f> rays;
  std::vector<float> vignette;  // per annulus pixel; empty when vignetting is off
  SurfaceEffects effects;
  int blur_steps = 1;  // sub-poses of the motion blur
  int traces = 1;      // per pixel: max(blur_steps, samples_per_pixel)
  // People are drawn where they are at the frame's time: added to a copy of the scene, their
  // light maps baked per frame at kPersonTexelM (lit and shadowed by the static world; they cast
  // no shadows themselves).
  std::vector<Person> people;
  std::vector<Light> lights;

  // The radiance image at `time_s` with the exposure multiplied by `exposure_factor`.
  cv::Mat radiance(const Rigid3d& world_from_robot, double exposure_factor, double time_s) const;
};

constexpr float kPersonTexelM = 0.1f;

Renderer::Renderer(const World& world, const Calibration& calib, const RenderOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.check();
  if (!(calib.mount.height_m < world.ceiling_height_m)) {
    std::ostringstream what;
    what << "the camera, " << calib.mount.height_m << " m up, must be below the ceiling of world '"
         << world.name << "', " << world.ceiling_height_m << " m";
    throw_input_error(calib.source, 0, "mount.height_m", what.str());
  }
  impl_->calib = calib;
  impl_->options = options;
  impl_->scene = build_scene(world, options);
  impl_->people = world.people;
  if (!world.people.empty()) impl_->lights = world.lights;

  const Camera& cam = calib.camera;
  const auto pattern = sample_pattern(options.samples_per_pixel);
  impl_->row_begin.assign(cam.height_px() + 1, 0);
  for (int row = 0; row < cam.height_px(); ++row) {
    impl_->row_begin[row] = static_cast<int>(impl_->pixel_col.size());
    for (int col = 0; col < cam.width_px(); ++col) {
      const int first = static_cast<int>(impl_->rays.size());
      for (const auto& [du, dv] : pattern) {
        if (auto ray = cam.unproject(Eigen::Vector2d(col + du, row + dv))) {
          impl_->rays.push_back(ray->cast<float>());
        }
      }
      if (static_cast<int>(impl_->rays.size()) > first) {
        impl_->pixel_col.push_back(col);
        impl_->sample_begin.push_back(first);
      }
    }
  }
  impl_->row_begin[cam.height_px()] = static_cast<int>(impl_->pixel_col.size());
  impl_->sample_begin.push_back(static_cast<int>(impl_->rays.size()));

  if (options.vignetting > 0.0) {
    const Eigen::Vector2d centre = cam.center_px();
    const double r_max =
        cam.annulus() ? cam.annulus()->outer_px : 0.5 * std::hypot(cam.width_px(), cam.height_px());
    impl_->vignette.resize(impl_->pixel_col.size());
    for (int row = 0; row < cam.height_px(); ++row) {
      for (int p = impl_->row_begin[row]; p < impl_->row_begin[row + 1]; ++p) {
        const double r = (Eigen::Vector2d(impl_->pixel_col[p], row) - centre).norm() / r_max;
        impl_->vignette[p] = static_cast<float>(std::max(0.0, 1.0 - options.vignetting * r * r));
      }
    }
  }
  const double pixels_per_radian = cam.median_pixels_per_radian();
  impl_->effects.texture_contrast = static_cast<float>(options.texture_contrast);
  impl_->effects.pixel_angle_rad =
      pixels_per_radian > 0.0 ? static_cast<float>(1.0 / pixels_per_radian) : 0.0f;
  impl_->effects.floor_gloss = static_cast<float>(options.floor_gloss);
  if (options.motion_blur_m > 0.0) {
    // Steps of at most 0.5 px for a surface 1 m away (RenderOptions::motion_blur_m).
    const double motion_px = options.motion_blur_m * pixels_per_radian / 1.0;
    int steps = std::clamp(1 + static_cast<int>(std::ceil(2.0 * motion_px)), 2, 16);
    // One of the steps and one of the sample positions per trace (distributed ray tracing, Cook
    // et al. 1984): steps and samples_per_pixel must divide one another so that every step and
    // every sample position gets the same number of traces.
    const int spp = options.samples_per_pixel;
    if (steps >= spp) {
      steps = (steps + spp - 1) / spp * spp;
    } else {
      while (spp % steps != 0) ++steps;
    }
    impl_->blur_steps = steps;
  }
  impl_->traces = std::max(impl_->blur_steps, options.samples_per_pixel);
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const RenderOptions& Renderer::options() const {
  return impl_->options;
}

cv::Mat Renderer::render_radiance(const Pose2& world_from_robot, double time_s) const {
  return impl_->radiance(world_from_robot.world_from_robot(), 1.0, time_s);
}

cv::Mat Renderer::Impl::radiance(const Rigid3d& world_from_robot, double exposure_factor,
                                 double time_s) const {
  const Camera& cam = calib.camera;
  Scene with_people;
  if (!people.empty()) {
    with_people = scene;
    for (const Person& person : people) add_cylinder(with_people, person.at(time_s), 0.0, true);
    bake_round(with_people, LampGrid(lights), options.ambient, kPersonTexelM,
               scene.cylinders.size(), scene.disks.size());
  }
  const Scene& frame = people.empty() ? scene : with_people;
  // The sub-poses of the motion blur: the centres of blur_steps equal parts of
  // [-L/2, +L/2] along the robot's +x (one sub-pose, the pose itself, without blur).
  struct Origin {
    float x, y, z;
    std::vector<unsigned char> quad_side;  // which side of each quad the camera is on
  };
  std::vector<Origin> origins;
  // Motion blur only translates the camera: one rotation for every sub-pose.
  const Eigen::Matrix3f world_from_cam_rotation =
      (world_from_robot.rotation * calib.mount.robot_from_cam().rotation).cast<float>();
  for (int step = 0; step < blur_steps; ++step) {
    Rigid3d sub = world_from_robot;
    if (blur_steps > 1) {
      const double along = options.motion_blur_m * ((step + 0.5) / blur_steps - 0.5);
      sub.translation += along * world_from_robot.rotation.col(0);
    }
    const Rigid3d world_from_cam = sub * calib.mount.robot_from_cam();
    Origin o{static_cast<float>(world_from_cam.translation.x()),
             static_cast<float>(world_from_cam.translation.y()),
             static_cast<float>(world_from_cam.translation.z()),
             std::vector<unsigned char>(frame.quads.size())};
    for (size_t i = 0; i < frame.quads.size(); ++i) {
      const Quad& q = frame.quads[i];
      o.quad_side[i] = (q.ex * (o.y - q.p0y) - q.ey * (o.x - q.p0x)) > 0.0f ? 0 : 1;
    }
    origins.push_back(std::move(o));
  }

  // The quads ordered from the pose's camera centre; the slack covers the blur's sub-poses (plus
  // a millimetre for rounding).
  const Eigen::Vector2d centre =
      (world_from_robot * calib.mount.robot_from_cam()).translation.head<2>();
  const QuadOrder order = quad_order(frame, centre);
  float order_slack = 1e-3f;
  for (const Origin& o : origins) {
    order_slack = std::max(order_slack,
                           static_cast<float>((Eigen::Vector2d(o.x, o.y) - centre).norm()) + 1e-3f);
  }
  cv::Mat out(cam.height_px(), cam.width_px(), CV_32FC1, cv::Scalar(0));
  const float gain = static_cast<float>(255.0 * options.exposure * exposure_factor / traces);
  const Eigen::Vector3f* ray_data = rays.data();
  // The rows, traced with or without the cylinders and disks: one instantiation each, so that
  // samples in worlds without any never test for them (the render bench's cost stays within a
  // few per cent of what it was).
  const auto trace_rows = [&](auto round_tag) {
    constexpr bool kRound = decltype(round_tag)::value;
#pragma omp parallel for schedule(dynamic, 8)
    for (int row = 0; row < cam.height_px(); ++row) {
      float* dst = out.ptr<float>(row);
      for (int p = row_begin[row]; p < row_begin[row + 1]; ++p) {
        // Trace j: sample position j mod samples_per_pixel (a pixel at the annulus' rim may have
        // fewer valid ones: the missing ones count as black, coverage) at step j mod blur_steps.
        float sum = 0.0f;
        const int samples = sample_begin[p + 1] - sample_begin[p];
        for (int j = 0; j < traces; ++j) {
          const int k = j % options.samples_per_pixel;
          if (k >= samples) continue;
          const Origin& o = origins[j % blur_steps];
          const Eigen::Vector3f& r = ray_data[sample_begin[p] + k];
          const Eigen::Vector3f d = world_from_cam_rotation * r;
          sum += sample_radiance<kRound>(frame, order, order_slack, o.x, o.y, o.z, d.x(), d.y(),
                                         d.z(), o.quad_side.data(), effects);
        }
        float v = gain * sum;
        if (!vignette.empty()) v *= vignette[p];  // before clipping: the lens dims, then the sensor
        dst[pixel_col[p]] = std::min(255.0f, v);
      }
    }
  };
  if (!frame.cylinders.empty() || !frame.disks.empty()) {
    trace_rows(std::true_type{});
  } else {
    trace_rows(std::false_type{});
  }
  return out;
}

cv::Mat Renderer::render(const Pose2& world_from_robot, uint64_t seed, double time_s) const {
  return render(world_from_robot.world_from_robot(), seed, time_s);
}

cv::Mat Renderer::render(const Rigid3d& world_from_robot, uint64_t seed, double time_s) const {
  const Impl& im = *impl_;
  double exposure_factor = 1.0;
  if (im.options.exposure_jitter > 0.0) {
    // The frame's automatic exposure, from its own stream of the seed (apart from the noise's).
    uint64_t state = seed ^ 0x6A09E667F3BCC909ull;
    const double u = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
    exposure_factor = 1.0 + im.options.exposure_jitter * (2.0 * u - 1.0);
  }
  return expose(im.radiance(world_from_robot, exposure_factor, time_s), seed);
}

cv::Mat Renderer::expose(cv::Mat radiance, uint64_t seed) const {
  const Impl& im = *impl_;
  if (im.options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), im.options.blur_sigma_px);
  }
  const Camera& cam = im.calib.camera;
  cv::Mat out(cam.height_px(), cam.width_px(), CV_8UC1, cv::Scalar(0));
  const float sigma = static_cast<float>(im.options.noise_sigma);
#pragma omp parallel for schedule(static)
  for (int row = 0; row < cam.height_px(); ++row) {
    // One generator per row, seeded from (seed, row): the same image for any thread count. The
    // seed is hashed: seeded with a plain (seed, row) sum, row r + 1's sequence would be row r's
    // one draw later (splitmix64 steps by the same constant), noise correlated along the rows.
    uint64_t mix =
        seed * 0x2545F4914F6CDD1Dull + static_cast<uint64_t>(row) * 0xD1B54A32D192ED03ull;
    uint64_t state = splitmix64(mix);
    const float* src = radiance.ptr<float>(row);
    unsigned char* dst = out.ptr<unsigned char>(row);
    float spare = 0.0f;
    bool has_spare = false;
    for (int p = im.row_begin[row]; p < im.row_begin[row + 1]; ++p) {
      const int col = im.pixel_col[p];
      float v = src[col];
      if (sigma > 0.0f) {
        float n;
        if (has_spare) {
          n = spare;
          has_spare = false;
        } else {
          // Box-Muller: two normals from two uniforms in (0, 1].
          const double u1 = (static_cast<double>(splitmix64(state) >> 11) + 1.0) * 0x1.0p-53;
          const double u2 = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
          const double radius = std::sqrt(-2.0 * std::log(u1));
          n = static_cast<float>(radius * std::cos(2.0 * M_PI * u2));
          spare = static_cast<float>(radius * std::sin(2.0 * M_PI * u2));
          has_spare = true;
        }
        v += sigma * n;
      }
      dst[col] = static_cast<unsigned char>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  if (im.options.jpeg_quality > 0) {
    std::vector<unsigned char> jpeg;
    if (!cv::imencode(".jpg", out, jpeg, {cv::IMWRITE_JPEG_QUALITY, im.options.jpeg_quality})) {
      throw std::runtime_error("renderer: JPEG encoding failed");
    }
    out = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
    if (out.empty()) throw std::runtime_error("renderer: JPEG decoding failed");
  }
  return out;
}

}  // namespace omninav::sim
