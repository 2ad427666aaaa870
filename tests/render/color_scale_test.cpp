// Percentile clipping and log placement of the figures' colour scale.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "lsmap/render/colormap.h"
#include "lsmap/render/figures.h"

namespace lsmap {
namespace {

TEST(ColorScale, PercentileOfAKnownSet) {
  // 0, 1, ..., 100 (shuffled, with non-finite entries that must be ignored):
  // the p-th percentile is p.
  std::vector<Scalar> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  v.push_back(std::numeric_limits<Scalar>::quiet_NaN());
  v.push_back(std::numeric_limits<Scalar>::infinity());
  EXPECT_DOUBLE_EQ(percentile(v, 95), 95);
  EXPECT_DOUBLE_EQ(percentile(v, 0), 0);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 100);
  EXPECT_DOUBLE_EQ(percentile(v, 12.5), 12.5);
  // Linear interpolation between order statistics: {1, 2, 3, 4}, rank 0.95 * 3 = 2.85.
  EXPECT_NEAR(percentile({4, 1, 3, 2}, 95), 3.85, 1e-12);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

TEST(ColorScale, ClippedAtThe95thPercentileSoSpikesDoNotDarkenTheRest) {
  // 95 small errors 0.01 .. 0.95 and 5 spikes of 100: a 0..max scale would put
  // every small error in the bottom 1 % of the map.
  std::vector<Scalar> v;
  for (int i = 1; i <= 95; ++i) v.push_back(i / 100.0);
  for (int i = 0; i < 5; ++i) v.push_back(100);
  const ColorScale s = make_color_scale(v, 95, false, true);
  EXPECT_DOUBLE_EQ(s.lo, 0);
  // rank 0.95 * 99 = 94.05: between the 95th value (0.95) and the first spike.
  EXPECT_NEAR(s.hi, 0.95 + 0.05 * (100 - 0.95), 1e-9);
  EXPECT_NEAR(s.position(0.5), 0.5 / s.hi, 1e-12);
  EXPECT_DOUBLE_EQ(s.position(100), 1);  // the spikes are clipped to the top colour
  EXPECT_EQ(s.color(100), viridis(1));
  const ColorScale full = make_color_scale(v, 100, false, true);
  EXPECT_DOUBLE_EQ(full.hi, 100);

  FigureOptions fo;  // the figures' default: 95th percentile, from zero
  EXPECT_NEAR(figure_scale(v, fo).hi, s.hi, 1e-12);
  fo.range_max = 2;  // an explicit top wins
  EXPECT_DOUBLE_EQ(figure_scale(v, fo).hi, 2);
}

TEST(ColorScale, LogScalePlacesDecadesEvenly) {
  ColorScale s;
  s.lo = 1e-4;
  s.hi = 1e-1;
  s.log = true;
  EXPECT_NEAR(s.position(1e-3), 1.0 / 3, 1e-12);
  EXPECT_NEAR(s.position(1e-2), 2.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(s.position(0), 0);
  EXPECT_DOUBLE_EQ(s.position(1), 1);
  EXPECT_NEAR(s.value_at(0.5), std::sqrt(1e-4 * 1e-1), 1e-15);
  // From data: lo is the smallest positive value, zeros are ignored for it.
  const ColorScale d = make_color_scale({0, 1e-3, 1e-2, 5e-2}, 100, true, true);
  EXPECT_TRUE(d.log);
  EXPECT_DOUBLE_EQ(d.lo, 1e-3);
  EXPECT_DOUBLE_EQ(d.hi, 5e-2);
  // Nothing positive: a three-decade scale below hi.
  const ColorScale z = make_color_scale({0, 0}, 100, true, true);
  EXPECT_GT(z.lo, 0);
  EXPECT_LT(z.lo, z.hi);
  // A constant field is widened so that hi > lo.
  const ColorScale c = make_color_scale({3, 3, 3}, 95, false, false);
  EXPECT_GT(c.hi, c.lo);
}

}  // namespace
}  // namespace lsmap
