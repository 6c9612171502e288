#include "edges/edge_steps.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/stats.h"
#include "common/units.h"
#include "geometry/bearing.h"

namespace omninav::edge_steps {

Patch::Patch(int radius) : r_(radius), n_((2 * radius + 1) * (2 * radius + 1)), v_(n_) {}

bool Patch::sample(const cv::Mat& image, const Eigen::Vector2d& q) {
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
  if (norm2 < kMinPatchVariance * n_) return false;
  const float inv = 1.0f / std::sqrt(norm2);
  for (float& x : v_) x *= inv;
  return true;
}

float Patch::zncc(const Patch& other) const {
  float s = 0;
  for (int i = 0; i < n_; ++i) s += v_[i] * other.v_[i];
  return s;
}

EpipolarCurve::EpipolarCurve(const Camera& camera, const Eigen::Vector3d& ray0,
                             const Rigid3d& camk_from_cam0)
    : camera_(&camera),
      rotated_ray_(camk_from_cam0.rotation * ray0),
      translation_(camk_from_cam0.translation) {}

std::optional<Eigen::Vector2d> EpipolarCurve::pixel(double rho) const {
  return camera_->project(rotated_ray_ + rho * translation_);
}

double EpipolarCurve::length_px(double lo, double hi) const {
  double length = 0.0;
  std::optional<Eigen::Vector2d> prev_q;
  for (int i = 0; i <= kCurveLengthChords; ++i) {
    const auto q = pixel(lo + (hi - lo) * i / kCurveLengthChords);
    if (q && prev_q) length += (*q - *prev_q).norm();
    if (q) prev_q = q;
  }
  return length;
}

int EpipolarCurve::num_samples(double lo, double hi, double spacing_px) const {
  return std::clamp(static_cast<int>(std::ceil(length_px(lo, hi) / spacing_px)) + 1,
                    kMinCurveSamples, kMaxCurveSamples);
}

std::optional<double> EpipolarCurve::gain_px(double rho) const {
  const double step = rho * kGainStep + kMinGainStep;
  const auto q = pixel(rho);
  const auto q_step = pixel(rho + step);
  if (!q || !q_step) return std::nullopt;
  return (*q_step - *q).norm() / step;
}

void score_curve(const EpipolarCurve& curve, double lo, double hi, double spacing_px,
                 const cv::Mat& frame, const Patch& templ, Patch* scratch, CurveScores* out) {
  const int n = curve.num_samples(lo, hi, spacing_px);
  out->rho_lo = lo;
  out->rho_hi = hi;
  out->rhos.resize(n);
  out->scores.assign(n, kNoScore);
  out->pixels.resize(n);
  for (int i = 0; i < n; ++i) {
    out->rhos[i] = lo + (hi - lo) * i / (n - 1);
    const auto q = curve.pixel(out->rhos[i]);
    if (!q || !scratch->sample(frame, *q)) continue;
    out->pixels[i] = *q;
    out->scores[i] = templ.zncc(*scratch);
  }
}

void find_peaks(const CurveScores& s, double min_score, std::vector<Peak>* peaks) {
  peaks->clear();
  const std::vector<double>& score = s.scores;
  const int n = static_cast<int>(score.size());
  for (int i = 0; i < n; ++i) {
    if (score[i] < min_score) continue;
    // A maximum: not below its left neighbour, above its right one (a plateau counts once).
    if ((i > 0 && score[i - 1] > score[i]) || (i + 1 < n && score[i + 1] >= score[i])) continue;
    Peak peak{s.rhos[i], static_cast<float>(score[i]), s.pixels[i], false};
    if (i > 0 && i < n - 1 && score[i - 1] > kNoScore && score[i + 1] > kNoScore) {
      // The vertex of the parabola through the three samples, kept within half a step.
      peak.rho += parabola_peak_offset(score[i - 1], score[i], score[i + 1]) *
                  (s.rho_hi - s.rho_lo) / (n - 1);
    } else if (i == 0 || i == n - 1) {
      peak.at_window_edge = true;
    }
    peaks->push_back(peak);
  }
  std::sort(peaks->begin(), peaks->end(),
            [](const Peak& x, const Peak& y) { return x.score > y.score; });
}

CurveGeometry edge_curve_geometry(const Camera& camera, const Eigen::Vector2d& p0,
                                  const Eigen::Vector3d& ray0, const Eigen::Vector2d& gradient,
                                  const Eigen::Vector3d& baseline, double min_sin_edge_curve) {
  const Eigen::Vector3d normal = baseline.cross(ray0);
  if (normal.norm() < kMinEpipolarNormal) return CurveGeometry::kAlongBaseline;
  // The epipolar curve through p0 in frame 0 itself is the image of the epipolar plane; a small
  // step of the ray within that plane gives its direction.
  const Eigen::Vector3d along_plane = normal.normalized().cross(ray0);
  const auto p_next = camera.project(ray0 + kTangentStepRad * along_plane);
  if (!p_next) return CurveGeometry::kOffImage;
  const Eigen::Vector2d tangent = (*p_next - p0).normalized();
  // The gradient is normal to the edge: |cos(gradient, tangent)| = |sin(edge, tangent)|.
  if (std::abs(gradient.dot(tangent)) < min_sin_edge_curve) return CurveGeometry::kAlongCurve;
  return CurveGeometry::kCrosses;
}

std::vector<Peak> hypothesis_starts(const std::vector<Peak>& peaks, const EdgeOptions& options) {
  std::vector<Peak> starts;
  for (const Peak& peak : peaks) {
    if (peak.score < peaks.front().score - options.hypothesis_margin) break;
    if (peak.at_window_edge) continue;
    bool separate = true;
    for (const Peak& start : starts) {
      separate = separate && (start.pixel - peak.pixel).norm() >= options.ambiguity_separation_px;
    }
    if (separate) starts.push_back(peak);
  }
  return starts;
}

bool too_many_hypotheses(const std::vector<Peak>& starts, const EdgeOptions& options) {
  return static_cast<int>(starts.size()) > options.max_hypotheses;
}

bool two_peaks_alike(const std::vector<Peak>& peaks, const EdgeOptions& options) {
  for (size_t i = 1; i < peaks.size(); ++i) {
    if (peaks[i].score >= peaks.front().score - options.ambiguity_margin &&
        (peaks[i].pixel - peaks.front().pixel).norm() >= options.ambiguity_separation_px) {
      return true;
    }
  }
  return false;
}

const Hypothesis* furthest_hypothesis(const std::vector<Hypothesis>& hypotheses) {
  const Hypothesis* best = nullptr;
  for (const Hypothesis& h : hypotheses) {
    if (!best || h.matched > best->matched || (h.matched == best->matched && h.score > best->score))
      best = &h;
  }
  return best;
}

bool distinct_depths_tie(const std::vector<Hypothesis>& hypotheses, const Hypothesis& winner) {
  for (const Hypothesis& h : hypotheses) {
    if (&h != &winner && h.matched == winner.matched &&
        std::abs(h.rho - winner.rho) > kDistinctDepthFraction * winner.rho) {
      return true;
    }
  }
  return false;
}

namespace {

// Accepts a match for a hypothesis: the template moves to the new frame, the gain is measured
// there. False (the hypothesis unchanged but for its templates) when the match leaves the image.
bool accept_match(const EpipolarCurve& curve, const cv::Mat& frame, int frame_index,
                  const Peak& peak, Hypothesis* h) {
  const auto q = curve.pixel(peak.rho);
  const auto gain = curve.gain_px(peak.rho);
  if (!q || !gain) return false;
  std::swap(h->before_templ, h->templ);  // the appearance searched from becomes the one before
  if (!h->templ.sample(frame, *q)) return false;
  h->before_rho = h->matched > 0 ? h->rho : peak.rho;
  h->before_gain = h->matched > 0 ? h->gain : *gain;
  h->gain = *gain;
  h->rho = peak.rho;
  h->score = peak.score;
  h->last_frame = frame_index;
  h->matches.emplace_back(frame_index, peak.rho);
  ++h->matched;
  return true;
}

enum class Step { kGoing, kAmbiguous, kEnded };

// The first frame: the whole depth range, where other edges of the same orientation also match;
// every separate peak close to the best starts a hypothesis (rule 1 when there are too many).
Step start_hypotheses(const EpipolarCurve& curve, const cv::Mat& frame, const FramePose& fp,
                      const Patch& templ, double rho_min, double rho_max,
                      const EdgeOptions& options, FollowScratch* scratch,
                      std::vector<Hypothesis>* hyps) {
  score_curve(curve, rho_min, rho_max, options.sample_spacing_px, frame, templ, &scratch->candidate,
              &scratch->scores);
  find_peaks(scratch->scores, options.min_score, &scratch->peaks);
  if (scratch->peaks.empty()) return Step::kEnded;
  const std::vector<Peak> starts = hypothesis_starts(scratch->peaks, options);
  if (too_many_hypotheses(starts, options)) return Step::kAmbiguous;
  for (const Peak& start : starts) {
    Hypothesis h{0.0, 0.0, templ, 0, 0, 0.0f, true, {}, 0.0, 0.0, templ};
    if (accept_match(curve, frame, fp.frame, start, &h)) hyps->push_back(std::move(h));
  }
  return hyps->empty() ? Step::kEnded : Step::kGoing;
}

// The peaks of a window of search_px around inverse depth `rho` (gain `gain` there), matching
// `templ`, into scratch->peaks.
void window_peaks(const EpipolarCurve& curve, const cv::Mat& frame, double rho, double gain,
                  const Patch& templ, double rho_min, double rho_max, const EdgeOptions& options,
                  FollowScratch* scratch) {
  const double half = options.search_px / std::max(gain, kMinGain);
  score_curve(curve, std::max(rho_min, rho - half), std::min(rho_max, rho + half),
              options.sample_spacing_px, frame, templ, &scratch->candidate, &scratch->scores);
  find_peaks(scratch->scores, options.min_score, &scratch->peaks);
}

// What a window's peaks (best first) say: no peak inside it (kLost: the true one lies outside),
// two alike (rule 2), or a match at the best.
WindowMatch window_verdict(const std::vector<Peak>& peaks, const EdgeOptions& options) {
  if (peaks.empty() || peaks.front().at_window_edge) return WindowMatch::kLost;
  if (two_peaks_alike(peaks, options)) return WindowMatch::kAmbiguous;
  return WindowMatch::kMatched;
}

// A later frame: each live hypothesis searches a window of search_px around its last inverse
// depth; it dies when nothing matches inside the window (rule 2 when two peaks there match alike).
Step advance_hypotheses(const EpipolarCurve& curve, const cv::Mat& frame, const FramePose& fp,
                        double rho_min, double rho_max, const EdgeOptions& options,
                        FollowScratch* scratch, std::vector<Hypothesis>* hyps) {
  bool any_alive = false;
  for (Hypothesis& h : *hyps) {
    if (!h.alive) continue;
    window_peaks(curve, frame, h.rho, h.gain, h.templ, rho_min, rho_max, options, scratch);
    const WindowMatch verdict = window_verdict(scratch->peaks, options);
    if (verdict == WindowMatch::kLost) {
      h.alive = false;
      continue;
    }
    if (verdict == WindowMatch::kAmbiguous) return Step::kAmbiguous;
    h.alive = accept_match(curve, frame, fp.frame, scratch->peaks.front(), &h);
    any_alive = any_alive || h.alive;
  }
  return any_alive ? Step::kGoing : Step::kEnded;
}

}  // namespace

void follow_frame(const Camera& camera, const cv::Mat& frame, const FramePose& fp,
                  const Eigen::Vector3d& ray0, const Patch& templ, double rho_min, double rho_max,
                  const EdgeOptions& options, FollowScratch* scratch, EdgeFollower* follower) {
  if (follower->ended) return;
  const EpipolarCurve curve(camera, ray0, fp.camk_from_cam0);
  const Step step = follower->started ? advance_hypotheses(curve, frame, fp, rho_min, rho_max,
                                                           options, scratch, &follower->hyps)
                                      : start_hypotheses(curve, frame, fp, templ, rho_min, rho_max,
                                                         options, scratch, &follower->hyps);
  follower->started = true;
  follower->ambiguous = step == Step::kAmbiguous;
  follower->ended = step != Step::kGoing;
}

Track follower_track(const EdgeFollower& follower) {
  Track track;
  if (follower.ambiguous) {
    track.ambiguous = true;
    return track;
  }
  const Hypothesis* best = furthest_hypothesis(follower.hyps);
  if (!best) return track;
  if (distinct_depths_tie(follower.hyps, *best)) {
    track.ambiguous = true;
    return track;
  }
  track.best = *best;
  return track;
}

Track follow_edge(const Camera& camera, const std::vector<cv::Mat>& frames,
                  const std::vector<FramePose>& poses, const Eigen::Vector3d& ray0,
                  const Patch& templ, double rho_min, double rho_max, const EdgeOptions& options,
                  FollowScratch* scratch) {
  EdgeFollower follower;
  for (const FramePose& fp : poses) {
    follow_frame(camera, frames[fp.frame], fp, ray0, templ, rho_min, rho_max, options, scratch,
                 &follower);
    if (follower.ended) break;
  }
  return follower_track(follower);
}

WindowMatch rematch_last(const EpipolarCurve& curve, const cv::Mat& frame, double rho_min,
                         double rho_max, const EdgeOptions& options, FollowScratch* scratch,
                         Hypothesis* h) {
  window_peaks(curve, frame, h->before_rho, h->before_gain, h->before_templ, rho_min, rho_max,
               options, scratch);
  const std::vector<Peak>& peaks = scratch->peaks;
  const WindowMatch verdict = window_verdict(peaks, options);
  if (verdict != WindowMatch::kMatched) return verdict;
  const auto gain = curve.gain_px(peaks.front().rho);
  if (!gain) return WindowMatch::kLost;
  h->rho = peaks.front().rho;
  h->gain = *gain;
  h->score = peaks.front().score;
  h->matches.back().second = h->rho;
  return WindowMatch::kMatched;
}

std::optional<double> curve_offset_px(const EpipolarCurve& running_curve,
                                      const EpipolarCurve& final_curve, double rho) {
  const auto q_running = running_curve.pixel(rho);
  const auto q_final = final_curve.pixel(rho);
  const auto q_next = final_curve.pixel(rho * (1.0 + kGainStep) + kMinGainStep);
  if (!q_running || !q_final || !q_next) return std::nullopt;
  const Eigen::Vector2d along = *q_next - *q_final;
  const Eigen::Vector2d d = *q_running - *q_final;
  if (along.norm() <= 0.0) return d.norm();
  return std::abs(along.x() * d.y() - along.y() * d.x()) / along.norm();
}

double depth_sigma(double rho, double gain_px, double parallax_rad, const EdgeOptions& options) {
  const double depth = 1.0 / rho;
  const double sigma_match = options.localization_sigma_px / gain_px / (rho * rho);
  const double sigma_motion = depth * (options.motion_angle_sigma_deg * kRadPerDeg) /
                              std::max(parallax_rad, kMinParallaxForSigmaRad);
  return std::hypot(sigma_match, sigma_motion);
}

double parallax_rad(const Eigen::Vector3d& ray0, const Eigen::Vector3d& position,
                    const Eigen::Vector3d& last_centre) {
  return angle_between(ray0, position - last_centre);
}

EdgePoint edge_point(const Eigen::Vector2d& p0, const Eigen::Vector2d& gradient,
                     const Eigen::Vector3d& ray0, const Hypothesis& best,
                     const Eigen::Vector3d& last_centre, const EdgeOptions& options) {
  EdgePoint point;
  point.depth = 1.0 / best.rho;
  point.position = point.depth * ray0;
  point.pixel = p0;
  point.gradient = gradient;
  point.num_frames = best.matched + 1;
  point.score = best.score;
  const double parallax = parallax_rad(ray0, point.position, last_centre);
  point.parallax_deg = parallax * 180.0 / M_PI;
  point.depth_sigma = depth_sigma(best.rho, best.gain, parallax, options);
  return point;
}

}  // namespace omninav::edge_steps
