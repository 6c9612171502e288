#include "bag/process_bag.h"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <numeric>
#include <ostream>
#include <regex>
#include <sstream>

#include "common/atomic_write.h"
#include "common/error.h"
#include "common/json_text.h"
#include "common/units.h"
#include "pipeline/leg_io.h"

namespace omninav {
namespace fs = std::filesystem;
namespace {

// The files a leg's directory may hold (add_leg_outputs).
constexpr const char* kLegFiles[] = {"motion.json", "decision.json", "edges.ply", "planes.ply"};

std::string leg_dir_name(size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "leg_%03zu", index);
  return name;
}

// Directories leg_NNN in `out` from an earlier run with NNN >= `count`.
std::vector<fs::path> stale_leg_dirs(const fs::path& out, size_t count) {
  std::vector<fs::path> stale;
  std::error_code ec;
  const std::regex leg_name("leg_([0-9]{3,})");
  for (const fs::directory_entry& entry : fs::directory_iterator(out, ec)) {
    std::smatch match;
    const std::string name = entry.path().filename().string();
    if (entry.is_directory(ec) && std::regex_match(name, match, leg_name) &&
        std::stoul(match[1].str()) >= count) {
      stale.push_back(entry.path());
    }
  }
  return stale;
}

}  // namespace

void BagProcessOptions::check() const {
  split.check();
  if (frames_per_leg != 0 && frames_per_leg < 2) {
    throw_input_error("", 0, "frames per leg",
                      "must be at least 2, got " + std::to_string(frames_per_leg));
  }
  if (distance_m && frames_per_leg == 0) {
    throw_input_error("", 0, "distance",
                      "is for legs cut by frame count: the odometry measures the legs it cuts");
  }
  if (every < 1) throw_input_error("", 0, "every", "must be at least 1");
}

std::vector<BagLegOutcome> process_bag(const fs::path& bag_file, const fs::path& out,
                                       const Calibration& calib, const RobotGeometry& robot,
                                       const PipelineOptions& options,
                                       const BagProcessOptions& bag_options,
                                       std::ostream& progress) {
  bag_options.check();
  BagTopics topics = bag_options.topics;
  topics.read_odometry = bag_options.frames_per_leg == 0;
  const DriveBag bag(bag_file, topics, calib.camera);
  const std::vector<double>& stamps = bag.image_stamps_s();

  std::vector<DriveLeg> legs;
  if (bag_options.frames_per_leg > 0) {
    std::vector<int> by_time(stamps.size());
    std::iota(by_time.begin(), by_time.end(), 0);
    std::stable_sort(by_time.begin(), by_time.end(),
                     [&](int a, int b) { return stamps[a] < stamps[b]; });
    legs = split_by_frames(static_cast<int>(stamps.size()), bag_options.frames_per_leg,
                           bag_options.distance_m);
    for (DriveLeg& leg : legs) {
      for (int& k : leg.images) k = by_time[k];
    }
  } else {
    if (bag.odometry().empty()) {
      throw_input_error(bag_file.string(), 0, "frames per leg",
                        "needed: the bag has no nav_msgs/Odometry messages to cut it into legs");
    }
    legs = split_drive(stamps, bag.odometry(), bag_options.split);
  }
  for (DriveLeg& leg : legs) leg = every_nth_image(leg, bag_options.every);

  if (legs.empty()) {
    std::ostringstream why;
    if (bag_options.frames_per_leg > 0) {
      why << "no legs found: " << stamps.size() << " images make no run of two";
    } else {
      why << "no legs found: the odometry shows no straight forward stretch of at least "
          << bag_options.split.min_leg_fraction * bag_options.split.leg_length_m
          << " m with two images (" << stamps.size() << " images, " << bag.odometry().size()
          << " odometry readings)";
    }
    throw_input_error(bag_file.string(), 0, "", why.str());
  }

  progress << "process: " << bag_file.string() << ": " << stamps.size() << " images on "
           << bag.image_topic();
  if (!bag.odometry_topic().empty()) {
    progress << ", " << bag.odometry().size() << " odometry readings on " << bag.odometry_topic();
  }
  progress << ": " << legs.size() << (legs.size() == 1 ? " leg" : " legs") << "\n";

  OutputBatch outputs;  // its directories too: a failed run leaves no trace
  try {
    outputs.make_directories(out);
  } catch (const InputError&) {
    throw_input_error(out.string(), 0, "output directory", "cannot create");
  }
  nlohmann::json summary_legs = nlohmann::json::array();
  std::vector<BagLegOutcome> outcomes;
  for (size_t i = 0; i < legs.size(); ++i) {
    const DriveLeg& drive_leg = legs[i];
    Leg leg;
    leg.images = bag.read_images(drive_leg.images);
    for (int k : drive_leg.images) {
      leg.names.push_back(bag.image_names()[k]);
      leg.stamps_s.push_back(stamps[k]);
    }
    leg.odometry_m = drive_leg.odometry_m;
    const LegResult result = process_leg(leg, calib, robot, options);

    const fs::path dir = out / leg_dir_name(i);
    outputs.make_directories(dir);
    add_leg_outputs(dir, leg, result, &outputs);
    nlohmann::json entry = leg_summary_json(static_cast<int>(i), leg, result);
    entry["dir"] = leg_dir_name(i);
    summary_legs.push_back(entry);
    outcomes.push_back({result.motion.status, result.decision.status});

    progress << "process: leg " << i + 1 << "/" << legs.size() << ": " << leg.images.size()
             << " images";
    if (!leg.odometry_m.empty()) {
      progress << ", " << std::fixed << std::setprecision(2) << leg.odometry_m.back() << " m";
    }
    progress << ", motion " << to_string(result.motion.status) << ", decision "
             << to_string(result.decision.status);
    if (result.decision.status == DecisionStatus::kOk) {
      progress << " (heading change " << std::fixed << std::setprecision(1)
               << result.decision.heading_change_rad * kDegPerRad << " deg)";
    }
    progress << ", " << std::fixed << std::setprecision(0) << result.total_ms << " ms\n";
    progress.unsetf(std::ios::floatfield);
  }

  nlohmann::json summary;
  summary["bag"] = bag_file.string();
  summary["image_topic"] = bag.image_topic();
  summary["odometry_topic"] =
      bag.odometry_topic().empty() ? nlohmann::json(nullptr) : nlohmann::json(bag.odometry_topic());
  summary["images"] = stamps.size();
  const bool by_frames = bag_options.frames_per_leg > 0;
  summary["split"] = {{"by", by_frames ? "frames" : "odometry"},
                      {"leg_length_m", by_frames ? nlohmann::json(nullptr)
                                                 : nlohmann::json(bag_options.split.leg_length_m)},
                      {"frames_per_leg", by_frames ? nlohmann::json(bag_options.frames_per_leg)
                                                   : nlohmann::json(nullptr)},
                      {"every", bag_options.every}};
  summary["legs"] = summary_legs;
  outputs.add_text(out / "summary.json", json_text(summary));
  const std::vector<fs::path> stale = stale_leg_dirs(out, legs.size());
  for (const fs::path& dir : stale) {
    for (const char* file : kLegFiles) outputs.remove_stale(dir / file);
  }
  outputs.commit();
  std::error_code ec;
  for (const fs::path& dir : stale) fs::remove(dir, ec);  // only when it is empty now
  return outcomes;
}

}  // namespace omninav
