#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "common/atomic_write.h"
#include "pipeline/process_leg.h"

namespace omninav {

// A recorded leg's distance (`process --distance`, Python's distance_m) is at least this, and
// at most kMaxLegDistanceM: a shorter leg has no parallax to measure (the papers' legs are 1.25 m).
inline constexpr double kMinLegDistanceM = 1e-3;
inline constexpr double kMaxLegDistanceM = 1000.0;  // as a bag's legs (drive_legs.h)
// InputError "<field>: must be 0.001 to 1000 metres, got <metres>" unless it is.
void check_leg_distance(double metres, const std::string& field);

// Reads every PNG, JPEG and PGM file of `dir` (extension case-insensitive; hidden files skipped),
// in file-name order, as 8-bit grey images. An empty directory, an undecodable file or an image
// whose size differs from the calibration is an InputError naming the file.
Leg load_leg_images(const std::filesystem::path& dir, const Camera& camera);

// An InputError naming `name` unless `image` has the calibration's size.
void check_image_size(const cv::Mat& image, const Camera& camera, const std::string& name);

// A video file (anything OpenCV's VideoCapture reads) as one leg: every `every`-th frame from the
// first, as 8-bit grey, named frame_NNNNNN by its index in the video. A missing or unreadable
// file, fewer than two frames kept or a frame whose size differs from the calibration is an
// InputError naming the file.
Leg load_video_leg(const std::filesystem::path& file, const Camera& camera, int every);

// One leg's output files in `dir`: motion.json, decision.json and, when the motion was
// estimated, edges.ply and planes.ply (else an earlier run's are removed), as part of `outputs`.
void add_leg_outputs(const std::filesystem::path& dir, const Leg& leg, const LegResult& result,
                     OutputBatch* outputs);

// summary.json's entry for one leg of a recorded drive (docs/reference/outputs.md): its index,
// image count, first and last time stamps, odometry distance, motion and decision status and
// heading change.
nlohmann::json leg_summary_json(int index, const Leg& leg, const LegResult& result);

// motion.json (format: docs/reference/outputs.md): per frame the cam0_from_camk rotation
// (row-major) and translation, the supporting feature count and the status; the scale; timings;
// the first and last images' time stamps when the leg has them.
std::string motion_json(const Leg& leg, const LegResult& result);

// edges.ply: ASCII PLY of the 3-D edge points in the first camera's frame (metres when the leg is
// metric), with properties depth_sigma (1-sigma depth uncertainty), num_frames, score (ZNCC),
// parallax_deg and the frame-0 pixel (u, v). Opens in MeshLab and CloudCompare.
std::string edges_ply(const EdgeResult& edges);

// planes.ply: ASCII PLY mesh of the kept triangles (faces) over the edge points used for planes
// (vertices), first camera frame.
std::string planes_ply(const LegResult& result);

// decision.json (docs/reference/outputs.md): the heading change and how it was found.
std::string decision_json(const LegResult& result);
// The decision itself (status, heading change, strategy, range, points in range, sectors with
// their counts, empty areas; degrees): decision.json's core and each stop's in run.json.
nlohmann::json heading_decision_json(const HeadingDecision& decision);

}  // namespace omninav
