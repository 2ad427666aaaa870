// The cumulative ground-truth error curve.
#include "lsmap/render/plot.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "test_font.h"

namespace lsmap {
namespace {

TEST(Plot, CumulativeShareOfKnownErrors) {
  const std::vector<Scalar> e{0.01, 0.02, 0.02, 0.1, std::numeric_limits<Scalar>::infinity()};
  EXPECT_DOUBLE_EQ(cumulative_share(e, 0), 0);
  EXPECT_DOUBLE_EQ(cumulative_share(e, 0.01), 0.2);
  EXPECT_DOUBLE_EQ(cumulative_share(e, 0.02), 0.6);
  EXPECT_DOUBLE_EQ(cumulative_share(e, 0.5), 0.8);  // the unreachable one never counts
  EXPECT_DOUBLE_EQ(cumulative_share({}, 1), 0);
}

TEST(Plot, CurveRisesWhereTheErrorsAre) {
  PlotOptions o;
  o.layout.font = test::dejavu();
  o.x_max = 0.2;
  o.title = "test";
  // Every error is 0.1: the curve is 0 left of the middle, 100 % right of it.
  const Image im = cumulative_error_plot({{"", std::vector<Scalar>(50, 0.1)}}, o);
  EXPECT_EQ(im.width(), 640);
  EXPECT_EQ(im.height(), 480);
  const Rgb curve{31, 119, 180};
  int left_low = 0, left_high = 0, right_low = 0, right_high = 0;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) {
      if (im.at(x, y) != curve) continue;
      // Away from the jump (the plot area is not centred in the picture).
      const bool left = x<im.width() * 35 / 100, right = x> im.width() * 75 / 100;
      const bool low = y > im.height() / 2, high = y < im.height() / 2;
      left_low += left && low;
      left_high += left && high;
      right_low += right && low;
      right_high += right && high;
    }
  }
  EXPECT_GT(left_low, 100);
  EXPECT_EQ(left_high, 0);
  EXPECT_GT(right_high, 100);
  EXPECT_EQ(right_low, 0);
  EXPECT_THROW(cumulative_error_plot({}, o), UsageError);
  o.x_max = 0;
  EXPECT_THROW(cumulative_error_plot({{"", {0.1}}}, o), UsageError);
  o.x_max = 0.2;
  o.layout.font.reset();
  EXPECT_THROW(cumulative_error_plot({{"", {0.1}}}, o), UsageError);
}

}  // namespace
}  // namespace lsmap
