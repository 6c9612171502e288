#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/process_leg.h"

namespace omninav {

// Reads every PNG, JPEG and PGM file of `dir` (extension case-insensitive; hidden files skipped),
// in file-name order, as 8-bit grey images. An empty directory, an undecodable file or an image
// whose size differs from the calibration is an InputError naming the file.
Leg load_leg_images(const std::filesystem::path& dir, const Camera& camera);

// motion.json (format: README.md, "Output files"): per frame the cam0_from_camk rotation
// (row-major) and translation, the supporting feature count and the status; the scale; timings.
std::string motion_json(const Leg& leg, const LegResult& result);

// edges.ply: ASCII PLY of the 3-D edge points in the first camera's frame (metres when the leg is
// metric), with properties depth_sigma (1-sigma depth uncertainty), num_frames, score (ZNCC),
// parallax_deg and the frame-0 pixel (u, v). Opens in MeshLab and CloudCompare.
std::string edges_ply(const EdgeResult& edges);

// planes.ply: ASCII PLY mesh of the kept triangles (faces) over the edge points used for planes
// (vertices), first camera frame.
std::string planes_ply(const LegResult& result);

// decision.json (README.md, "Output files"): the heading change and how it was found.
std::string decision_json(const LegResult& result);
// The decision itself (status, heading change, strategy, range, points in range, sectors with
// their counts, empty areas; degrees): decision.json's core and each stop's in run.json.
nlohmann::json heading_decision_json(const HeadingDecision& decision);

}  // namespace omninav
