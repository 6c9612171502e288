#include "calibrate/calibrate.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "camera/image.h"
#include "common/atomic_write.h"
#include "common/error.h"

namespace omninav {

namespace fs = std::filesystem;

CalibratedModel parse_calibrated_model(const std::string& name, const std::string& field) {
  if (name == "mei") return CalibratedModel::kMei;
  if (name == "hyperboloid") return CalibratedModel::kHyperboloid;
  throw_input_error(field, 0, "", "expected mei or hyperboloid, got '" + name + "'");
}

const char* calibrated_model_name(CalibratedModel model) {
  return model == CalibratedModel::kMei ? "mei" : "hyperboloid";
}

void CalibrateOptions::check() const {
  board.check();
  if (min_views < 1) throw_input_error("calibrate options", 0, "min_views", "must be >= 1");
  if (num_threads < 0) throw_input_error("calibrate options", 0, "num_threads", "must be >= 0");
  detection.check();
  mei.check();
  hyperboloid.check();
  annulus.check();
  report.check();
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_calibration_image(const fs::path& path) {
  const std::string name = lower(path.filename().string());
  // Hidden files are other writers' temporaries; *.report.png is this command's own output.
  if (name.empty() || name.front() == '.' || name.ends_with(".report.png")) return false;
  static const char* kExtensions[] = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".pgm"};
  const std::string ext = lower(path.extension().string());
  return std::find(std::begin(kExtensions), std::end(kExtensions), ext) != std::end(kExtensions);
}

// "MiniOmni2" before "MiniOmni10": runs of digits compare as numbers.
bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t i_end = i, j_end = j;
      while (i_end < a.size() && std::isdigit(static_cast<unsigned char>(a[i_end]))) ++i_end;
      while (j_end < b.size() && std::isdigit(static_cast<unsigned char>(b[j_end]))) ++j_end;
      const std::string da = a.substr(i, i_end - i), db = b.substr(j, j_end - j);
      const size_t za = da.find_first_not_of('0'), zb = db.find_first_not_of('0');
      const std::string na = za == std::string::npos ? "" : da.substr(za);
      const std::string nb = zb == std::string::npos ? "" : db.substr(zb);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = i_end;
      j = j_end;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j || (a.size() - i == b.size() - j && a < b);
}

}  // namespace

CalibrationImages load_calibration_images(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_input_error(dir, 0, "images folder", "not a directory");
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && is_calibration_image(entry.path())) {
      names.push_back(entry.path().filename().string());
    }
  }
  if (ec) throw_input_error(dir, 0, "images folder", "cannot list directory: " + ec.message());
  if (names.empty())
    throw_input_error(dir, 0, "images folder",
                      "no JPEG, PNG, BMP, TIFF or PGM image in the folder");
  std::sort(names.begin(), names.end(), natural_less);
  CalibrationImages images;
  images.dir = dir;
  for (const std::string& name : names) {
    const std::string path = (fs::path(dir) / name).string();
    cv::Mat gray = read_grey_image(path);
    if (!images.grays.empty() && gray.size() != images.grays.front().size()) {
      throw_input_error(path, 0, "",
                        "image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                            ", " + images.names.front() + " is " +
                            std::to_string(images.grays.front().cols) + "x" +
                            std::to_string(images.grays.front().rows) + ": one camera, one size");
    }
    images.names.push_back(name);
    images.grays.push_back(std::move(gray));
  }
  return images;
}

std::vector<std::optional<BoardView>> detect_boards(
    const CalibrationImages& images, const BoardSpec& board, const DetectionOptions& detection,
    int num_threads, const std::function<void(const std::string&)>& progress) {
  const size_t n = images.grays.size();
  std::vector<std::optional<BoardView>> boards(n);
  std::vector<char> done(n, 0);
  size_t next_to_report = 0;
  std::mutex mutex;
  std::atomic<size_t> next_image{0};
  // Lines go out in image order as soon as an image and all before it are done.
  const auto report_ready = [&] {
    while (next_to_report < n && done[next_to_report]) {
      const auto& b = boards[next_to_report];
      if (progress) {
        progress(images.names[next_to_report] +
                 (b ? ": board found (" + std::to_string(b->corners_px.size()) + " corners)"
                    : ": no board"));
      }
      ++next_to_report;
    }
  };
  std::exception_ptr error;
  const auto work = [&] {
    for (size_t i = next_image++; i < n; i = next_image++) {
      std::optional<std::vector<Eigen::Vector2d>> corners;
      try {
        corners = detect_board(images.grays[i], board, detection);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next_image = n;  // stop the others early
        return;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      if (corners) boards[i] = BoardView{images.names[i], std::move(*corners)};
      done[i] = 1;
      report_ready();
    }
  };
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t threads = std::min<size_t>(n, num_threads > 0 ? num_threads : cores);
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return boards;
}

namespace {

// The detected corners' nearest and farthest distance from the model's centre.
std::pair<double, double> corner_radius_range(const std::vector<BoardView>& views,
                                              const Eigen::Vector2d& center) {
  double inner = std::numeric_limits<double>::infinity(), outer = 0.0;
  for (const BoardView& v : views) {
    for (const Eigen::Vector2d& p : v.corners_px) {
      inner = std::min(inner, (p - center).norm());
      outer = std::max(outer, (p - center).norm());
    }
  }
  return {inner, outer};
}

// The hyperboloid's formulas hold only inside its asymptote and where its distortion is
// one-to-one (HyperboloidModel::find_problem): the largest outer radius in [min_px, outer_px]
// they allow, or nullopt when not even min_px is allowed.
std::optional<double> hyperboloid_outer_limit(const HyperboloidModel& model, double min_px,
                                              double outer_px) {
  if (!model.find_problem(outer_px)) return outer_px;
  if (model.find_problem(min_px)) return std::nullopt;
  double good = min_px, bad = outer_px;
  while (bad - good > 0.5) {
    const double mid = 0.5 * (good + bad);
    (model.find_problem(mid) ? bad : good) = mid;
  }
  return good;
}

// The annulus about another centre that stays inside `a` (so it adds no pixel `a` left out), yet
// still holds the corners, which were seen.
Annulus annulus_about(const Annulus& a, const Eigen::Vector2d& center, double corners_inner_px,
                      double corners_outer_px) {
  const double shift = (a.center_px - center).norm();
  return {center, std::min(a.inner_px + shift, corners_inner_px),
          std::max(a.outer_px - shift, corners_outer_px)};
}

std::vector<BoardView> present_views(const std::vector<std::optional<BoardView>>& boards,
                                     std::vector<size_t>* image_of_view) {
  std::vector<BoardView> views;
  for (size_t i = 0; i < boards.size(); ++i) {
    if (!boards[i]) continue;
    views.push_back(*boards[i]);
    image_of_view->push_back(i);
  }
  return views;
}

template <typename Model>
cv::Mat draw_report(const CalibrationImages& images, const std::vector<BoardView>& views,
                    const std::vector<size_t>& image_of_view, const BoardFit<Model>& fit,
                    const BoardSpec& board, const Annulus& annulus, const std::string& title,
                    const ReportOptions& options) {
  std::vector<ReportTile> tiles;
  for (size_t v = 0; v < views.size(); ++v) {
    ReportTile tile{views[v].image_name,
                    images.grays[image_of_view[v]],
                    views[v].corners_px,
                    {},
                    fit.rms_px[v]};
    if (fit.cam_from_board[v]) {
      tile.projected_px = reproject_corners(fit.model, *fit.cam_from_board[v], board);
    }
    tiles.push_back(std::move(tile));
  }
  return draw_calibration_report(tiles, annulus, title, options);
}

std::string format_px(double v, int precision = 2) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}

// The fitted model's pieces the run needs, whichever model was chosen.
template <typename Model>
void finish_run(const CalibrationImages& images, const std::vector<BoardView>& views,
                const std::vector<size_t>& image_of_view, const BoardFit<Model>& fit,
                const Annulus& annulus, const CalibrateOptions& options, CalibrationRun* run) {
  const int w = images.grays.front().cols, h = images.grays.front().rows;
  run->calibration.camera = Camera(fit.model, w, h, annulus);
  std::tie(run->corners_inner_px, run->corners_outer_px) =
      corner_radius_range(views, fit.model.center_px());
  run->calibration.source = images.dir;
  run->rms_px.assign(images.grays.size(), kNaN);
  size_t worst = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    run->rms_px[image_of_view[v]] = fit.rms_px[v];
    if (!(fit.rms_px[worst] >= fit.rms_px[v])) worst = v;
  }
  run->rms_px_overall = fit.rms_px_overall;
  std::ostringstream summary;
  summary << calibrated_model_name(options.model) << ": " << views.size() << " of "
          << images.grays.size() << " images with a board, RMS " << format_px(fit.rms_px_overall)
          << " px (worst " << views[worst].image_name << " " << format_px(fit.rms_px[worst])
          << " px), valid radius [" << format_px(annulus.inner_px, 1) << ", "
          << format_px(annulus.outer_px, 1) << "] px";
  run->summary = summary.str();
  run->report =
      draw_report(images, views, image_of_view, fit, options.board, annulus,
                  "omninav calibrate " + images.dir + ": " + run->summary, options.report);
}

// The hyperboloid from the Mei fit in `run`, and the annulus moved to its centre and cut to
// where its formulas hold; empty, or why it failed.
std::string hyperboloid_step(const std::vector<BoardView>& views, const CalibrateOptions& options,
                             CalibrationRun* run) {
  run->hyperboloid = fit_hyperboloid(views, options.board, run->mei, options.hyperboloid);
  if (!run->hyperboloid) return "the hyperboloid fit did not converge from the Mei fit";
  const Eigen::Vector2d center = run->hyperboloid->model.center_px();
  const auto [corners_inner, corners_outer] = corner_radius_range(views, center);
  Annulus& annulus = run->annulus.annulus;
  annulus = annulus_about(annulus, center, corners_inner, corners_outer);
  const auto limit =
      hyperboloid_outer_limit(run->hyperboloid->model, corners_outer, annulus.outer_px);
  if (!limit) {
    return "the fitted hyperboloid is not one-to-one out to the outermost corner (" +
           format_px(corners_outer, 1) + " px from its centre)";
  }
  annulus.outer_px = *limit;
  return "";
}

// Too few boards is the input's fault (a wrong board size, or the board out of view): an
// InputError.
void check_enough_views(const CalibrationImages& images, size_t views,
                        const CalibrateOptions& options) {
  if (static_cast<int>(views) >= options.min_views) return;
  throw_input_error(images.dir, 0, "images folder",
                    "only " + std::to_string(views) + " of " + std::to_string(images.grays.size()) +
                        " images show the whole " + std::to_string(options.board.cols) + "x" +
                        std::to_string(options.board.rows) + " board (need at least " +
                        std::to_string(options.min_views) +
                        "; check the board's inner corner count)");
}

}  // namespace

CalibrationOutcome calibrate_from_boards(const CalibrationImages& images,
                                         const std::vector<std::optional<BoardView>>& boards,
                                         const CalibrateOptions& options) {
  options.check();
  std::vector<size_t> image_of_view;
  const std::vector<BoardView> views = present_views(boards, &image_of_view);
  check_enough_views(images, views.size(), options);
  const int w = images.grays.front().cols, h = images.grays.front().rows;
  CalibrationOutcome outcome;
  CalibrationRun run;
  run.image_names = images.names;
  run.board = options.board;
  run.boards = boards;
  std::optional<BoardFit<MeiModel>> mei = fit_mei(views, options.board, w, h, options.mei);
  if (!mei) {
    outcome.failure =
        "the Mei fit (cv::omnidir::calibrate) found no initialisation or no valid model";
    return outcome;
  }
  run.mei = *mei;
  // The rim is looked for around the Mei fit's centre: with its tangential terms it places the
  // mirror's axis better than a model without them.
  const Eigen::Vector2d mei_center = mei->model.center_px();
  const auto [mei_inner, mei_outer] = corner_radius_range(views, mei_center);
  run.annulus =
      estimate_annulus(mean_image(images.grays), mei_center, mei_inner, mei_outer, options.annulus);
  if (options.model == CalibratedModel::kMei) {
    finish_run(images, views, image_of_view, *mei, run.annulus.annulus, options, &run);
  } else {
    outcome.failure = hyperboloid_step(views, options, &run);
    if (!outcome.failure.empty()) return outcome;
    finish_run(images, views, image_of_view, *run.hyperboloid, run.annulus.annulus, options, &run);
  }
  outcome.run = std::move(run);
  return outcome;
}

CalibrationOutcome calibrate_from_images(const CalibrationImages& images,
                                         const CalibrateOptions& options,
                                         const std::function<void(const std::string&)>& progress) {
  options.check();
  const auto boards =
      detect_boards(images, options.board, options.detection, options.num_threads, progress);
  return calibrate_from_boards(images, boards, options);
}

std::string report_path_for(const std::string& yaml_path) {
  fs::path p(yaml_path);
  const std::string ext = lower(p.extension().string());
  if (ext == ".yaml" || ext == ".yml") p.replace_extension();
  return p.string() + ".report.png";
}

namespace {

// Provenance and caveats as YAML comments above the calibration.
std::string yaml_header(const CalibrationRun& run) {
  const BoardSpec& board = run.board;
  std::ostringstream out;
  out << "# omninav calibrate from " << run.calibration.source << ": " << board.cols << "x"
      << board.rows << " inner corners, " << board.square_m << " m squares\n";
  out << "# " << run.summary << "\n";
  if (run.hyperboloid) {
    out << "# mirror.b is fixed (images fix the mirror's shape a/b, not its size); Mei fit: RMS "
        << format_px(run.mei.rms_px_overall) << " px\n";
  }
  out << "# valid_radius_px: camera's reflection ends at "
      << (run.annulus.blob_found ? format_px(run.annulus.blob_px, 0) + " px" : "(not found)")
      << ", mirror rim at "
      << (run.annulus.rim_found ? format_px(run.annulus.rim_px, 0) + " px" : "(not found)")
      << " in the mean image\n";
  out << "# corners seen from " << format_px(run.corners_inner_px, 0) << " to "
      << format_px(run.corners_outer_px, 0)
      << " px from the centre: rays outside that are extrapolated\n";
  out << "# mount: the default; set height_m and yaw_deg for the robot\n";
  return out.str();
}

}  // namespace

void write_calibration_outputs(const CalibrationRun& run, const std::string& yaml_path) {
  const std::string text = yaml_header(run) + format_calibration_yaml(run.calibration);
  // What is written must load: parse it back before anything reaches the disk.
  parse_calibration(text, yaml_path, fs::path(yaml_path).parent_path().string());
  const std::string report_path = report_path_for(yaml_path);
  std::vector<uchar> png;
  if (!cv::imencode(".png", run.report, png)) {
    // The report is our own image: failing to encode it is not the input's fault.
    throw std::runtime_error("calibrate: cannot encode the report image for " + report_path);
  }
  OutputBatch outputs;  // both or neither
  outputs.add_text(yaml_path, text);
  outputs.add(report_path, [&](const fs::path& tmp) {
    std::ofstream report(tmp, std::ios::binary);
    report.write(reinterpret_cast<const char*>(png.data()),
                 static_cast<std::streamsize>(png.size()));
    report.close();
    return static_cast<bool>(report);
  });
  outputs.commit();
}

}  // namespace omninav
