#pragma once

#include <string>

#include "app/cli.h"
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
         " (real = all; README \"Imaging conditions\")";
}

}  // namespace omninav::app
