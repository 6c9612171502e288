#pragma once

#include <string>

#include "report/sim_run.h"
#include "sim/world.h"

namespace omninav::report {

// report.html (docs/reference/outputs.md, "report.html"): one self-contained page a browser
// opens from the run's folder, no network needed. The run's summary; the top view (map, path,
// stops, the true walls); latency and drift along the run; and a slider through the stops, one
// <article class="stop" data-stop="N"> each: its last image overlaid with the feature tracks, the
// edge points and the floor boundary (when the run kept them: NavigatorOptions::
// keep_stop_snapshots), the decision's sectors as a polar plot, the rule that decided, statuses,
// timings and the judge's errors.
std::string run_report_html(const RunResult& run, const RunOptions& options,
                            const sim::World& world);

// report.html of one leg (`omninav process`): the motion, edges, planes and decision in short,
// the leg's last image overlaid as a run's stops are, and the decision's polar plot. `source`:
// where the images came from, for the title.
std::string leg_report_html(const Leg& leg, const LegResult& result, const Calibration& calib,
                            const std::string& source);

// eval's report.html: eval.md (eval_markdown, the one owner of the evaluation's text) as a page.
std::string eval_report_html(const std::string& eval_markdown);

// The subset of Markdown eval.md is written in, as HTML: "# " and "## " headings, pipe tables
// (the first row the header, the |---| row dropped) and paragraphs (consecutive lines); all text
// escaped.
std::string markdown_html(const std::string& markdown);

// The stop's last image with what was measured in it (BGR, at most `max_width_px` wide): tracks
// yellow, edge points cyan, the floor boundary red.
cv::Mat draw_stop_snapshot(const StopSnapshot& snapshot, int max_width_px);

// Standard base64 (RFC 4648, with padding), for data: URLs.
std::string base64(const std::string& bytes);

}  // namespace omninav::report
