#include "report/run_report.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/world_io.h"
#include "support/test_util.h"

namespace omninav::report {
namespace {

using omninav::testing::occurrences;

TEST(RunReport, Base64IsRfc4648) {  // the RFC's own test vectors
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

JudgedStop stop(int index, bool with_snapshot) {
  JudgedStop s;
  s.stop.index = index;
  s.stop.decided_by = "planes";
  s.stop.decision.range_m = 2.0;
  for (int k = 0; k < 36; ++k) s.stop.decision.sectors.push_back({-M_PI + k * M_PI / 18, k % 5});
  s.stop.decision.empty_areas.push_back({-0.3, 0.3, 0.0});
  if (with_snapshot) {
    StopSnapshot snapshot;
    snapshot.image = cv::Mat(480, 640, CV_8UC1, cv::Scalar(90));
    snapshot.tracks = {{100.0, 100.0}};
    snapshot.edge_points = {{200.0, 200.0}};
    snapshot.floor_boundary = {{300.0, 300.0}};
    s.stop.snapshot = snapshot;
  }
  return s;
}

// One article per stop, numbered as the stops are, an image only where the run kept one, and a
// world's free-text name escaped.
TEST(RunReport, HasAnArticlePerStopAndEscapesNames) {
  RunResult run;
  run.world = "a <script>alert(1)</script> & \"b\"";
  run.stops = {stop(0, true), stop(1, false), stop(2, true)};
  const std::string html = run_report_html(run, RunOptions{}, sim::load_world("corridor_20m"));
  EXPECT_EQ(occurrences(html, "<article class=\"stop\" data-stop="), 3u);
  EXPECT_EQ(occurrences(html, "data-stop=\"1\""), 1u);
  EXPECT_EQ(occurrences(html, "data:image/jpeg;base64,"), 2u);
  EXPECT_EQ(occurrences(html, "<script>alert"), 0u);
  EXPECT_GE(occurrences(html, "a &lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;b&quot;"), 1u);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
}

// An explored run says so, with the judge's shares, not "reached the goal"; the loop-closure
// candidates are counted.
TEST(RunReport, AnExploredRunSaysHowMuchOfTheFloorItSaw) {
  RunResult run;
  run.stops = {stop(0, false)};
  run.success = true;
  run.exploration.emplace();
  run.exploration->explored = true;
  run.exploration->judged.free_share = 0.955;
  run.exploration->judged.reachable_floor_m2 = 147.0;
  run.loop_candidates = 3;
  run.loop_candidates_true = 2;
  run.loop_closures_accepted = 2;
  run.loop_corrections = 1;
  run.chained_position_drift_m = 0.25;
  const std::string html = run_report_html(run, RunOptions{}, sim::load_world("ring"));
  EXPECT_NE(html.find("no frontier left"), std::string::npos);
  EXPECT_NE(html.find("95.5 % of the reachable floor (147 m&sup2;) seen free"), std::string::npos);
  EXPECT_EQ(html.find("reached the goal"), std::string::npos);
  EXPECT_NE(html.find("3 candidates (2 true, judged), 2 accepted (0 wrong, judged), 1 moved the "
                      "estimate; the chain alone drifted 0.250 m"),
            std::string::npos);
}

// The overlay marks what the stop measured where it lies in the (scaled) image.
TEST(RunReport, SnapshotOverlayMarksThePixels) {
  const JudgedStop s = stop(0, true);
  const cv::Mat full = draw_stop_snapshot(*s.stop.snapshot, 640);
  ASSERT_EQ(full.size(), cv::Size(640, 480));
  EXPECT_EQ(full.at<cv::Vec3b>(10, 10), cv::Vec3b(90, 90, 90));    // untouched grey
  EXPECT_NE(full.at<cv::Vec3b>(100, 100), cv::Vec3b(90, 90, 90));  // a track
  EXPECT_NE(full.at<cv::Vec3b>(300, 300), cv::Vec3b(90, 90, 90));  // the floor boundary
  const cv::Mat half = draw_stop_snapshot(*s.stop.snapshot, 320);
  ASSERT_EQ(half.size(), cv::Size(320, 240));
  EXPECT_NE(half.at<cv::Vec3b>(100, 100), cv::Vec3b(90, 90, 90));  // the edge point at (200, 200)
}

}  // namespace
}  // namespace omninav::report

namespace omninav::report {
namespace {

// eval.md's Markdown as HTML: headings, a table's header and rows (not its |---| line),
// paragraphs joined from their lines, text escaped.
TEST(RunReport, MarkdownOfEvalBecomesHtml) {
  const std::string html = markdown_html(
      "# omninav evaluation\n\nfirst line\nsecond <line>\n\n| a | b & c |\n|---|---|\n| 1 | "
      "|\n| 2 | x |\n\n## Runs\n\ntail\n");
  EXPECT_EQ(html,
            "<h1>omninav evaluation</h1>\n<p>first line second &lt;line&gt;</p>\n"
            "<table class=\"eval\">\n<tr><th>a</th><th>b &amp; c</th></tr>\n"
            "<tr><td>1</td><td></td></tr>\n<tr><td>2</td><td>x</td></tr>\n</table>\n"
            "<h2>Runs</h2>\n<p>tail</p>\n");
  const std::string page = eval_report_html("# omninav evaluation\n");
  EXPECT_EQ(occurrences(page, "<h1>"), 1u);  // the page takes the Markdown's heading, not a second
}

}  // namespace
}  // namespace omninav::report
