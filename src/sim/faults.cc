#include "sim/faults.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/text_parse.h"

namespace omninav::sim {

std::string to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kDrop:
      return "drop";
    case FaultKind::kBlack:
      return "black";
    case FaultKind::kFreeze:
      return "freeze";
    case FaultKind::kBlur:
      return "blur";
    case FaultKind::kExposure:
      return "exposure";
    case FaultKind::kSlip:
      return "slip";
    case FaultKind::kOdomSpike:
      return "odom_spike";
    case FaultKind::kBump:
      return "bump";
  }
  return "unknown";
}

bool FaultSpec::any() const {
  for (double p : probability) {
    if (p > 0.0) return true;
  }
  return false;
}

std::string FaultSpec::text() const {
  std::ostringstream out;
  for (int k = 0; k < kNumFaultKinds; ++k) {
    if (probability[k] <= 0.0) continue;
    if (out.tellp() > 0) out << ",";
    out << to_string(static_cast<FaultKind>(k)) << "=" << probability[k];
  }
  return out.str();
}

namespace {

std::optional<FaultKind> fault_kind(const std::string& name) {
  for (int k = 0; k < kNumFaultKinds; ++k) {
    if (to_string(static_cast<FaultKind>(k)) == name) return static_cast<FaultKind>(k);
  }
  return std::nullopt;
}

}  // namespace

FaultSpec parse_fault_spec(const std::string& text, const std::string& field) {
  FaultSpec spec;
  if (text.empty() || text == "none") return spec;
  const std::string names = "drop, black, freeze, blur, exposure, slip, odom_spike, bump";
  std::vector<std::string> seen;
  for (const std::string& item : split_commas(text)) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError(field + ": expected name=probability, got '" + item + "'");
    }
    const std::string name = item.substr(0, eq);
    const auto kind = fault_kind(name);
    if (!kind) throw InputError(field + ": unknown fault '" + name + "' (one of " + names + ")");
    if (std::find(seen.begin(), seen.end(), name) != seen.end())
      throw InputError(field + ": fault '" + name + "' given twice");
    seen.push_back(name);
    const auto p = parse_numbers(item.substr(eq + 1), 1);
    if (!p || !((*p)[0] >= 0.0 && (*p)[0] <= 1.0)) {
      throw InputError(field + ": " + name + ": the probability must be a number in [0, 1], got '" +
                       item.substr(eq + 1) + "'");
    }
    spec[*kind] = (*p)[0];
  }
  return spec;
}

FaultyRobot::FaultyRobot(Robot& inner, const FaultSpec& spec, uint64_t seed)
    : inner_(inner), spec_(spec), rng_(seed) {}

bool FaultyRobot::draw(FaultKind kind) {
  if (spec_[kind] <= 0.0) return false;  // draws nothing: a fault's absence keeps the others'
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < spec_[kind];
}

cv::Mat FaultyRobot::capture() {
  cv::Mat image = inner_.capture();
  ++captures_;
  const auto log = [&](FaultKind kind, double value = 0.0) {
    log_.push_back({kind, captures_, leg_, value});
  };
  if (draw(FaultKind::kDrop)) {
    log(FaultKind::kDrop);
    return cv::Mat();  // previous_ stays: a frozen camera repeats what it last delivered
  }
  if (draw(FaultKind::kFreeze) && !previous_.empty()) {
    log(FaultKind::kFreeze);
    return previous_.clone();
  }
  if (draw(FaultKind::kBlack)) {
    log(FaultKind::kBlack);
    image = cv::Mat::zeros(image.size(), image.type());
  } else {
    if (draw(FaultKind::kBlur)) {
      log(FaultKind::kBlur);
      cv::GaussianBlur(image, image, cv::Size(), kBlurSigmaPx);
    }
    if (draw(FaultKind::kExposure)) {
      const double gain = 1.0 + (draw_sign() ? kExposureGainJump : -kExposureGainJump);
      log(FaultKind::kExposure, gain);
      image.convertTo(image, -1, gain);
    }
  }
  previous_ = image.clone();
  return image;
}

bool FaultyRobot::draw_sign() {
  return std::bernoulli_distribution(0.5)(rng_);
}

double FaultyRobot::odometry_distance_m() const {
  const double reading = inner_.odometry_distance_m() + odometry_offset_m_ + spike_m_;
  spike_m_ = 0.0;  // a glitch of one reading
  return reading;
}

bool FaultyRobot::advance(double distance_m) {
  if (!in_leg_) {
    in_leg_ = true;
    ++leg_;
    slipping_ = draw(FaultKind::kSlip);
    if (slipping_) log_.push_back({FaultKind::kSlip, captures_ + 1, leg_, kSlipFraction});
  }
  // The wheels turn for the command (or up to the bump); a slipping robot moves half of that.
  double wheels_m = distance_m;
  const bool bumped = draw(FaultKind::kBump);
  if (bumped) {
    const double fraction = std::uniform_real_distribution<double>(0.2, 0.8)(rng_);
    log_.push_back({FaultKind::kBump, captures_ + 1, leg_, fraction});
    wheels_m *= fraction;
  }
  const double moved_m = slipping_ ? kSlipFraction * wheels_m : wheels_m;
  const bool free = inner_.advance(moved_m) && !bumped;
  // Slip: odometry counts the wheels' turns, the part not driven too.
  odometry_offset_m_ += wheels_m - moved_m;
  spike_m_ = 0.0;
  if (draw(FaultKind::kOdomSpike)) {
    log_.push_back({FaultKind::kOdomSpike, captures_ + 1, leg_, kOdomSpikeM});
    spike_m_ = kOdomSpikeM;
  }
  return free;
}

void FaultyRobot::rotate(double angle_rad) {
  in_leg_ = false;
  spike_m_ = 0.0;
  inner_.rotate(angle_rad);
}

}  // namespace omninav::sim
