#pragma once

#include <string>
#include <vector>

#include "sim/renderer.h"

namespace omninav::sim {

// Named imaging conditions of real cameras, each switching on one RenderOptions effect at a
// preset value (docs/design/renderer.md, "Imaging conditions"):
//   clean       nothing (the options as given)
//   exposure    exposure_jitter = 0.3   (automatic exposure, +-30 % between frames)
//   vignetting  vignetting = 0.4        (40 % darker at the annulus' outer edge)
//   motion_blur motion_blur_m = 0.01    (0.4 m/s during a 25 ms exposure)
//   jpeg        jpeg_quality = 75
//   noise       noise_sigma = 3.0       (grey levels)
//   texture     texture_contrast = 0.08 (slight albedo variation on every surface)
//   gloss       floor_gloss = 0.15      (lamps and walls reflected in the floor)
//   real        all of the above
std::vector<std::string> condition_names();

// `base` with the conditions of `spec` applied: a comma-separated list of names from
// condition_names() (spaces around names are ignored; later names only add effects). Throws
// InputError naming the field "conditions" and the bad item for an unknown or empty name.
RenderOptions apply_conditions(RenderOptions base, const std::string& spec);

}  // namespace omninav::sim
