// The unit frame of a mesh (issue 15): a power-of-two scale to a diagonal in
// [0.5, 1), exact both ways, and clear refusals.
#include "lsmap/mesh/unit_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "generated_meshes.h"
#include "lsmap/core/error.h"

namespace lsmap {

TEST(UnitFrame, PowerOfTwoScaleToAUnitDiagonalIsExactBothWays) {
  for (Scalar s : {1.0, 1e-200, 1e150, 1e307, 3.0}) {
    SCOPED_TRACE(s);
    const Mesh m(test::torus(8, 6).vertices() * s, test::torus(8, 6).faces(), {}, {}, "t.off");
    const UnitFrame f = unit_frame(m);
    const Points u = f.to_unit(m.vertices());
    const Scalar d = stable_bbox_diagonal(u);
    EXPECT_GE(d, 0.5);
    EXPECT_LT(d, 1.0);
    EXPECT_EQ(f.center, Vec3::Zero());
    EXPECT_EQ(f.from_unit(u), m.vertices());  // bit for bit
    EXPECT_NEAR(stable_bbox_diagonal(m.vertices()) / s, test::torus(8, 6).bbox_diagonal(), 1e-12);
  }
}

TEST(UnitFrame, DiagonalDoesNotUnderflowOrOverflowInTheSquares) {
  Points p(2, 3);
  p << 0, 0, 0, 3e-200, 4e-200, 0;
  EXPECT_NEAR(stable_bbox_diagonal(p), 5e-200, 1e-213);
  p << -1.5e307, 0, 0, 1.5e307, 4e307, 0;  // max - min alone is fine; squares overflow
  EXPECT_NEAR(stable_bbox_diagonal(p) / 5e307, 1.0, 1e-15);
  p << -1.7e308, 0, 0, 1.7e308, 0, 0;  // the extent itself exceeds double
  EXPECT_TRUE(std::isinf(stable_bbox_diagonal(p)));
}

TEST(UnitFrame, RefusesZeroAndInfiniteExtentsNamingTheFile) {
  Points p(3, 3);
  p << 1, 2, 3, 1, 2, 3, 1, 2, 3;
  const Triangles f = (Triangles(1, 3) << 0, 1, 2).finished();
  try {
    unit_frame(Mesh(p, f, {}, {}, "point.off"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "point.off: all vertices coincide (zero bounding box); expected a surface");
  }
  p << -1e308, 0, 0, 1e308, 0, 0, 0, 1e308, 0;
  try {
    unit_frame(Mesh(p, f, {}, {}, "huge.off"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "huge.off: the bounding-box diagonal exceeds the largest double"),
              std::string::npos)
        << e.what();
  }
  bool ok = true;
  const UnitFrame id = unit_frame_of(p, ok);
  EXPECT_FALSE(ok);
  EXPECT_EQ(id.exponent, 0);
}

TEST(UnitFrame, FarFromTheOriginTheFrameTranslates) {
  Points p = test::torus(8, 6).vertices();
  p.col(2).array() += 1e6;
  const UnitFrame f = unit_frame(Mesh(p, test::torus(8, 6).faces(), {}, {}, "far.off"));
  EXPECT_NEAR(f.center.z(), 1e6, 1e-6);
  const Points u = f.to_unit(p);
  EXPECT_LT(u.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((f.from_unit(u) - p).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace lsmap
