#include "sim/render_conditions.h"

#include "common/error.h"
#include "common/text_parse.h"

namespace omninav::sim {
namespace {

struct Condition {
  const char* name;
  void (*apply)(RenderOptions&);
};

// The preset values; `real` applies every entry.
constexpr Condition kConditions[] = {
    {"clean", [](RenderOptions&) {}},
    {"exposure", [](RenderOptions& o) { o.exposure_jitter = 0.3; }},
    {"vignetting", [](RenderOptions& o) { o.vignetting = 0.4; }},
    {"motion_blur", [](RenderOptions& o) { o.motion_blur_m = 0.01; }},
    {"jpeg", [](RenderOptions& o) { o.jpeg_quality = 75; }},
    {"noise", [](RenderOptions& o) { o.noise_sigma = 3.0; }},
    {"texture", [](RenderOptions& o) { o.texture_contrast = 0.08; }},
    {"gloss", [](RenderOptions& o) { o.floor_gloss = 0.15; }},
};

std::string trimmed(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string known_names() {
  std::string names;
  for (const std::string& n : condition_names()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

}  // namespace

std::vector<std::string> condition_names() {
  std::vector<std::string> names;
  for (const Condition& c : kConditions) names.emplace_back(c.name);
  names.emplace_back("real");
  return names;
}

RenderOptions apply_conditions(RenderOptions base, const std::string& spec) {
  for (const std::string& raw : split_commas(spec)) {
    const std::string item = trimmed(raw);
    bool known = false;
    for (const Condition& c : kConditions) {
      if (item == c.name || item == "real") {
        c.apply(base);
        known = known || item == c.name || item == "real";
      }
    }
    if (!known) {
      throw_input_error("render options", 0, "conditions",
                        (item.empty() ? std::string("empty condition name")
                                      : "unknown condition '" + item + "'") +
                            " in '" + spec + "' (known: " + known_names() + ")");
    }
  }
  base.check();
  return base;
}

}  // namespace omninav::sim
