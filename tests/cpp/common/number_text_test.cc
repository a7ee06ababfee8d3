#include "common/number_text.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace barn {
namespace {

TEST(NumberTextTest, TheShortestTextThatReadsBackTheSame) {
  EXPECT_EQ(NumberText(0.05), "0.05");
  EXPECT_EQ(NumberText(100), "100");
  EXPECT_EQ(NumberText(-2.5), "-2.5");
  EXPECT_EQ(NumberText(3.14), "3.14");
  EXPECT_EQ(NumberText(1e-6), "1e-06");
  for (const double value : {0.1 + 0.2, 1.0 / 3.0, 6.02214076e23, -1e-300})
    EXPECT_EQ(std::stod(NumberText(value)), value) << NumberText(value);
  EXPECT_EQ(NumberText(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
}  // namespace barn
