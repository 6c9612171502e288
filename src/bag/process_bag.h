#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <vector>

#include "bag/drive_bag.h"
#include "pipeline/drive_legs.h"
#include "pipeline/process_leg.h"

namespace omninav {

struct BagProcessOptions {
  BagTopics topics;
  DriveSplitOptions split;  // legs cut by the bag's odometry
  // Without odometry: legs of this many consecutive images (0: cut by odometry), the images
  // equally spaced over `distance_m` per leg when given (else each leg's length is assumed:
  // PipelineOptions::assumed_leg_length_m). The bag's odometry is then not read.
  int frames_per_leg = 0;
  std::optional<double> distance_m;
  int every = 1;  // of each leg's images, every n-th from the first, and the last

  void check() const;
};

struct BagLegOutcome {
  MotionStatus motion_status = MotionStatus::kOk;
  DecisionStatus decision_status = DecisionStatus::kOk;
};

// A recorded drive from a ROS 1 bag through the pipeline, leg by leg (process_leg, as
// `omninav process` runs it on a folder of images): the bag's images cut into legs by its
// odometry (split_drive) or by frame count, each leg's images read from the bag only when its
// turn comes. Writes `out`/leg_NNN/{motion,decision}.json (and edges.ply, planes.ply when the
// motion was estimated) and `out`/summary.json (docs/reference/outputs.md), all together or none
// (OutputBatch; directories made for a run that fails are removed); files of an earlier run's
// legs beyond this run's are removed. A line per leg on `progress`. Bad input (the bag, a topic,
// images of another size than the calibration's, no legs) is an InputError, raised before any
// output is written.
std::vector<BagLegOutcome> process_bag(const std::filesystem::path& bag,
                                       const std::filesystem::path& out, const Calibration& calib,
                                       const RobotGeometry& robot, const PipelineOptions& options,
                                       const BagProcessOptions& bag_options,
                                       std::ostream& progress);

}  // namespace omninav
