// Deterministic mutation fuzzing of every parser a user feeds: calibration files
// (omninav YAML, OpenCV FileStorage, OCamCalib's calib_results.txt), world YAML, poses CSV and
// image files. Each case mutates one seed input a few times and hands it to the parser in
// process. The only acceptable outcomes are a parse or an InputError whose message is one line
// naming the input; anything else (another exception, a crash, a sanitizer report, a case
// running past --case-timeout) fails the run with the case's number, so that
//   fuzz_inputs --target T --seed S --first N --cases 1 --keep DIR
// reproduces it and keeps its input. Built in every preset; the asan preset's ctest runs it
// under AddressSanitizer and UndefinedBehaviorSanitizer.
//
// Built a third time as fuzz_bags (OMNINAV_FUZZ_BAGS, with ROS: C++17, it writes its seed bags
// with the rosbag API), whose target `bag` opens mutated bags of a drive as `process --bag` does
// and decodes every image.
//
// Built a second time as fuzz_flags (OMNINAV_FUZZ_FLAGS, release only: it links the CLI), whose
// target `flags` runs mutated command lines through the CLI in process: each must end in exit
// 0, 1 or 2, and a 2 must be one error line ("omninav: error: ..."), never an internal error.
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "camera/image.h"
#include "common/atomic_write.h"
#include "common/error.h"
#include "common/text_parse.h"
#include "sim/renderer.h"
#include "sim/world_io.h"
#ifdef OMNINAV_FUZZ_FLAGS
#include <algorithm>

#include "app/cli.h"
#endif
#ifdef OMNINAV_FUZZ_BAGS
#include <numeric>

#include "bag/drive_bag.h"
#include "bag_seeds.h"
#endif

namespace {

namespace fs = std::filesystem;
using omninav::InputError;

// The case being run, for the crash and timeout handlers (async-signal-safe output only).
volatile std::sig_atomic_t g_case = -1;
char g_target[64] = "";

void write_case_and_exit(const char* what) {
  char line[160];
  const int n = std::snprintf(line, sizeof line, "\nfuzz_inputs: %s in target %s, case %d\n", what,
                              g_target, static_cast<int>(g_case));
  if (n > 0) [[maybe_unused]]
    auto ignored = ::write(2, line, static_cast<size_t>(n));
  ::_exit(1);
}

void on_alarm(int) {
  write_case_and_exit("case timed out");
}
void on_crash(int sig) {
  write_case_and_exit(sig == SIGSEGV ? "SIGSEGV" : sig == SIGABRT ? "SIGABRT" : "fatal signal");
}

// Tokens that have broken parsers: extreme and non-finite numbers, YAML structure, bytes that
// are not text.
const std::vector<std::string> kTokens = {"1e308",
                                          "-1e308",
                                          "nan",
                                          ".nan",
                                          "inf",
                                          "-.inf",
                                          "0x1p0",
                                          "2e9",
                                          "46341",
                                          "-1",
                                          "0",
                                          "1e-300",
                                          "99999999999999999999",
                                          "[",
                                          "]",
                                          "{",
                                          "}",
                                          "[[1, 2], 3]",
                                          ", ",
                                          ": ",
                                          "- ",
                                          "\n  - ",
                                          "\n",
                                          "&a ",
                                          "*a",
                                          "!!binary ",
                                          "~",
                                          "null",
                                          "'",
                                          "\"",
                                          "#",
                                          "\t",
                                          "\xff",
                                          std::string(1, '\0'),
                                          "\xc3",
                                          "%YAML:1.0\n",
                                          "!!opencv-matrix",
                                          "data: [",
                                          "rows: 9",
                                          "width: ",
                                          "height: ",
                                          "valid_radius_px: ",
                                          "walls:",
                                          "boxes:",
                                          "lights:",
                                          "position: ",
                                          "IDAT",
                                          "IEND",
                                          "\xff\xd9",
                                          "P5 ",
                                          "65535"};

class Mutator {
 public:
  // `numbers_only`: every mutation changes one number of the input and nothing else, so that
  // most cases stay well-formed and reach what runs after the parser (the renderer).
  Mutator(uint64_t seed, bool numbers_only) : rng_(seed), numbers_only_(numbers_only) {}

  std::string mutate(std::string s) {
    const int ops = 1 + pick(3);
    for (int i = 0; i < ops; ++i) numbers_only_ ? change_number(s) : apply(s);
    return s;
  }

 private:
  size_t pick(size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_);
  }

  // The span of the number at or after `at` (digits, sign, point, exponent), or npos.
  std::pair<size_t, size_t> number_near(const std::string& s, size_t at) const {
    const size_t begin = s.find_first_of("0123456789", at);
    if (begin == std::string::npos) return {std::string::npos, 0};
    size_t b = begin, e = begin;
    while (b > 0 && std::strchr("-+.", s[b - 1]) != nullptr) --b;
    while (e < s.size() && std::strchr("0123456789.eE+-", s[e]) != nullptr) ++e;
    return {b, e - b};
  }

  // One number scaled, negated, nudged, zeroed or replaced by an extreme value.
  void change_number(std::string& s) {
    const auto [b, n] = number_near(s, pick(s.size() + 1));
    if (b == std::string::npos) return;
    double v = std::strtod(s.substr(b, n).c_str(), nullptr);
    switch (pick(6)) {
      case 0:
        v *= 10.0;
        break;
      case 1:
        v /= 10.0;
        break;
      case 2:
        v = -v;
        break;
      case 3:
        v += 0.5;
        break;
      case 4:
        v = 0.0;
        break;
      default:
        s.replace(b, n, kTokens[pick(11)]);
        return;
    }
    std::ostringstream out;
    out << v;
    s.replace(b, n, out.str());
  }

  void apply(std::string& s) {
    const size_t at = pick(s.size() + 1);
    switch (pick(8)) {
      case 0:  // flip a bit
        if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << pick(8));
        break;
      case 1:  // a random byte
        if (!s.empty()) s[pick(s.size())] = static_cast<char>(pick(256));
        break;
      case 2:  // delete a range
        if (at < s.size()) s.erase(at, 1 + pick(16));
        break;
      case 3: {  // duplicate a range elsewhere
        if (s.empty()) break;
        const size_t from = pick(s.size());
        const std::string piece = s.substr(from, 1 + pick(64));
        s.insert(pick(s.size() + 1), piece);
        break;
      }
      case 4:  // insert a token
        s.insert(at, kTokens[pick(kTokens.size())]);
        break;
      case 5:  // truncate
        s.resize(at);
        break;
      default: {  // replace a number by a token: reaches the semantic checks
        const auto [b, n] = number_near(s, at);
        if (b != std::string::npos) s.replace(b, n, kTokens[pick(11)]);
        break;
      }
    }
  }

  std::mt19937_64 rng_;
  bool numbers_only_ = false;
};

std::string read_file(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Images the driver encodes itself: 8-bit grey, 16-bit and colour PNG, JPEG and binary PGM.
std::vector<std::string> image_seeds() {
  cv::Mat grey(40, 56, CV_8UC1), deep(40, 56, CV_16UC1), colour(40, 56, CV_8UC3);
  for (int r = 0; r < grey.rows; ++r) {
    for (int c = 0; c < grey.cols; ++c) {
      grey.at<uchar>(r, c) = static_cast<uchar>((r * 5 + c * 3) % 256);
      deep.at<uint16_t>(r, c) = static_cast<uint16_t>(r * 1000 + c);
      colour.at<cv::Vec3b>(r, c) = cv::Vec3b(r * 6, c * 4, 128);
    }
  }
  std::vector<std::string> seeds;
  for (const auto& [image, ext] : {std::pair{grey, ".png"},
                                   {deep, ".png"},
                                   {colour, ".png"},
                                   {grey, ".jpg"},
                                   {colour, ".jpg"},
                                   {grey, ".pgm"}}) {
    std::vector<uchar> bytes;
    cv::imencode(ext, image, bytes);
    seeds.emplace_back(bytes.begin(), bytes.end());
  }
  return seeds;
}

// The output commit (common/atomic_write.h) under injected failures: each case draws from its
// bytes a folder of earlier files, a batch of new ones (some in a new subfolder) and one failure: a
// writer returning false or throwing at some file, a target that is a directory, or a file-size
// limit (RLIMIT_FSIZE, a full disk without root) some file exceeds. Then the folder must hold the
// new files all, or (after an InputError) the earlier ones all, with no temporary, no backup and
// no new subfolder left; anything else throws std::logic_error (a failure of the case).
void commit_case(const fs::path& root, const std::string& bytes) {
  std::mt19937_64 rng(std::hash<std::string>{}(bytes));
  const auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path sub = root / "sub";
  const bool sub_new = pick(2) == 0;
  if (!sub_new) fs::create_directories(sub);
  const int files = 1 + pick(6);
  std::vector<fs::path> targets;
  std::vector<std::string> earlier(files), next(files);
  for (int i = 0; i < files; ++i) {
    targets.push_back((i % 2 && !sub_new ? sub
                       : i % 3 == 2      ? sub
                                         : root) /
                      ("f" + std::to_string(i) + (i % 2 ? ".png" : ".json")));
    next[i] = std::string(static_cast<size_t>(1 + pick(3000)), static_cast<char>('a' + i));
    if (pick(2) && fs::is_directory(targets[i].parent_path())) {
      earlier[i] = "earlier " + std::to_string(i);
      std::ofstream(targets[i]) << earlier[i];
    }
  }
  enum Failure { kNone, kWriterFalse, kWriterThrows, kDirectoryTarget, kFileSize };
  const Failure failure = static_cast<Failure>(pick(5));
  const int at = pick(files);
  if (failure == kDirectoryTarget && fs::is_directory(targets[at].parent_path())) {
    fs::remove(targets[at]);
    earlier[at].clear();
    fs::create_directories(targets[at] / "inside");
  }
  const size_t limit = 1 + static_cast<size_t>(pick(3000));
  bool failed = false;
  rlimit old_limit{};
  ::getrlimit(RLIMIT_FSIZE, &old_limit);
  if (failure == kFileSize) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit small{limit, old_limit.rlim_max};
    ::setrlimit(RLIMIT_FSIZE, &small);
  }
  try {
    omninav::OutputBatch batch;
    batch.make_directories(sub);
    for (int i = 0; i < files; ++i) {
      if (i == at && failure == kWriterFalse) {
        batch.add(targets[i], [](const fs::path&) { return false; });
      } else if (i == at && failure == kWriterThrows) {
        batch.add(targets[i], [](const fs::path&) -> bool { throw InputError("injected"); });
      } else {
        batch.add_text(targets[i], next[i]);
      }
    }
    batch.commit();
  } catch (const InputError&) {
    failed = true;
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  bool must_fail = failure == kWriterFalse || failure == kWriterThrows ||
                   (failure == kDirectoryTarget && fs::is_directory(targets[at]));
  bool may_fail = must_fail;
  if (failure == kFileSize) {
    for (const std::string& n : next) {
      must_fail = must_fail || n.size() > limit;
      may_fail = may_fail || n.size() >= limit;
    }
  }
  const auto broken = [&](const std::string& what) {
    throw std::logic_error("commit case (failure " + std::to_string(failure) + ", " +
                           std::to_string(files) + " files, " + (failed ? "failed" : "committed") +
                           "): " + what);
  };
  if (must_fail && !failed) broken("should have failed");
  if (failed && !may_fail) broken("failed without cause");
  for (int i = 0; i < files; ++i) {
    if (failure == kDirectoryTarget && i == at && fs::is_directory(targets[i])) continue;
    std::error_code ec;
    const bool exists = fs::is_regular_file(targets[i], ec);
    const std::string content = exists ? read_file(targets[i]) : "";
    if (!failed && content != next[i]) broken(targets[i].string() + " does not hold the new file");
    if (failed && content != earlier[i])
      broken(targets[i].string() + " does not hold the earlier file");
    if (failed && earlier[i].empty() && exists)
      broken(targets[i].string() + " is new after a failure");
  }
  if (failed && sub_new && fs::exists(sub)) broken("a new subfolder is left after a failure");
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.' || name.find(".old") != std::string::npos ||
        name.find(".tmp") != std::string::npos)
      broken("left " + entry.path().string());
  }
}

struct Target {
  std::string extension;  // of the temporary file a case is written to
  std::function<void(const fs::path& file, const std::string& bytes)> parse;
};

// A small camera for rendering accepted worlds cheaply.
const omninav::Calibration& tiny_camera() {
  static const omninav::Calibration calib = omninav::parse_calibration(
      "model: hyperboloid\nimage: {width: 48, height: 48}\nmirror: {a: 0.030, b: 0.020}\n"
      "focal_px: 27.0\nprincipal_point: [23.5, 23.5]\nvalid_radius_px: [3.0, 23.0]\n"
      "distortion: [0.0, 0.0]\nmount: {height_m: 1.0}\n",
      "tiny");
  return calib;
}

Target make_target(const std::string& name, int render_every) {
  if (name == "world") {
    return {".yaml", [render_every, n = 0](const fs::path& file, const std::string& bytes) mutable {
              const omninav::sim::World world = omninav::sim::parse_world(bytes, file.string());
              // Render some accepted worlds: the renderer's light maps were the crash site.
              if (render_every > 0 && n++ % render_every == 0) {
                omninav::sim::RenderOptions options;
                options.samples_per_pixel = 1;
                const omninav::sim::Renderer renderer(world, tiny_camera(), options);
                renderer.render(world.start, 1);
              }
            }};
  }
  if (name == "calibration") {
    return {".yaml", [](const fs::path& file, const std::string&) {
              omninav::load_calibration(file.string());
            }};
  }
  if (name == "ocam") {
    return {".txt", [](const fs::path& file, const std::string&) {
              omninav::load_calibration(file.string());
            }};
  }
  if (name == "poses") {
    return {".csv", [](const fs::path& file, const std::string&) {
              omninav::sim::parse_poses_csv(omninav::read_text_file(file), file.string());
            }};
  }
  if (name == "image") {
    // The decoders on any content: the seeds are PNG, JPEG and PGM under one name, so the file's
    // name is not checked against its content here (read_grey_image does; camera/image_test.cc).
    return {".png", [](const fs::path& file, const std::string&) {
              const std::string bytes = read_file(file);
              omninav::decode_grey_image(bytes, file.string());
            }};
  }
  if (name == "commit") {
    return {".txt", [](const fs::path& file, const std::string& bytes) {
              commit_case(file.parent_path() / "commit", bytes);
            }};
  }
#ifdef OMNINAV_FUZZ_BAGS
  if (name == "bag") {
    return {".bag", [](const fs::path& file, const std::string&) {
              const omninav::DriveBag bag(file, omninav::BagTopics{}, tiny_camera().camera);
              std::vector<int> all(bag.image_stamps_s().size());
              std::iota(all.begin(), all.end(), 0);
              bag.read_images(all);
            }};
  }
#endif
#ifdef OMNINAV_FUZZ_FLAGS
  if (name == "flags") {
    // Up to four command lines a case (words split at blanks); none may write files (no --out in
    // the seeds).
    return {
        ".txt", [](const fs::path&, const std::string& bytes) {
          std::istringstream lines(bytes);
          std::string line;
          for (int n = 0; n < 4 && std::getline(lines, line); ++n) {
            std::vector<std::string> args{"omninav"};
            std::istringstream words(line);
            for (std::string w; words >> w;) args.push_back(w);
            std::ostringstream out, err;
            std::istringstream in;
            const int status = omninav::app::run_cli(args, out, err, in);
            const std::string e = err.str();
            const auto errors = [&] {
              int count = 0;
              for (size_t at = e.find("omninav: error: "); at != std::string::npos;
                   at = e.find("omninav: error: ", at + 1))
                ++count;
              return count;
            }();
            const bool one_error_line = errors == 1 && !e.empty() && e.back() == '\n' &&
                                        e.find('\n', e.find("omninav: error: ")) == e.size() - 1;
            if (status < 0 || status > 2 || (status == 2 && !one_error_line)) {
              throw std::runtime_error("'" + line + "': exit " + std::to_string(status) + ": " + e);
            }
          }
        }};
  }
#endif
  throw std::runtime_error("unknown target '" + name + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Deterministic mutation fuzzing of omninav's input parsers"};
  std::string target_name;
  std::vector<std::string> seed_files;
  uint64_t seed = 1;
  int first = 0, cases = 1000, render_every = 25, case_timeout_s = 20;
  std::string keep;
  bool numbers_only = false;
  app.add_option(
         "--target", target_name,
         "world, calibration, ocam, poses, image, commit (fuzz_flags: flags; fuzz_bags: bag)")
      ->required();
  app.add_option("--seed-file", seed_files, "Seed inputs (the image target encodes its own)");
  app.add_option("--seed", seed, "Mutation seed");
  app.add_option("--first", first, "First case number");
  app.add_option("--cases", cases, "Number of cases");
  app.add_option("--render-every", render_every, "world: render one accepted world in N (0: none)");
  app.add_option("--case-timeout", case_timeout_s, "Seconds a case may take");
  app.add_option("--keep", keep, "Directory to keep every case's input in");
  app.add_flag("--numbers-only", numbers_only, "Mutate only numbers (well-formed cases)");
  CLI11_PARSE(app, argc, argv);

  std::snprintf(g_target, sizeof g_target, "%s", target_name.c_str());
  std::signal(SIGALRM, on_alarm);
  std::signal(SIGABRT, on_crash);  // a sanitizer report ends in abort(): the case number follows
#ifndef __SANITIZE_ADDRESS__
  std::signal(SIGSEGV, on_crash);  // AddressSanitizer reports a SEGV itself, with its stack
#endif

  const Target target = make_target(target_name, render_every);
  std::vector<std::string> seeds =
      target_name == "image" ? image_seeds() : std::vector<std::string>{};
#ifdef OMNINAV_FUZZ_BAGS
  if (target_name == "bag") seeds = omninav::fuzz::bag_seeds(tiny_camera().camera.width_px());
#endif
  if (target_name == "commit") seeds = {"a folder", "of outputs", "committed together"};
  for (const std::string& f : seed_files) seeds.push_back(read_file(f));
  if (seeds.empty()) {
    std::cerr << "fuzz_inputs: no seed inputs\n";
    return 2;
  }
  const fs::path dir = fs::temp_directory_path() /
                       ("omninav_fuzz_" + target_name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  if (!keep.empty()) fs::create_directories(keep);

  int accepted = 0, rejected = 0, failures = 0;
  for (int i = first; i < first + cases; ++i) {
    g_case = i;
    Mutator mutator(seed * 1000003u + static_cast<uint64_t>(i), numbers_only);
    const std::string& base = seeds[static_cast<size_t>(i) % seeds.size()];
    // Case 0 of each seed is the seed itself: the papers must parse.
    const bool pristine = i < static_cast<int>(seeds.size());
    const std::string input = pristine ? base : mutator.mutate(base);
    const fs::path file = dir / ("case" + target.extension);
    std::ofstream(file, std::ios::binary) << input;
    if (!keep.empty())
      std::ofstream(fs::path(keep) / ("case_" + std::to_string(i) + target.extension),
                    std::ios::binary)
          << input;
    ::alarm(static_cast<unsigned>(case_timeout_s));
    try {
      target.parse(file, input);
      ++accepted;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      if (pristine || msg.empty() || msg.find('\n') != std::string::npos ||
          msg.rfind(file.string(), 0) != 0) {
        std::cerr << "fuzz_inputs: case " << i << ": "
                  << (pristine ? "a seed input is refused"
                               : "not a one-line error naming the input")
                  << ": " << msg << "\n";
        ++failures;
      }
      ++rejected;
    } catch (const std::exception& e) {
      std::cerr << "fuzz_inputs: case " << i << ": not an InputError: " << e.what() << "\n";
      ++failures;
    }
    ::alarm(0);
  }
  fs::remove_all(dir);
  std::cout << "fuzz_inputs " << target_name << ": " << cases << " cases from " << seeds.size()
            << " seeds, " << accepted << " accepted, " << rejected
            << " refused with an input error, " << failures << " failures\n";
  return failures == 0 ? 0 : 1;
}
