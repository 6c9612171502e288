#include "common/stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace omninav {
namespace {

// The one median of the library (camera scale, annulus background, report figures).
TEST(Median, MiddleValueOrMeanOfTheTwoMiddleOnes) {
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(median({4.0}), 4.0);
  EXPECT_EQ(median({9.0, 1.0, 5.0}), 5.0);
  EXPECT_EQ(median({8.0, 2.0, 6.0, 4.0}), 5.0);  // unsorted, even: (4 + 6) / 2
  EXPECT_EQ(median({1.0, 1.0, 7.0, 100.0}), 4.0);
}

TEST(Median, OrNanForNoValues) {
  EXPECT_TRUE(std::isnan(median_or_nan({})));
  EXPECT_EQ(median_or_nan({8.0, 2.0, 6.0, 4.0}), 5.0);
}

// A parabola's vertex from three samples: exact for a parabola, half a step at most, 0 without a
// maximum.
TEST(Stats, ParabolaPeakOffsetIsTheVertex) {
  const auto f = [](double x) { return 5.0 - 2.0 * (x - 0.3) * (x - 0.3); };
  EXPECT_NEAR(parabola_peak_offset(f(-1), f(0), f(1)), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(parabola_peak_offset(1.0, 1.0, 0.0), -0.5);  // a plateau to the left
  EXPECT_DOUBLE_EQ(parabola_peak_offset(1.0, 0.0, 1.0), 0.0);   // a minimum
  EXPECT_DOUBLE_EQ(parabola_peak_offset(2.0, 2.0, 2.0), 0.0);   // flat
}

}  // namespace
}  // namespace omninav
