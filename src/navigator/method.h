#pragma once

#include <optional>
#include <string>
#include <vector>

#include "navigator/navigator.h"

namespace omninav {

// What the navigator runs (`omninav run|eval --method`).
enum class Method {
  kFull,   // every extension to the papers on: the options' defaults
  kSeeds,  // the papers' pipeline alone ([Textureless-Nav] §II-§V, [IAS-12]), every extension off
};
std::string to_string(Method method);
// "full" or "seeds"; nullopt for any other name.
std::optional<Method> parse_method(const std::string& name);

// The one place that says what a method changes in the navigator's options. kFull leaves them as
// they are. kSeeds runs the papers' heading rules alone (the goal's, the planes', the fixed turn)
// and switches off every other extension to the papers: no look before the leg, no early stop, no
// decision without motion or with the map, no unmeasured floor edges, the floor boundary and the
// edge points out of the decision, no floor-triangle refutation, no floor check of the leg's scale;
// and it puts the motion on the papers' path (the 8-point and bundle adjustment on the rays alone,
// no floor prior), which a caller's explicit choice of motion may replace afterwards. A goal stays:
// the navigator heads for it among the empty areas the papers' decision finds
// (choose_goal_heading), and success means reaching it.
void apply_method(Method method, NavigatorOptions* options);
// The settings apply_method makes, by the options' names (common/options.h): none for kFull.
std::vector<Setting> method_settings(Method method);

}  // namespace omninav
