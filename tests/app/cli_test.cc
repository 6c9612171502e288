#include "app/cli.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <stdexcept>

namespace omninav::app {
namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out;
  std::string err;
};

Result run(std::vector<std::string> args, const std::string& input = "") {
  args.insert(args.begin(), "omninav");
  std::ostringstream out, err;
  std::istringstream in(input);
  const int status = run_cli(args, out, err, in);
  return {status, out.str(), err.str()};
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("omninav_cli_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  static void expect_one_line_error(const Result& r, const std::string& needle) {
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("omninav: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  }
  fs::path dir_;
};

// CLI11's conversions would take "nan", "inf" and hex floats as numbers and wrap "-1" and 2^64
// into 64-bit seeds; each is a one-line error naming the flag, and nothing is written.
TEST_F(CliTest, StrictNumbersAndSeeds) {
  const std::string out = (dir_ / "x.png").string();
  for (const std::string bad : {"nan", "NaN", "inf", "0x1p0", "1e", ""}) {
    expect_one_line_error(
        run({"process", "--images", dir_.string(), "--out", out, "--distance", bad}), "--distance");
  }
  for (const std::string bad : {"-1", "18446744073709551616", "1.5", "0x10", "+3", " 1"}) {
    for (const std::string command : {"render", "run", "process"}) {
      std::vector<std::string> args = {command, "--seed", bad, "--out", out};
      if (command == "render") args.insert(args.end(), {"--pose", "0,2,90"});
      if (command == "process") args.insert(args.end(), {"--images", dir_.string()});
      expect_one_line_error(run(args), "--seed");
    }
  }
  // Every number flag, not only those that checked already: '' was taken as the default.
  for (const std::string bad : {"", "nan", "0x1p0"}) {
    expect_one_line_error(run({"render", "--pose", "0,2,90", "--out", out, "--noise", bad}),
                          "--noise: expected a finite decimal number");
    expect_one_line_error(run({"render", "--pose", "0,2,90", "--out", out, "--blur", bad}),
                          "--blur: expected a finite decimal number");
  }
  for (const std::string bad : {"", "0x10", "1.5", "1e3"}) {
    expect_one_line_error(run({"run", "--max-stops", bad, "--out", out}),
                          "--max-stops: expected a whole number, got '" + bad + "'");
    expect_one_line_error(run({"render", "--pose", "0,2,90", "--out", out, "--spp", bad}),
                          "--spp: expected a whole number");
  }
  EXPECT_FALSE(fs::exists(out));
  // The largest seed is a seed.
  const Result r = run(
      {"render", "--pose", "0,2,90", "--out", out, "--seed", "18446744073709551615", "--spp", "1"});
  EXPECT_EQ(r.status, 0) << r.err;
}

// Impossible values for process, each refused before any work, in one line naming the field.
TEST_F(CliTest, ProcessRefusesBeforeWorking) {
  const std::string images = (dir_ / "leg").string();
  fs::create_directories(images);
  for (int k = 0; k < 3; ++k) {
    cv::imwrite((dir_ / "leg" / ("im" + std::to_string(k) + ".png")).string(),
                cv::Mat(800, 800, CV_8UC1, cv::Scalar(100)));
  }
  const std::string out = (dir_ / "out").string();
  expect_one_line_error(run({"process", "--images", images, "--out", out, "--distance", "1e-300"}),
                        "--distance");
  const std::string file = write("a_file", "x");
  expect_one_line_error(run({"process", "--images", images, "--out", file}), "--out");
  if (fs::exists("/dev/zero")) {
    expect_one_line_error(
        run({"process", "--images", images, "--out", out, "--calib", "/dev/zero"}), "/dev/zero");
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, RendersOneImage) {
  const std::string out = (dir_ / "a.png").string();
  const Result r = run({"render", "--world", "corridor_20m", "--pose", "0,2,90", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat image = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.type(), CV_8UC1);
  EXPECT_EQ(image.cols, 800);
  EXPECT_GT(cv::mean(image)[0], 20.0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // no temp
}

TEST_F(CliTest, RendersAPoseSequence) {
  const std::string csv =
      write("poses.csv", "x,y,heading_deg\n0,0,90\n# comment\n\n0,0.5,91\n0.05,1.0,92\n");
  const std::string out = (dir_ / "seq").string();
  const Result r = run({"render", "--poses", csv, "--out", out, "--spp", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"000000.png", "000001.png", "000002.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / name)) << name;
  }
  EXPECT_FALSE(fs::exists(fs::path(out) / "000003.png"));
}

TEST_F(CliTest, BadPoseFileWritesNothing) {
  const std::string csv = write("poses.csv", "0,0,90\n0,1\n");
  const std::string out = (dir_ / "seq").string();
  const Result r = run({"render", "--poses", csv, "--out", out});
  expect_one_line_error(r, csv + ":2: expected 'x,y,heading_deg'");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, BadWorldFileNamesFileAndLine) {
  const std::string world = write("w.yaml",
                                  "name: w\nfloor: {albedo: 0.3}\nceiling: {height: 2.5}\n"
                                  "walls:\n  - {from: [0, 0], to: [0, 5], albdo: 0.5}\n"
                                  "start: {position: [1, 1], heading_deg: 0}\n");
  const std::string out = (dir_ / "a.png").string();
  const Result r = run({"render", "--world", world, "--pose", "1,1,0", "--out", out});
  expect_one_line_error(r, world + ":5: walls[0].albdo: unknown key");
  EXPECT_FALSE(fs::exists(out));
  expect_one_line_error(run({"worlds", "check", world}), world + ":5:");
  expect_one_line_error(run({"render", "--world", write("m.yaml", "name: [unclosed\n"), "--pose",
                             "0,0,0", "--out", out}),
                        "malformed YAML");
}

TEST_F(CliTest, BadCalibrationNamesFileAndField) {
  const std::string calib = write("c.yaml",
                                  "model: hyperboloid\nimage: {width: 800, height: 800}\n"
                                  "mirror: {a: 0.03, b: 0.02}\nfocal_px: -450\n"
                                  "principal_point: [400, 400]\nvalid_radius_px: [45, 390]\n");
  const Result r = run({"camera", "unproject", "--calib", calib, "--pixel", "400,100"});
  expect_one_line_error(r, calib + ":4: focal_px: must be > 0");
  expect_one_line_error(
      run({"camera", "unproject", "--calib", (dir_ / "none.yaml").string(), "--pixel", "1,2"}),
      "none.yaml: cannot open file");
}

TEST_F(CliTest, ImpossibleParametersAndUsageErrors) {
  const std::string out = (dir_ / "a.png").string();
  expect_one_line_error(run({"render", "--pose", "0,0,90", "--spp", "3", "--out", out}),
                        "samples_per_pixel");
  expect_one_line_error(run({"render", "--pose", "0,0", "--out", out}), "--pose");
  expect_one_line_error(run({"render", "--pose", "0,0,90", "--out", (dir_ / "a.jpg").string()}),
                        "--out");
  expect_one_line_error(
      run({"render", "--pose", "0,0,90", "--out", (dir_ / "no" / "a.png").string()}),
      "output directory does not exist");
  expect_one_line_error(run({"render", "--bogus"}), "bogus");
  expect_one_line_error(run({"frobnicate"}), "frobnicate");
  EXPECT_TRUE(fs::is_empty(dir_));
}

// --faults: a bad name or probability is a one-line error naming the flag, before anything is
// written.
TEST_F(CliTest, BadFaultSpecsAreOneLineErrors) {
  expect_one_line_error(
      run({"run", "--faults", "drop=0.1,smoke=1", "--out", (dir_ / "run").string()}),
      "--faults: unknown fault 'smoke'");
  expect_one_line_error(run({"eval", "--worlds", "corridor_20m", "--faults", "slip=2", "--out",
                             (dir_ / "eval").string()}),
                        "--faults: slip: the probability must be a number in [0, 1], got '2'");
  expect_one_line_error(
      run({"run", "--faults", "drop=0.5,drop=0.6", "--out", (dir_ / "run").string()}),
      "--faults: fault 'drop' given twice");
  EXPECT_TRUE(fs::is_empty(dir_));
}

// --conditions: named imaging conditions; a bad name is a one-line error naming the flag and the
// item, before anything is written; --noise on the line wins over the `noise` condition.
TEST_F(CliTest, ConditionsAreNamedPresetsAndBadNamesAreOneLineErrors) {
  const std::string out = (dir_ / "a.png").string();
  expect_one_line_error(run({"render", "--pose", "0,2,90", "--out", out, "--conditions", "bogus"}),
                        "--conditions: unknown condition 'bogus'");
  expect_one_line_error(
      run({"run", "--conditions", "noise,bogus", "--out", (dir_ / "run").string()}),
      "--conditions: unknown condition 'bogus'");
  expect_one_line_error(run({"eval", "--worlds", "corridor_20m", "--conditions", "noise,,jpeg",
                             "--out", (dir_ / "eval").string()}),
                        "--conditions: empty condition name");
  EXPECT_TRUE(fs::is_empty(dir_));

  const auto render = [&](const std::string& name, std::vector<std::string> extra) {
    const std::string file = (dir_ / name).string();
    std::vector<std::string> args = {"render", "--pose", "0,2,90", "--spp", "1", "--out", file};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = run(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return cv::imread(file, cv::IMREAD_UNCHANGED);
  };
  const cv::Mat clean = render("clean.png", {"--noise", "0"});
  const cv::Mat noisy = render("noisy.png", {"--conditions", "noise"});
  const cv::Mat quiet = render("quiet.png", {"--conditions", "noise", "--noise", "0"});
  ASSERT_FALSE(clean.empty());
  ASSERT_EQ(noisy.type(), CV_8UC1);
  EXPECT_GT(cv::norm(clean, noisy, cv::NORM_INF), 5.0);
  EXPECT_EQ(cv::norm(clean, quiet, cv::NORM_INF), 0.0);
}

TEST_F(CliTest, MotionSolverIsNamedAndBadNamesAreOneLineErrors) {
  const std::string images = (dir_ / "images").string();
  fs::create_directories(images);
  expect_one_line_error(
      run({"process", "--images", images, "--out", (dir_ / "p").string(), "--motion", "5point"}),
      "--motion: expected auto, planar or 8point, got '5point'");
  expect_one_line_error(run({"run", "--motion", "Planar", "--out", (dir_ / "run").string()}),
                        "--motion: expected auto, planar or 8point, got 'Planar'");
  expect_one_line_error(
      run({"eval", "--worlds", "corridor_20m", "--motion", "", "--out", (dir_ / "eval").string()}),
      "--motion: expected auto, planar or 8point, got ''");
  EXPECT_FALSE(fs::exists(dir_ / "p"));
  EXPECT_FALSE(fs::exists(dir_ / "run"));
  EXPECT_FALSE(fs::exists(dir_ / "eval"));
}

TEST_F(CliTest, MethodIsNamedAndBadNamesAreOneLineErrors) {
  expect_one_line_error(run({"run", "--method", "Seeds", "--out", (dir_ / "run").string()}),
                        "--method: expected full or seeds, got 'Seeds'");
  expect_one_line_error(run({"eval", "--worlds", "corridor_20m", "--method", "seeds,paper", "--out",
                             (dir_ / "eval").string()}),
                        "--method: expected full or seeds, got 'paper'");
  expect_one_line_error(run({"eval", "--worlds", "corridor_20m", "--method", "seeds,seeds", "--out",
                             (dir_ / "eval").string()}),
                        "--method: 'seeds' given twice");
  EXPECT_FALSE(fs::exists(dir_ / "run"));
  EXPECT_FALSE(fs::exists(dir_ / "eval"));
}

// --method seeds takes the papers' motion (8point) unless --motion says otherwise; run.json records
// both (one stop each).
TEST_F(CliTest, SeedsMethodTakesTheSeedsMotionUnlessGivenOne) {
  const auto options_of = [&](std::vector<std::string> extra) {
    const fs::path out = dir_ / ("run" + std::to_string(extra.size()));
    std::vector<std::string> args = {"run", "--world", "corner",    "--max-stops",
                                     "1",   "--out",   out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = run(args);
    EXPECT_NE(r.status, 2) << r.err;
    std::ifstream in(out / "run.json");
    return nlohmann::json::parse(in)["options"];
  };
  const nlohmann::json seeds = options_of({"--method", "seeds"});
  EXPECT_EQ(seeds["method"], "seeds");
  EXPECT_EQ(seeds["pipeline"]["motion"]["solver"], "8point");
  EXPECT_EQ(seeds["early_stop"], false);
  const nlohmann::json given = options_of({"--method", "seeds", "--motion", "planar"});
  EXPECT_EQ(given["method"], "seeds");
  EXPECT_EQ(given["pipeline"]["motion"]["solver"], "planar");
  const nlohmann::json full = options_of({});
  EXPECT_EQ(full["method"], "full");
  EXPECT_EQ(full["pipeline"]["motion"]["solver"], "auto");
  EXPECT_EQ(full["early_stop"], true);
}

// Reliability cases D10 and D11: a world's name became a path (../../escaped wrote outside
// --out) and broke eval.csv's rows. The run's folder is named through safe_file_name; the CSV
// quotes the name; nothing is written outside --out.
TEST_F(CliTest, EvalKeepsAWorldsNameInsideItsOutput) {
  const Result shown = run({"worlds", "show", "corridor_20m"});
  ASSERT_EQ(shown.status, 0) << shown.err;
  std::string world = shown.out;
  const size_t name = world.find("\nname: corridor_20m\n");
  ASSERT_NE(name, std::string::npos);
  world.replace(name, std::string("\nname: corridor_20m\n").size(),
                "\nname: \"../../escaped, with \\\"quotes\\\"\"\n");
  const size_t stops = world.find("\nmax_stops: ");
  ASSERT_NE(stops, std::string::npos);
  world.replace(stops, world.find('\n', stops + 1) - stops, "\nmax_stops: 1");
  const fs::path out = dir_ / "deep" / "out";
  const std::string tiny = std::string(OMNINAV_SOURCE_DIR) + "/tests/data/hostile/tiny.yaml";
  const Result r = run({"eval", "--worlds", write("w.yaml", world), "--seeds", "1", "--calib", tiny,
                        "--out", out.string()});
  ASSERT_NE(r.status, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "escaped, with \"quotes\""));
  EXPECT_FALSE(fs::exists(dir_ / "deep" / "escaped, with \"quotes\""));
  int runs = 0;
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    ++runs;
    EXPECT_TRUE(fs::exists(e.path() / "run.json")) << e.path();
  }
  EXPECT_EQ(runs, 1);
  std::ifstream csv(out / "eval.csv");
  std::string header, row, extra;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_FALSE(std::getline(csv, extra));
  EXPECT_EQ(row.rfind("\"../../escaped, with \"\"quotes\"\"\",", 0), 0u) << row;
}

// A link loop where a world or a calibration's file goes is a one-line error (the audit of session
// 22: `worlds check`, `eval --worlds` over a folder holding one and a calibration's `opencv_file:`
// exited 3 with a filesystem error).
TEST_F(CliTest, LinkLoopsAndFifosAreOneLineErrors) {
  const fs::path worlds = dir_ / "worlds";
  fs::create_directories(worlds);
  fs::create_symlink(worlds / "loop.yaml", worlds / "loop.yaml");
  expect_one_line_error(run({"worlds", "check", (worlds / "loop.yaml").string()}),
                        "loop.yaml: cannot open file: Too many levels of symbolic links");
  const std::string eval = (dir_ / "eval_loop").string();
  expect_one_line_error(run({"eval", "--worlds", worlds.string(), "--out", eval}),
                        "loop.yaml: --worlds: not a regular file");
  EXPECT_FALSE(fs::exists(eval));
  fs::create_symlink(dir_ / "omnidir.yaml", dir_ / "omnidir.yaml");
  const fs::path calib = dir_ / "mei.yaml";
  std::ofstream(calib) << "model: mei\nopencv_file: omnidir.yaml\n";
  expect_one_line_error(run({"camera", "info", "--calib", calib.string()}),
                        "opencv_file: cannot open");
  // ... and a FIFO there is no file (it was "no such file").
  ASSERT_EQ(::mkfifo((dir_ / "fifo.yaml").c_str(), 0600), 0);
  std::ofstream(calib) << "model: mei\nopencv_file: fifo.yaml\n";
  expect_one_line_error(run({"camera", "info", "--calib", calib.string()}),
                        "opencv_file: not a regular file");
}

// Flags out of range are refused at the entry (issue 35): a goal off the world's floor plan or
// of a radius larger than any world, a mount height of 1e308 or nan.
TEST_F(CliTest, FlagsOutOfRangeAreRefusedAtTheEntry) {
  const std::string out = (dir_ / "run").string();
  expect_one_line_error(run({"run", "--goal", "-1e308,0", "--out", out}), "--goal");
  expect_one_line_error(run({"run", "--goal", "0,20,1e308", "--out", out}), "--goal");
  expect_one_line_error(run({"run", "--goal", "100000,100000", "--out", out}), "--goal");
  expect_one_line_error(run({"run", "--max-stops", "10001", "--out", out}),
                        "--max-stops: must be >= 0 (0: the world's max_stops) and at most 10000");
  expect_one_line_error(run({"run", "--range-m", "inf", "--out", out}),
                        "--range-m: expected a finite decimal number, got 'inf'");
  expect_one_line_error(run({"run", "--range-m", "0", "--out", out}),
                        "--range-m: must be in [0.1, 1000] m");
  // The fresh audit of session 22: absurd values that were taken.
  expect_one_line_error(run({"run", "--range-m", "1e308", "--out", out}),
                        "--range-m: must be in [0.1, 1000] m");
  expect_one_line_error(run({"run", "--range-m", "1e-300", "--out", out}),
                        "--range-m: must be in [0.1, 1000] m");
  expect_one_line_error(run({"run", "--start", "0,0,1e308", "--out", out}),
                        "--start: the heading's magnitude must be at most 360 degrees");
  // In range but without sense (session 23): a goal no estimate can be told to be in, a robot
  // of 1e-300 m, an option's step that a scan over headings never ends.
  expect_one_line_error(run({"run", "--goal", "0,5,1e-300", "--out", out}),
                        "--goal: the radius must be at least 0.05 m");
  expect_one_line_error(run({"run", "--set", "path_scan_step_deg=1e-300", "--out", out}),
                        "path_scan_step_deg: must be in [0.1, 180]");
  expect_one_line_error(run({"run", "--set", "pipeline.assumed_leg_length_m=1e200", "--out", out}),
                        "pipeline.assumed_leg_length_m: must be in (0, 100]");
  expect_one_line_error(
      run({"process", "--images", dir_.string(), "--robot-radius", "1e-300", "--out", out}),
      "--robot-radius: must be from 0.05 m to 5 m");
  expect_one_line_error(run({"run", "--goal", "", "--out", out}),
                        "--goal: expected X,Y[,R] or 'world', got ''");
  expect_one_line_error(run({"run", "--set", "leg_length_m=inf", "--out", out}),
                        "leg_length_m: must be a finite number in (0, 100] (got inf)");
  expect_one_line_error(run({"run", "--set", "leg_length_m=1e300", "--out", out}),
                        "leg_length_m: must be in (0, 100]");
  expect_one_line_error(run({"run", "--set", "images_per_leg=1000000", "--out", out}),
                        "images_per_leg: must be in [3, 200]");
  // A second fresh audit: steps so fine that a run never ended (one used 10 GB first).
  expect_one_line_error(run({"run", "--set", "pipeline.planes.side_sample_m=1e-9", "--out", out}),
                        "side_sample_m: must be in [0.005, 10]");
  expect_one_line_error(
      run({"run", "--set", "pipeline.floor_boundary.reflections.height_step_m=1e-9", "--out", out}),
      "height_step_m: must be in [0.005, 1]");
  // render --poses counted its images on stderr (\r lines) before a late failure's line.
  const fs::path poses = dir_ / "p.csv";
  std::ofstream(poses) << "0,4,90\n0,4.5,90\n0,5,90\n";
  const fs::path taken = dir_ / "taken";
  fs::create_directories(taken / "000001.png");
  const std::string tiny = std::string(OMNINAV_SOURCE_DIR) + "/tests/data/hostile/tiny.yaml";
  expect_one_line_error(run({"render", "--calib", tiny, "--poses", poses.string(), "--spp", "1",
                             "--out", taken.string()}),
                        "000001.png: cannot write file: it is a directory");
  EXPECT_FALSE(fs::exists(out));
  const std::string eval = (dir_ / "eval").string();
  expect_one_line_error(
      run({"eval", "--worlds", "corridor_20m", "--range-m", "inf", "--out", eval}),
      "--range-m: expected metres in [0.1, 1000] or 'unlimited', got 'inf'");
  expect_one_line_error(
      run({"eval", "--worlds", "corridor_20m", "--range-m", "2,2", "--out", eval}),
      "--range-m: 2 given twice");
  expect_one_line_error(
      run({"eval", "--worlds", "corridor_20m,corner,corridor_20m", "--out", eval}),
      "--worlds: 'corridor_20m' and 'corridor_20m' are both named 'corridor_20m'");
  EXPECT_FALSE(fs::exists(eval));
  const std::string png = (dir_ / "o.png").string();
  expect_one_line_error(run({"inspect", "--image", png, "--out", png, "--mount-height", "1e308"}),
                        "--mount-height");
  expect_one_line_error(run({"inspect", "--image", png, "--out", png, "--mount-height", "nan"}),
                        "--mount-height");
  EXPECT_FALSE(fs::exists(png));
}

// Bad input exits 2, a programming error inside the library 3 (not a user's mistake), each with
// one line; OpenCV's assertion messages end with a line break of their own.
// --start puts the simulated robot where it is told (run.json's map_frame_in_world, which anchors
// the map frame and its occupancy grid), and a start off the floor plan, in a wall or malformed
// is a one-line error with nothing written. The occupancy grid is written in map_server's format.
TEST_F(CliTest, RunStartsWhereToldAndWritesItsOccupancyGrid) {
  const fs::path out = dir_ / "run";
  for (const std::string& bad : {"0,5", "5,5,0", "0,nan,0", "0.8,3,0"}) {
    expect_one_line_error(run({"run", "--start", bad, "--out", out.string()}), "--start");
  }
  EXPECT_FALSE(fs::exists(out));
  const Result r = run({"run", "--start", "0.2,3,45", "--max-stops", "1", "--out", out.string()});
  ASSERT_NE(r.status, 2) << r.err;
  std::ifstream in(out / "run.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(doc["map_frame_in_world"]["x"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(doc["map_frame_in_world"]["y"].get<double>(), 3.0);
  EXPECT_NEAR(doc["map_frame_in_world"]["heading_deg"].get<double>(), 45.0, 1e-9);
  EXPECT_GT(doc["occupancy"]["free_m2"].get<double>(), 1.0);
  std::ifstream yaml_in(out / "occupancy.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(yaml_in)), {});
  EXPECT_NE(yaml.find("image: occupancy.pgm\n"), std::string::npos) << yaml;
  std::ifstream pgm(out / "occupancy.pgm", std::ios::binary);
  std::string magic;
  pgm >> magic;
  EXPECT_EQ(magic, "P5");
  const cv::Mat png = cv::imread((out / "occupancy.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(png.empty());
}

// --explore: with a goal, or with the seeds' method (no planner), it is refused in one line with
// nothing written; a run of two stops is not explored (frontiers are left), and says so.
TEST_F(CliTest, ExploreIsRefusedWithAGoalOrWithoutThePlannerAndSaysWhatIsLeft) {
  const fs::path out = dir_ / "explore";
  expect_one_line_error(run({"run", "--explore", "--goal", "world", "--out", out.string()}),
                        "--explore");
  expect_one_line_error(run({"run", "--explore", "--method", "seeds", "--out", out.string()}),
                        "--explore");
  expect_one_line_error(
      run({"eval", "--explore", "--goal", "world", "--worlds", "corner", "--out", out.string()}),
      "--explore");
  EXPECT_FALSE(fs::exists(out));
  const Result r = run({"run", "--explore", "--max-stops", "2", "--out", out.string()});
  ASSERT_EQ(r.status, 1) << r.err;  // not a success
  EXPECT_NE(r.out.find("not explored"), std::string::npos) << r.out;
  std::ifstream in(out / "run.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_FALSE(doc["success"].get<bool>());
  EXPECT_FALSE(doc["exploration"]["explored"].get<bool>());
  EXPECT_GT(doc["exploration"]["frontiers_left"].get<int>(), 0);
  EXPECT_LT(doc["exploration"]["reachable_floor_free_share"].get<double>(), 0.9);
  EXPECT_FALSE(doc["per_stop"][0]["explore"]["target"].is_null());
}

TEST(ExitStatus, InputErrorsExit2AndInternalErrorsExit3OnOneLine) {
  const auto status = [](const std::function<int()>& body, std::string* message) {
    std::ostringstream err;
    const int s = exit_status_of(body, err);
    *message = err.str();
    return s;
  };
  std::string msg;
  EXPECT_EQ(status([] { return 1; }, &msg), 1);
  EXPECT_EQ(msg, "");
  EXPECT_EQ(status([]() -> int { throw_input_error("w.yaml", 3, "walls", "bad"); }, &msg), 2);
  EXPECT_EQ(msg, "omninav: error: w.yaml:3: walls: bad\n");
  EXPECT_EQ(status([]() -> int { throw std::logic_error("sizes differ:\n3 vs 4"); }, &msg), 3);
  EXPECT_EQ(msg, "omninav: internal error: sizes differ: 3 vs 4\n");
  EXPECT_EQ(status(
                []() -> int {
                  CV_Assert(1 + 1 == 3);
                  return 0;
                },
                &msg),
            3);
  EXPECT_EQ(msg.rfind("omninav: internal error: OpenCV", 0), 0u) << msg;
  EXPECT_NE(msg.find("1 + 1 == 3"), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  EXPECT_EQ(msg.back(), '\n');
  // What an error quotes is cut (reliability case D21: a 1 MB number in a world made a 1 MB line);
  // its start, naming the file and the field, stays.
  EXPECT_EQ(
      status([]() -> int { throw_input_error("w.yaml", 3, "walls", std::string(1 << 20, '7')); },
             &msg),
      2);
  EXPECT_EQ(msg.rfind("omninav: error: w.yaml:3: walls: 777", 0), 0u);
  EXPECT_LT(msg.size(), 600u);
  EXPECT_NE(msg.find("more characters)\n"), std::string::npos);
  EXPECT_EQ(status([]() -> int { throw 42; }, &msg), 3);
  EXPECT_EQ(msg, "omninav: internal error: an exception of unknown type\n");
}

// The library names its own fields (EvalOptions' "seeds", a leg's "images folder"); the CLI
// names the flag that sets them, keeping the user's path.
TEST_F(CliTest, LibraryFieldsAreNamedByTheirFlags) {
  const std::string out = (dir_ / "eval").string();
  expect_one_line_error(run({"eval", "--worlds", "corridor_20m", "--seeds", "0", "--out", out}),
                        "omninav: error: --seeds: must be >= 1\n");
  expect_one_line_error(run({"eval", "--worlds", "corridor_20m", "--jobs", "0", "--out", out}),
                        "omninav: error: --jobs: must be >= 1\n");
  EXPECT_FALSE(fs::exists(dir_ / "eval"));
  const std::string nowhere = (dir_ / "nowhere").string();
  expect_one_line_error(run({"process", "--images", nowhere, "--out", (dir_ / "p").string()}),
                        "omninav: error: " + nowhere + ": --images: not a directory\n");
}

// The mapping itself: only the named field of the named source is renamed, with the problem
// (and, for a file, its name and line) kept; any other error passes unchanged.
TEST(NamingFlags, RenamesOnlyTheMappedField) {
  const auto message = [](const std::function<void()>& body) -> std::string {
    try {
      naming_flags({{"eval options", "seeds", "--seeds"}, {"", "images folder", "--images"}}, body);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(message([] { throw_input_error("eval options", 0, "seeds", "must be >= 1"); }),
            "--seeds: must be >= 1");
  EXPECT_EQ(message([] { throw_input_error("legs", 3, "images folder", "not a directory"); }),
            "legs:3: --images: not a directory");
  EXPECT_EQ(message([] { throw_input_error("run options", 0, "seeds", "must be >= 1"); }),
            "run options: seeds: must be >= 1");  // another struct's field of the same name
  EXPECT_EQ(message([] { throw_input_error("eval options", 0, "jobs", "must be >= 1"); }),
            "eval options: jobs: must be >= 1");
  EXPECT_EQ(message([] { throw InputError("calib.yaml: bad"); }), "calib.yaml: bad");
  EXPECT_EQ(message([] {}), "no error");
  EXPECT_EQ(naming_flags({}, [] { return 7; }), 7);
}

TEST_F(CliTest, CameraProjectAndUnprojectAreInverse) {
  const Result un = run({"camera", "unproject", "--pixel", "600.25,380.5"});
  ASSERT_EQ(un.status, 0) << un.err;
  std::istringstream ray(un.out);
  double x, y, z;
  ASSERT_TRUE(ray >> x >> y >> z);
  EXPECT_NEAR(x * x + y * y + z * z, 1.0, 1e-9);
  const Result pr =
      run({"camera", "project", "--point",
           std::to_string(2 * x) + "," + std::to_string(2 * y) + "," + std::to_string(2 * z)});
  ASSERT_EQ(pr.status, 0) << pr.err;
  std::istringstream pixel(pr.out);
  double u, v;
  ASSERT_TRUE(pixel >> u >> v);
  EXPECT_NEAR(u, 600.25, 1e-3);  // std::to_string keeps 6 decimals
  EXPECT_NEAR(v, 380.5, 1e-3);
  EXPECT_EQ(run({"camera", "unproject", "--pixel", "399.5,399.5"}).out, "invalid\n");
  EXPECT_EQ(run({"camera", "project", "--point", "0,0,1"}).out, "invalid\n");
}

TEST_F(CliTest, CameraStdinAnswersLineByLine) {
  const Result r = run({"camera", "unproject", "--stdin"}, "600,400\n0,0\n\n399.5 100\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string l1, l2, l3, l4;
  std::getline(lines, l1);
  std::getline(lines, l2);
  std::getline(lines, l3);
  std::getline(lines, l4);
  EXPECT_EQ(std::count(l1.begin(), l1.end(), ' '), 2);
  EXPECT_EQ(l2, "invalid");
  EXPECT_EQ(l3, "");
  EXPECT_EQ(std::count(l4.begin(), l4.end(), ' '), 2);
  const Result bad = run({"camera", "project", "--stdin"}, "1,2,3\n1,2\n");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("<stdin>:2: expected X,Y,Z"), std::string::npos) << bad.err;
}

TEST_F(CliTest, RunRejectsBadOptions) {
  const std::string out = (dir_ / "run").string();
  expect_one_line_error(run({"run", "--strategy", "zigzag", "--out", out}), "--strategy");
  expect_one_line_error(run({"run", "--range-m", "-1", "--out", out}), "--range-m");
  expect_one_line_error(run({"run", "--world", "nowhere.yaml", "--out", out}), "nowhere.yaml");
  for (const std::string goal : {"1", "1,2,3,4", "a,b", "1,2,0", "1,2,-1", "home"}) {
    expect_one_line_error(run({"run", "--goal", goal, "--out", out}), "--goal");
  }
  expect_one_line_error(run({"eval", "--worlds", "corner", "--goal", "0,1", "--out", out}),
                        "--goal");
  EXPECT_FALSE(fs::exists(fs::path(out) / "run.json"));
}

TEST_F(CliTest, WorldsListAndShow) {
  const Result list = run({"worlds", "list"});
  EXPECT_EQ(list.status, 0);
  EXPECT_NE(list.out.find("corridor_20m"), std::string::npos);
  EXPECT_NE(list.out.find("corner"), std::string::npos);
  const Result show = run({"worlds", "show", "corner"});
  EXPECT_EQ(show.status, 0);
  EXPECT_NE(show.out.find("name: corner"), std::string::npos);
  expect_one_line_error(run({"worlds", "show", "nowhere"}), "nowhere");
}

TEST_F(CliTest, WorldsGenerateWritesLoadableWorlds) {
  const fs::path out = dir_ / "gen";
  const std::vector<std::string> args{"worlds", "generate", "--count", "3",
                                      "--seed", "5",        "--out",   out.string()};
  const Result r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4) << r.out;  // 3 worlds + summary
  EXPECT_NE(r.out.find("wrote 3 worlds to"), std::string::npos) << r.out;
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 3);
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().extension(), ".yaml");
    EXPECT_NE(r.out.find(entry.path().stem().string()), std::string::npos);
    const Result check = run({"worlds", "check", entry.path().string()});
    EXPECT_EQ(check.status, 0) << check.err;
  }
  // The same seed writes the same files.
  const auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const fs::path first = fs::directory_iterator(out)->path();
  const std::string before = text(first);
  const Result again = run(args);
  EXPECT_EQ(again.out, r.out);
  EXPECT_EQ(text(first), before);
  EXPECT_NE(before.find("max_stops:"), std::string::npos);
  expect_one_line_error(
      run({"worlds", "generate", "--count", "0", "--out", (dir_ / "none").string()}), "--count");
  expect_one_line_error(run({"worlds", "generate", "--count", "2"}), "--out");
  expect_one_line_error(
      run({"worlds", "generate", "--seed", "-3", "--out", (dir_ / "none").string()}), "--seed");
  expect_one_line_error(
      run({"worlds", "generate", "--building", "10", "--out", (dir_ / "none").string()}),
      "--building");
  // Checked after the directory was made: the failed command removes it again.
  expect_one_line_error(
      run({"worlds", "generate", "--clutter", "21", "--out", (dir_ / "none").string()}),
      "--clutter: must be in [0, 20]");
  EXPECT_FALSE(fs::exists(dir_ / "none"));
}

}  // namespace
}  // namespace omninav::app

namespace omninav::app {
namespace {

class ProcessTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One rendered leg shared by the tests: 10 images over 1.25 m with a little heading drift.
    // One directory per process: ctest runs each test of this suite in its own process, in
    // parallel.
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("omninav_process_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    std::ofstream csv(*dir_ / "poses.csv");
    for (int k = 0; k < 10; ++k)
      csv << "0.1," << 6.0 + 1.25 * k / 9 << "," << 90.0 + 0.05 * k << "\n";
    csv.close();
    std::ostringstream out, err;
    std::istringstream in;
    ASSERT_EQ(run_cli({"omninav", "render", "--poses", (*dir_ / "poses.csv").string(), "--out",
                       (*dir_ / "leg").string()},
                      out, err, in),
              0)
        << err.str();
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* ProcessTest::dir_ = nullptr;

Result run2(std::vector<std::string> args) {
  args.insert(args.begin(), "omninav");
  std::ostringstream out, err;
  std::istringstream in;
  const int status = run_cli(args, out, err, in);
  return {status, out.str(), err.str()};
}

TEST_F(ProcessTest, WritesMotionJson) {
  const fs::path out = *dir_ / "out";
  const Result r = run2({"process", "--images", (*dir_ / "leg").string(), "--distance", "1.25",
                         "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out / "motion.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  EXPECT_NE(json.find("\"scale\": \"metric\""), std::string::npos);
  EXPECT_NE(json.find("\"image\": \"000009.png\""), std::string::npos);
  EXPECT_NE(json.find("\"bundle_adjustment\""), std::string::npos);
  EXPECT_EQ(json.find("\"status\": \"too_few_tracks\""), std::string::npos);
  // Ten frames, each with a status.
  size_t frames = 0;
  for (size_t pos = json.find("\"status\": \"ok\""); pos != std::string::npos;
       pos = json.find("\"status\": \"ok\"", pos + 1)) {
    ++frames;
  }
  EXPECT_EQ(frames, 11u);  // ten frames and the leg
  // report.html: the leg in one page, its last image inline.
  std::ifstream page(out / "report.html");
  std::stringstream html;
  html << page.rdbuf();
  EXPECT_EQ(html.str().rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.str().find("data:image/jpeg;base64,"), std::string::npos);
  EXPECT_NE(html.str().find("</html>"), std::string::npos);
}

// --bag reads a bag in an omninav built with ROS (tests/bag); without, it says so in one line.
TEST_F(ProcessTest, BagNeedsRos) {
  const fs::path out = *dir_ / "bag_out";
  const Result r =
      run2({"process", "--bag", (*dir_ / "nowhere.bag").string(), "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(OMNINAV_HAVE_ROS ? "nowhere.bag: --bag: not a file"
                                        : "--bag: this omninav was built without ROS"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ProcessTest, BadInputIsOneLineAndWritesNothing) {
  const fs::path out = *dir_ / "bad_out";
  const Result neg = run2(
      {"process", "--images", (*dir_ / "leg").string(), "--distance", "-1", "--out", out.string()});
  EXPECT_EQ(neg.status, 2);
  EXPECT_NE(neg.err.find("--distance"), std::string::npos);
  // 1e20 m was taken (the audit of session 22): motion.json said t = 1e20 m.
  const Result far = run2({"process", "--images", (*dir_ / "leg").string(), "--distance", "1e20",
                           "--out", out.string()});
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.err.find("--distance: must be 0.001 to 1000 metres, got 1e+20"), std::string::npos)
      << far.err;
  // A failure found only at the commit is still the one line on stderr (the progress line went
  // there first; the audit of session 22).
  const fs::path taken = *dir_ / "taken_out";
  fs::create_directories(taken / "motion.json");
  const Result late = run2({"process", "--images", (*dir_ / "leg").string(), "--distance", "1",
                            "--out", taken.string()});
  EXPECT_EQ(late.status, 2);
  EXPECT_EQ(std::count(late.err.begin(), late.err.end(), '\n'), 1) << late.err;
  EXPECT_NE(late.err.find("motion.json: cannot write file: it is a directory"), std::string::npos)
      << late.err;
  const Result missing =
      run2({"process", "--images", (*dir_ / "nowhere").string(), "--out", out.string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("nowhere: --images: not a directory"), std::string::npos)
      << missing.err;
  // A corrupt image among good ones.
  const fs::path broken = *dir_ / "broken";
  fs::create_directories(broken);
  fs::copy_file(*dir_ / "leg" / "000000.png", broken / "000000.png");
  std::ofstream(broken / "000001.png") << "not a png";
  const Result corrupt = run2({"process", "--images", broken.string(), "--out", out.string()});
  EXPECT_EQ(corrupt.status, 2);
  EXPECT_NE(corrupt.err.find("000001.png: not a PNG file"), std::string::npos) << corrupt.err;
  EXPECT_EQ(std::count(corrupt.err.begin(), corrupt.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(out));
}

// An image's name on a dangling link, a link loop, a FIFO, a device or a directory is refused in
// one line naming it (it was dropped, which changed the spacing of --distance over the rest).
TEST_F(ProcessTest, ImageNamesOnAnythingButFilesAreRefused) {
  const fs::path out = *dir_ / "odd_out";
  const auto leg_with = [&](const std::string& name, const std::function<void(fs::path)>& make) {
    const fs::path folder = *dir_ / ("odd_" + name);
    fs::create_directories(folder);
    for (const char* image : {"000000.png", "000001.png", "000002.png"})
      fs::copy_file(*dir_ / "leg" / image, folder / image, fs::copy_options::overwrite_existing);
    make(folder / ("000001b_" + name + ".png"));
    return folder;
  };
  const std::vector<std::pair<std::string, std::function<void(fs::path)>>> odd = {
      {"dangling", [](fs::path p) { fs::create_symlink("/nowhere/at/all.png", p); }},
      {"loop", [](fs::path p) { fs::create_symlink(p.filename(), p); }},
      {"fifo", [](fs::path p) { ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0); }},
      {"device", [](fs::path p) { fs::create_symlink("/dev/zero", p); }},
      {"directory", [](fs::path p) { fs::create_directories(p); }},
  };
  for (const auto& [name, make] : odd) {
    const fs::path folder = leg_with(name, make);
    const Result r =
        run2({"process", "--images", folder.string(), "--distance", "0.3", "--out", out.string()});
    EXPECT_EQ(r.status, 2) << name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("000001b_" + name + ".png: --images: not a regular file"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out)) << name;
  }
}

// A video of the leg read as one leg: a lossless video (FFV1) of the rendered images with a
// repeated frame between each two, every second frame kept, gives the leg the folder gives.
TEST_F(ProcessTest, VideoGivesTheLegAsTheFolderDoes) {
  const fs::path video = *dir_ / "leg.avi";
  {
    cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG,
                           cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10.0, cv::Size(800, 800),
                           false);
    ASSERT_TRUE(writer.isOpened());
    for (int k = 0; k < 10; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", k);
      const cv::Mat image = cv::imread((*dir_ / "leg" / name).string(), cv::IMREAD_GRAYSCALE);
      writer.write(image);
      if (k < 9) writer.write(image);  // frame 2k + 1: dropped by --every 2
    }
  }
  const Result folder = run2({"process", "--images", (*dir_ / "leg").string(), "--distance", "1.25",
                              "--out", (*dir_ / "v_folder").string()});
  const Result r = run2({"process", "--video", video.string(), "--distance", "1.25", "--every", "2",
                         "--out", (*dir_ / "v_out").string()});
  ASSERT_EQ(folder.status, 0) << folder.err;
  ASSERT_EQ(r.status, 0) << r.err;
  const auto read = [](const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  };
  const nlohmann::json a = read(*dir_ / "v_folder" / "motion.json");
  const nlohmann::json b = read(*dir_ / "v_out" / "motion.json");
  EXPECT_EQ(b["status"], a["status"]);
  ASSERT_EQ(b["frames"].size(), 10u);
  EXPECT_EQ(b["frames"][1]["image"], "frame_000002");
  for (size_t k = 0; k < 10; ++k) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(b["frames"][k]["t"][i], a["frames"][k]["t"][i], 1e-9);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(b["frames"][k]["R"][i], a["frames"][k]["R"][i], 1e-9);
  }
  EXPECT_EQ(read(*dir_ / "v_out" / "decision.json")["heading_change_deg"],
            read(*dir_ / "v_folder" / "decision.json")["heading_change_deg"]);

  // Bad input: one line naming the file or flag, nothing written.
  const fs::path out = *dir_ / "v_bad";
  const auto expect_error = [&](const Result& e, const std::string& needle) {
    EXPECT_EQ(e.status, 2);
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
    EXPECT_NE(e.err.find(needle), std::string::npos) << e.err;
  };
  expect_error(run2({"process", "--video", video.string(), "--out", out.string()}),
               "--video: needs --distance");
  expect_error(run2({"process", "--video", (*dir_ / "none.avi").string(), "--distance", "1",
                     "--out", out.string()}),
               "none.avi: --video: not a file");
  expect_error(run2({"process", "--video", (*dir_ / "poses.csv").string(), "--distance", "1",
                     "--out", out.string()}),
               "poses.csv: cannot open as a video");
  expect_error(run2({"process", "--video", video.string(), "--distance", "1", "--calib",
                     "mei_640x480", "--out", out.string()}),
               "leg.avi: frame_000000: image is 800x800");
  expect_error(run2({"process", "--video", video.string(), "--distance", "1", "--every", "19",
                     "--out", out.string()}),
               "leg.avi: needs at least two frames (kept 1 with every 19)");
  expect_error(run2({"process", "--images", (*dir_ / "leg").string(), "--every", "2", "--out",
                     out.string()}),
               "--every");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace omninav::app
