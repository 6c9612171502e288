#pragma once

#include <string>

#include "app/cli.h"
#include "common/error.h"
#include "sim/faults.h"
#include "sim/render_conditions.h"

namespace omninav::app {

// `--conditions LIST` (render, run, eval): sim::apply_conditions, its InputError naming the flag.
inline sim::RenderOptions conditions_flag(const sim::RenderOptions& base, const std::string& list) {
  return naming_flags({{"render options", "conditions", "--conditions"}},
                      [&] { return sim::apply_conditions(base, list); });
}

// The help text of --conditions.
inline std::string conditions_flag_help() {
  std::string names;
  for (const std::string& n : sim::condition_names()) names += (names.empty() ? "" : ", ") + n;
  return "Imaging conditions of real cameras, comma-separated: " + names +
         " (real = all; docs/design/renderer.md)";
}

// `--faults SPEC` (run, eval): sim::parse_fault_spec.
inline constexpr const char* kFaultsFlagHelp =
    "Faults to inject, name=probability,...: drop, black, freeze, blur, exposure (per image), "
    "slip (per leg), odom_spike, bump (per step); e.g. drop=0.05,slip=0.05";

}  // namespace omninav::app
