#include "edges/edge_points.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "camera/image.h"
#include "common/error.h"
#include "common/units.h"
#include "edges/canny.h"
#include "geometry/bearing.h"

namespace omninav {

void EdgeOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw_input_error("edge options", 0, field, why);
  };
  if (!(canny_low > 0.0 && canny_high >= canny_low))
    bad("canny_low", "need 0 < canny_low <= canny_high");
  if (pixel_step < 1) bad("pixel_step", "must be >= 1");
  if (!(mask_margin_px >= 0.0)) bad("mask_margin_px", "must be >= 0");
  if (patch_radius_px < 1 || patch_radius_px > 10) bad("patch_radius_px", "must be in [1, 10]");
  if (!(min_depth_m > 0.0 && max_depth_m > min_depth_m))
    bad("min_depth_m", "need 0 < min_depth_m < max_depth_m");
  if (!(sample_spacing_px > 0.0)) bad("sample_spacing_px", "must be > 0");
  if (!(search_px > 0.0)) bad("search_px", "must be > 0");
  if (!(min_score > -1.0 && min_score < 1.0)) bad("min_score", "must be in (-1, 1)");
  if (!(ambiguity_margin >= 0.0)) bad("ambiguity_margin", "must be >= 0");
  if (!(hypothesis_margin >= 0.0)) bad("hypothesis_margin", "must be >= 0");
  if (!(ambiguity_separation_px > 0.0)) bad("ambiguity_separation_px", "must be > 0");
  if (max_hypotheses < 1) bad("max_hypotheses", "must be >= 1");
  if (!(min_edge_curve_angle_deg >= 0.0 && min_edge_curve_angle_deg < 90.0)) {
    bad("min_edge_curve_angle_deg", "must be in [0, 90)");
  }
  if (!(min_parallax_deg >= 0.0)) bad("min_parallax_deg", "must be >= 0");
  if (min_frames < 2) bad("min_frames", "must be >= 2");
  if (!(localization_sigma_px > 0.0)) bad("localization_sigma_px", "must be > 0");
  if (!(motion_angle_sigma_deg >= 0.0 && motion_angle_sigma_deg < 90.0)) {
    bad("motion_angle_sigma_deg", "must be in [0, 90)");
  }
}

namespace {

// A zero-mean, unit-norm template of (2r+1)^2 bilinear samples around a sub-pixel position.
class Patch {
 public:
  explicit Patch(int radius) : r_(radius), n_((2 * radius + 1) * (2 * radius + 1)), v_(n_) {}

  // Samples `image` (CV_32F) around q; false when it does not fit or is flat.
  bool sample(const cv::Mat& image, const Eigen::Vector2d& q) {
    const double xf = std::floor(q.x()), yf = std::floor(q.y());
    const int x0 = static_cast<int>(xf), y0 = static_cast<int>(yf);
    if (x0 - r_ < 0 || y0 - r_ < 0 || x0 + r_ + 1 >= image.cols || y0 + r_ + 1 >= image.rows) {
      return false;
    }
    const float fx = static_cast<float>(q.x() - xf), fy = static_cast<float>(q.y() - yf);
    const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
    int i = 0;
    float sum = 0;
    for (int dy = -r_; dy <= r_; ++dy) {
      const float* a = image.ptr<float>(y0 + dy) + x0;
      const float* b = image.ptr<float>(y0 + dy + 1) + x0;
      for (int dx = -r_; dx <= r_; ++dx, ++i) {
        v_[i] = w00 * a[dx] + w01 * a[dx + 1] + w10 * b[dx] + w11 * b[dx + 1];
        sum += v_[i];
      }
    }
    const float mean = sum / n_;
    float norm2 = 0;
    for (float& x : v_) {
      x -= mean;
      norm2 += x * x;
    }
    if (norm2 < 1e-3f * n_) return false;  // flat: no information to match
    const float inv = 1.0f / std::sqrt(norm2);
    for (float& x : v_) x *= inv;
    return true;
  }

  // Zero-mean normalised cross-correlation with another sampled patch.
  float zncc(const Patch& other) const {
    float s = 0;
    for (int i = 0; i < n_; ++i) s += v_[i] * other.v_[i];
    return s;
  }

 private:
  int r_, n_;
  std::vector<float> v_;
};

struct FramePose {
  int frame;
  Rigid3d camk_from_cam0;
};

using Outcome = EdgeOutcome;

}  // namespace

EdgeOptions EdgeOptions::at_scale(double s) const {
  EdgeOptions o = *this;
  o.pixel_step = scale_px(pixel_step, s, 1);
  o.mask_margin_px = scale_px(mask_margin_px, s);
  o.patch_radius_px = std::clamp(scale_px(patch_radius_px, s, 1), 1, 10);
  o.sample_spacing_px = scale_px(sample_spacing_px, s);
  o.search_px = scale_px(search_px, s);
  o.ambiguity_separation_px = scale_px(ambiguity_separation_px, s);
  return o;
}

// The epipolar search's fixed choices, each with its reason.
// The curve's length in pixels, from this many chords: enough to size the sampling of a curve
// that bends across a mirror image.
constexpr int kCurveLengthChords = 8;
// Samples along one search window: at least three (a peak needs two neighbours), at most 800 (a
// whole-range search on a long curve; beyond it the spacing grows instead).
constexpr int kMinCurveSamples = 3;
constexpr int kMaxCurveSamples = 800;
// A score below any ZNCC (which lies in [-1, 1]): no sample at this place of the curve.
constexpr double kNoScore = -2.0;
// The relative step in inverse depth at which a match's pixels-per-inverse-depth gain is measured.
constexpr double kGainStep = 1e-3;
// Two hypotheses followed equally far whose inverse depths differ by more than this fraction are
// different edges: the data cannot tell which one this pixel sees.
constexpr double kDistinctDepthFraction = 0.1;
// The smallest parallax (radians) the depth's motion term divides by: a point seen along the
// baseline has an unbounded depth uncertainty, capped here (and refused by min_parallax_deg).
constexpr double kMinParallaxForSigmaRad = 1e-3;

EdgeResult measure_edges(const std::vector<cv::Mat>& images, const Camera& camera,
                         const std::vector<std::optional<Rigid3d>>& cam0_from_camk,
                         const EdgeOptions& reference_options, double units_per_metre) {
  reference_options.check();
  const EdgeOptions options = reference_options.at_scale(camera.pixel_scale());
  if (!(units_per_metre > 0.0))
    throw_input_error("edge options", 0, "units_per_metre", "must be > 0");
  const auto start = std::chrono::steady_clock::now();
  EdgeResult result;
  if (images.empty() || images[0].empty() || cam0_from_camk.size() != images.size()) return result;
  for (const cv::Mat& image : images) {
    if (!image.empty() && (image.cols != camera.width_px() || image.rows != camera.height_px())) {
      throw_input_error("edge stage", 0, "image",
                        "the image is " + std::to_string(image.cols) + "x" +
                            std::to_string(image.rows) + ", the camera " +
                            std::to_string(camera.width_px()) + "x" +
                            std::to_string(camera.height_px()));
    }
  }

  std::vector<FramePose> poses;
  for (size_t k = 1; k < images.size(); ++k) {
    if (cam0_from_camk[k] && !images[k].empty()) {
      poses.push_back({static_cast<int>(k), cam0_from_camk[k]->inverse()});
    }
  }
  if (poses.empty()) return result;
  const Eigen::Vector3d baseline = cam0_from_camk[poses.back().frame]->translation;
  if (baseline.norm() <= 0.0) return result;
  const double rho_min = 1.0 / (options.max_depth_m * units_per_metre);
  const double rho_max = 1.0 / (options.min_depth_m * units_per_metre);

  // One grey 8-bit copy per frame (what Canny needs), and a float copy for the templates.
  std::vector<cv::Mat> grays(images.size()), frames(images.size());
  for (size_t k = 0; k < images.size(); ++k) {
    if (images[k].empty()) continue;
    grays[k] = to_gray8(images[k]);
    grays[k].convertTo(frames[k], CV_32F);
  }

  // Canny edges of frame 0 and their gradient directions.
  const cv::Mat& gray0 = grays[0];
  const cv::Mat edges =
      canny_edge_map(gray0, options.canny_low, options.canny_high, camera.valid_mask());
  cv::Mat gx, gy;
  cv::Sobel(frames[0], gx, CV_32F, 1, 0, 3);
  cv::Sobel(frames[0], gy, CV_32F, 0, 1, 3);
  std::vector<Eigen::Vector2i> candidates;
  const cv::Mat valid = camera.valid_mask(options.mask_margin_px);
  int seen = 0;
  for (int row = 0; row < edges.rows; ++row) {
    const unsigned char* e = edges.ptr<unsigned char>(row);
    const unsigned char* ok = valid.ptr<unsigned char>(row);
    for (int col = 0; col < edges.cols; ++col) {
      if (!e[col] || !ok[col]) continue;
      if (seen++ % options.pixel_step == 0) candidates.emplace_back(col, row);
    }
  }
  result.detected = static_cast<int>(candidates.size());

  const double min_sin_edge_curve = std::sin(options.min_edge_curve_angle_deg * M_PI / 180.0);
  const double min_parallax = options.min_parallax_deg * M_PI / 180.0;
  std::vector<Outcome> outcome(candidates.size(), Outcome::kLost);
  std::vector<EdgePoint> found(candidates.size());

#pragma omp parallel
  {
    Patch templ(options.patch_radius_px), cand(options.patch_radius_px);
    std::vector<double> rhos, scores;
    std::vector<Eigen::Vector2d> pixels;
#pragma omp for schedule(dynamic, 64)
    for (size_t c = 0; c < candidates.size(); ++c) {
      const Eigen::Vector2d p0 = candidates[c].cast<double>();
      const auto r0_opt = camera.unproject(p0);
      Eigen::Vector2d grad(gx.at<float>(candidates[c].y(), candidates[c].x()),
                           gy.at<float>(candidates[c].y(), candidates[c].x()));
      if (!r0_opt || grad.norm() <= 0.0 || !templ.sample(frames[0], p0)) continue;
      grad.normalize();
      const Eigen::Vector3d r0 = *r0_opt;

      // An edge running along its epipolar curve matches equally well everywhere along it
      // (seed 000 Fig. 8-9): detect that from the geometry before matching.
      const Eigen::Vector3d normal = baseline.cross(r0);
      if (normal.norm() < 1e-9) {
        outcome[c] = Outcome::kLowParallax;
        continue;
      }
      const Eigen::Vector3d along_plane = normal.normalized().cross(r0);
      const auto p_next = camera.project(r0 + 1e-3 * along_plane);
      if (!p_next) continue;
      const Eigen::Vector2d tangent = (*p_next - p0).normalized();
      if (std::abs(grad.dot(tangent)) < min_sin_edge_curve) {
        outcome[c] = Outcome::kAlongCurve;
        continue;
      }

      // Follow the point frame by frame along its epipolar curve, in inverse depth rho: in frame
      // k the candidate direction is R r0 + rho t (cam_k_from_cam0 = (R, t)), linear in rho.
      // The first frame's search spans the whole depth range, where other edges of the same
      // orientation also match: every peak close to the best starts a hypothesis, and the later
      // frames (longer baselines, small windows) keep only those that go on matching.
      struct Hypothesis {
        double rho = 0.0, gain = 0.0;
        Patch templ;
        int matched = 0, last_frame = 0;
        float score = 0.0f;
        bool alive = true;
      };
      std::vector<Hypothesis> hyps;
      bool ambiguous = false;
      // Scores the curve over [lo, hi] against `tmpl`; returns the local maxima (refined rho,
      // score, pixel), best first.
      struct Peak {
        double rho;
        float score;
        Eigen::Vector2d pixel;
      };
      const auto search = [&](const FramePose& fp, const Patch& tmpl, double lo, double hi,
                              std::vector<Peak>* peaks) {
        peaks->clear();
        const Eigen::Vector3d a = fp.camk_from_cam0.rotation * r0;
        const Eigen::Vector3d& t = fp.camk_from_cam0.translation;
        const auto pixel_at = [&](double rr) { return camera.project(a + rr * t); };
        double length = 0.0;
        std::optional<Eigen::Vector2d> prev_q;
        for (int i = 0; i <= kCurveLengthChords; ++i) {
          const auto q = pixel_at(lo + (hi - lo) * i / kCurveLengthChords);
          if (q && prev_q) length += (*q - *prev_q).norm();
          if (q) prev_q = q;
        }
        const int n =
            std::clamp(static_cast<int>(std::ceil(length / options.sample_spacing_px)) + 1,
                       kMinCurveSamples, kMaxCurveSamples);
        rhos.resize(n);
        scores.assign(n, kNoScore);
        pixels.resize(n);
        for (int i = 0; i < n; ++i) {
          rhos[i] = lo + (hi - lo) * i / (n - 1);
          const auto q = pixel_at(rhos[i]);
          if (!q || !cand.sample(frames[fp.frame], *q)) continue;
          pixels[i] = *q;
          scores[i] = tmpl.zncc(cand);
        }
        for (int i = 0; i < n; ++i) {
          if (scores[i] < options.min_score) continue;
          if ((i > 0 && scores[i - 1] > scores[i]) || (i + 1 < n && scores[i + 1] >= scores[i]))
            continue;
          double refined = rhos[i];
          if (i > 0 && i < n - 1 && scores[i - 1] > kNoScore && scores[i + 1] > kNoScore) {
            const double sm = scores[i - 1], s0 = scores[i], sp = scores[i + 1];
            const double denom = sm - 2 * s0 + sp;
            if (denom < 0)
              refined += std::clamp(0.5 * (sm - sp) / denom, -0.5, 0.5) * (hi - lo) / (n - 1);
          } else if (i == 0 || i == n - 1) {
            refined = -1.0;  // a maximum at the window's edge: the match lies outside it
          }
          peaks->push_back({refined, static_cast<float>(scores[i]), pixels[i]});
        }
        std::sort(peaks->begin(), peaks->end(),
                  [](const Peak& x, const Peak& y) { return x.score > y.score; });
      };
      // Accepts a match for a hypothesis: the template moves to the new frame.
      const auto accept = [&](Hypothesis* h, const FramePose& fp, const Peak& peak) {
        const Eigen::Vector3d a = fp.camk_from_cam0.rotation * r0;
        const Eigen::Vector3d& t = fp.camk_from_cam0.translation;
        const auto q = camera.project(a + peak.rho * t);
        const double step = peak.rho * kGainStep + 1e-9;  // never zero
        const auto q_gain = camera.project(a + (peak.rho + step) * t);
        if (!q || !q_gain || !h->templ.sample(frames[fp.frame], *q)) return false;
        h->gain = (*q_gain - *q).norm() / step;
        h->rho = peak.rho;
        h->score = peak.score;
        h->last_frame = fp.frame;
        ++h->matched;
        return true;
      };
      std::vector<Peak> peaks;
      for (const FramePose& fp : poses) {
        if (hyps.empty()) {
          search(fp, templ, rho_min, rho_max, &peaks);
          if (peaks.empty()) break;
          std::vector<Peak> starts;
          for (const Peak& pk : peaks) {
            if (pk.score < peaks.front().score - options.hypothesis_margin) break;
            if (pk.rho <= 0.0) continue;
            bool separate = true;
            for (const Peak& st : starts) {
              separate =
                  separate && (st.pixel - pk.pixel).norm() >= options.ambiguity_separation_px;
            }
            if (separate) starts.push_back(pk);
          }
          if (static_cast<int>(starts.size()) > options.max_hypotheses) {
            ambiguous = true;  // a repetitive pattern along the curve
            break;
          }
          for (const Peak& st : starts) {
            Hypothesis h{0.0, 0.0, templ, 0, 0, 0.0f, true};
            if (accept(&h, fp, st)) hyps.push_back(std::move(h));
          }
          if (hyps.empty()) break;
          continue;
        }
        bool any_alive = false;
        for (Hypothesis& h : hyps) {
          if (!h.alive) continue;
          const double half = options.search_px / std::max(h.gain, 1e-9);
          search(fp, h.templ, std::max(rho_min, h.rho - half), std::min(rho_max, h.rho + half),
                 &peaks);
          if (peaks.empty() || peaks.front().rho <= 0.0) {
            h.alive = false;
            continue;
          }
          // Two peaks alike inside the small window: the edge slides along the curve here.
          for (size_t i = 1; i < peaks.size() && !ambiguous; ++i) {
            ambiguous =
                peaks[i].score >= peaks.front().score - options.ambiguity_margin &&
                (peaks[i].pixel - peaks.front().pixel).norm() >= options.ambiguity_separation_px;
          }
          if (ambiguous) break;
          h.alive = accept(&h, fp, peaks.front());
          any_alive = any_alive || h.alive;
        }
        if (ambiguous || !any_alive) break;
      }
      // The hypothesis followed furthest wins; another one followed as far at a different depth
      // means the data cannot tell them apart.
      const Hypothesis* winner = nullptr;
      for (const Hypothesis& h : hyps) {
        if (!winner || h.matched > winner->matched ||
            (h.matched == winner->matched && h.score > winner->score)) {
          winner = &h;
        }
      }
      if (!ambiguous && winner) {
        for (const Hypothesis& h : hyps) {
          if (&h != winner && h.matched == winner->matched &&
              std::abs(h.rho - winner->rho) > kDistinctDepthFraction * winner->rho) {
            ambiguous = true;
          }
        }
      }
      const int matched = winner ? winner->matched : 0;
      const double rho = winner ? winner->rho : 0.0;
      const double gain = winner ? winner->gain : 0.0;
      const int last_frame = winner ? winner->last_frame : 0;
      const float last_score = winner ? winner->score : 0.0f;
      if (ambiguous) {
        outcome[c] = Outcome::kAmbiguous;
        continue;
      }
      if (matched + 1 < options.min_frames || !(rho > 0.0)) continue;
      EdgePoint& point = found[c];
      point.depth = 1.0 / rho;
      point.position = point.depth * r0;
      point.pixel = p0;
      point.gradient = grad;
      point.num_frames = matched + 1;
      point.score = last_score;
      const Eigen::Vector3d from_last = point.position - cam0_from_camk[last_frame]->translation;
      const double parallax = angle_between(r0, from_last);
      point.parallax_deg = parallax * 180.0 / M_PI;
      const double sigma_match = options.localization_sigma_px / gain / (rho * rho);
      const double sigma_motion = point.depth * (options.motion_angle_sigma_deg * kRadPerDeg) /
                                  std::max(parallax, kMinParallaxForSigmaRad);
      point.depth_sigma = std::hypot(sigma_match, sigma_motion);
      outcome[c] =
          angle_between(r0, from_last) < min_parallax ? Outcome::kLowParallax : Outcome::kKept;
    }
  }

  for (size_t c = 0; c < candidates.size(); ++c) {
    if (outcome[c] == Outcome::kAmbiguous || outcome[c] == Outcome::kAlongCurve) ++result.ambiguous;
    if (outcome[c] != Outcome::kKept) {
      if (const auto ray = camera.unproject(candidates[c].cast<double>())) {
        result.unmeasured_rays.push_back(*ray);
        result.unmeasured_pixels.push_back(candidates[c].cast<double>());
        result.unmeasured_outcomes.push_back(outcome[c]);
      }
    }
    if (outcome[c] == Outcome::kKept || outcome[c] == Outcome::kLowParallax) {
      if (found[c].num_frames > 0) ++result.matched;
    }
    if (outcome[c] == Outcome::kKept) result.points.push_back(found[c]);
  }
  result.triangulated = static_cast<int>(result.points.size());
  result.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace omninav
