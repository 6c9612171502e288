#include "common/text_parse.h"

#include <gtest/gtest.h>

namespace omninav {
namespace {

TEST(ParseNumbers, AcceptsCommasAndBlanks) {
  const auto v = parse_numbers(" 1.5, -2,3e-2 ", 3);
  ASSERT_TRUE(v.has_value());
  EXPECT_DOUBLE_EQ((*v)[0], 1.5);
  EXPECT_DOUBLE_EQ((*v)[1], -2.0);
  EXPECT_DOUBLE_EQ((*v)[2], 0.03);
  const auto w = parse_numbers("+4 5", 2);
  ASSERT_TRUE(w.has_value());
  EXPECT_DOUBLE_EQ((*w)[0], 4.0);
}

TEST(ParseNumbers, RejectsWrongCountAndGarbage) {
  EXPECT_FALSE(parse_numbers("1,2", 3).has_value());
  EXPECT_FALSE(parse_numbers("1,2,3,4", 3).has_value());
  EXPECT_FALSE(parse_numbers("1,x,3", 3).has_value());
  EXPECT_FALSE(parse_numbers("1,2,", 2).has_value());
  EXPECT_FALSE(parse_numbers("1;2", 2).has_value());
  EXPECT_FALSE(parse_numbers("nan,1", 2).has_value());
  EXPECT_FALSE(parse_numbers("", 1).has_value());
}

}  // namespace
}  // namespace omninav
