#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include "common/error.h"

namespace omninav::testing {

// `text` with its first occurrence of `from` replaced by `to` (a test failure if absent).
inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? text : text.replace(pos, from.size(), to);
}

// How many times `what` occurs in `text` (overlapping occurrences counted).
inline size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The one-line InputError message `parse` throws; a test failure if it throws none.
inline std::string input_error_of(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

// A world file: a square hall of the given half-width (metres) around the origin, its start at
// the centre heading +y, the default lighting.
inline std::string square_hall_yaml(int half_width_m) {
  const std::string h = std::to_string(half_width_m);
  return "name: hall\nfloor: {albedo: 0.35}\nceiling: {height: 2.6}\nwalls:\n"
         "  - {from: [-" +
         h + ", -" + h + "], to: [" + h + ", -" + h +
         "]}\n"
         "  - {from: [" +
         h + ", -" + h + "], to: [" + h + ", " + h +
         "]}\n"
         "  - {from: [" +
         h + ", " + h + "], to: [-" + h + ", " + h +
         "]}\n"
         "  - {from: [-" +
         h + ", " + h + "], to: [-" + h + ", -" + h +
         "]}\n"
         "start: {position: [0.0, 0.0], heading_deg: 90.0}\n";
}

// A direction drawn uniformly on the unit sphere.
inline Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

// A file or folder of the real catadioptric images made by others (../shared/realdata,
// docs/reference/real-images.md "Real images"; OMNINAV_REALDATA_DIR at configure time). They are
// not in the repository: a test that needs them fails loudly when they are missing, it never skips.
inline std::string realdata_path(const std::string& relative) {
#ifdef OMNINAV_REALDATA_DIR
  const std::filesystem::path path = std::filesystem::path(OMNINAV_REALDATA_DIR) / relative;
#else
  const std::filesystem::path path = relative;
#endif
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "real data missing: " << path
                  << " (configure with -DOMNINAV_REALDATA_DIR=...)";
  }
  return path.string();
}

}  // namespace omninav::testing
