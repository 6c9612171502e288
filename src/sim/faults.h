#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "robot/robot.h"

namespace omninav::sim {

// The faults a robot meets in the field, injected in the closed loop (omninav run|eval --faults).
// Image faults are drawn per captured image, `slip` per leg (the advances between two turns),
// `odom_spike` and `bump` per step (one advance between two images).
enum class FaultKind {
  kDrop,       // the image is missing (an empty image)
  kBlack,      // the image is black (a covered lens, a dead exposure)
  kFreeze,     // the previous image again (a stuck camera driver)
  kBlur,       // motion blur: a Gaussian blur of sigma kBlurSigmaPx
  kExposure,   // a gain jump of +-kExposureGainJump
  kSlip,       // the wheels slip for a whole leg: the robot advances half, odometry reports all
  kOdomSpike,  // the first odometry reading after a step is kOdomSpikeM too far (then true again)
  kBump,       // an unseen low obstacle stops the robot part-way through the step
};
constexpr int kNumFaultKinds = 8;
std::string to_string(FaultKind kind);  // the name used in --faults: "drop", "odom_spike", ...

constexpr double kBlurSigmaPx = 2.5;
constexpr double kExposureGainJump = 0.4;
constexpr double kSlipFraction = 0.5;  // of each commanded advance actually driven
constexpr double kOdomSpikeM = 0.3;

// Probability of each fault (per image, leg or step as FaultKind says); all zero: no faults.
struct FaultSpec {
  double probability[kNumFaultKinds] = {};

  double& operator[](FaultKind kind) { return probability[static_cast<int>(kind)]; }
  double operator[](FaultKind kind) const { return probability[static_cast<int>(kind)]; }
  bool any() const;
  std::string text() const;  // "drop=0.05,slip=0.05" (the faults given, in FaultKind order)
};

// Parses "name=probability,..." (names as to_string(FaultKind)); "" or "none" is no faults.
// Throws InputError naming `field` (the flag or option) on an unknown name or a probability
// outside [0, 1].
FaultSpec parse_fault_spec(const std::string& text, const std::string& field);

// One fault as injected. `capture` is the robot's image count when it struck (the image's own
// number for image faults, 1-based; the next image's for odometry faults), `leg` the leg's.
struct InjectedFault {
  FaultKind kind = FaultKind::kDrop;
  int capture = 0;
  int leg = 0;
  double value = 0.0;  // the gain for kExposure, the step fraction driven for kBump, else 0
};

// A Robot that passes every call to `inner` and injects faults on the way. Deterministic for a
// seed. The log is ground truth about the run: only evaluation and reporting read it.
class FaultyRobot : public Robot {
 public:
  FaultyRobot(Robot& inner, const FaultSpec& spec, uint64_t seed);

  cv::Mat capture() override;
  double odometry_distance_m() const override;
  double odometry_rotation_rad() const override { return inner_.odometry_rotation_rad(); }
  bool advance(double distance_m) override;
  void rotate(double angle_rad) override;

  const std::vector<InjectedFault>& log() const { return log_; }

 private:
  bool draw(FaultKind kind);
  bool draw_sign();

  Robot& inner_;
  FaultSpec spec_;
  std::mt19937_64 rng_;
  std::vector<InjectedFault> log_;
  cv::Mat previous_;  // the last image handed out (what a frozen camera repeats)
  int captures_ = 0;
  int leg_ = 0;
  bool in_leg_ = false;             // an advance since the last turn
  bool slipping_ = false;           // this leg slips
  double odometry_offset_m_ = 0.0;  // slip: distance reported but not driven
  mutable double spike_m_ = 0.0;    // the next reading's spike (one reading only)
};

}  // namespace omninav::sim
