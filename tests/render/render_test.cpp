#include "lsmap/render/render.h"

#include <gtest/gtest.h>
#include <png.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/render/camera.h"
#include "lsmap/render/colormap.h"
#include "lsmap/render/compose.h"
#include "lsmap/render/figures.h"
#include "lsmap/render/png.h"
#include "test_data.h"
#include "test_font.h"

namespace lsmap {
namespace {

using test::uv_sphere;

Index extreme_vertex(const Mesh& m, int axis, bool max) {
  Index best = 0;
  for (Index i = 1; i < m.num_vertices(); ++i) {
    const Scalar a = m.vertices()(i, axis), b = m.vertices()(best, axis);
    if (max ? a > b : a < b) best = i;
  }
  return best;
}

// Decodes PNG bytes with libpng's simplified API into RGB8.
Image decode(const std::vector<unsigned char>& bytes) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()), 0);
  img.format = PNG_FORMAT_RGB;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  EXPECT_NE(png_image_finish_read(&img, nullptr, out.data().data(), 0, nullptr), 0);
  png_image_free(&img);
  return out;
}

TEST(Png, RoundTripKeepsEveryPixel) {
  Image im(37, 23);
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) {
      im.set(x, y,
             {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 11),
              static_cast<std::uint8_t>((x * y) & 255)});
    }
  }
  const std::vector<unsigned char> bytes = encode_png(im);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(png_sig_cmp(bytes.data(), 0, 8), 0);
  const Image back = decode(bytes);
  EXPECT_EQ(back.width(), 37);
  EXPECT_EQ(back.height(), 23);
  EXPECT_TRUE(back == im);
  EXPECT_THROW(encode_png(Image()), UsageError);
}

TEST(Render, SphereCentreIsShadedAndCornersAreBackground) {
  const Mesh sphere = uv_sphere();
  RenderStyle s;
  s.width = 101;
  s.height = 101;
  const Image im = render_mesh(sphere, s);
  ASSERT_EQ(im.width(), 101);
  ASSERT_EQ(im.height(), 101);
  const Rgb bg = s.background;
  EXPECT_EQ(im.at(0, 0), bg);
  EXPECT_EQ(im.at(100, 0), bg);
  EXPECT_EQ(im.at(0, 100), bg);
  EXPECT_EQ(im.at(100, 100), bg);
  // At the centre the normal points at the camera: the headlight term is
  // n . l with l = normalize(-forward + 0.35 up - 0.2 right).
  const Scalar diffuse = 1 / std::sqrt(1 + 0.35 * 0.35 + 0.2 * 0.2);
  const Color expected = (s.ambient + (1 - s.ambient) * diffuse) * s.base_color;
  const Rgb c = im.at(50, 50), e = to_rgb(expected);
  EXPECT_NE(c, bg);
  EXPECT_NEAR(c.r, e.r, 4);
  EXPECT_NEAR(c.g, e.g, 4);
  EXPECT_NEAR(c.b, e.b, 4);
  // Darker towards the silhouette than at the centre.
  const Rgb rim = im.at(50 + 44, 50);
  EXPECT_NE(rim, bg);
  EXPECT_LT(rim.r + rim.g + rim.b, c.r + c.g + c.b);
}

TEST(Render, DotOnVisibleSideShowsAndHiddenOneDoesNot) {
  const Mesh sphere = uv_sphere();
  RenderStyle s;
  s.width = 120;
  s.height = 120;
  DotSet dot;
  dot.radius = 5;
  const Image plain = render_mesh(sphere, s);
  const Index front = extreme_vertex(sphere, 2, true), back = extreme_vertex(sphere, 2, false);
  const Camera cam = camera_for(sphere, s);

  RenderStyle f = s;
  dot.points = {sphere.vertex(front)};
  f.dots = {dot};
  const Image with_front = render_mesh(sphere, f);
  const Vec3 p = cam.project(sphere.vertex(front));
  EXPECT_EQ(with_front.at(static_cast<int>(p.x()), static_cast<int>(p.y())), to_rgb(dot.color));
  EXPECT_FALSE(with_front == plain);

  RenderStyle b = s;
  dot.points = {sphere.vertex(back)};
  b.dots = {dot};
  EXPECT_TRUE(render_mesh(sphere, b) == plain);

  // Turn the sphere half around the y axis: the same vertex is now at the back.
  Points flipped = sphere.vertices();
  flipped.col(2) *= -1;
  flipped.col(0) *= -1;
  const Mesh turned = sphere.with_vertices(flipped);
  RenderStyle t = s;
  dot.points = {turned.vertex(front)};
  t.dots = {dot};
  EXPECT_TRUE(render_mesh(turned, t) == render_mesh(turned, s));
}

TEST(Render, DeterministicBytes) {
  const Mesh cow = read_mesh(test::cgal_mesh("cow.off"));
  RenderStyle s;
  s.width = 160;
  s.height = 120;
  s.view = View::three_quarter;
  s.color_source = ColorSource::scalar;
  s.scalar = cow.vertices().col(1);
  DotSet dots;
  dots.points = {cow.vertex(0), cow.vertex(100), cow.vertex(2000)};
  dots.labels = {"1", "2", "3"};
  s.dots = {dots};
  s.font = test::dejavu();
  const std::vector<unsigned char> a = encode_png(render_mesh(cow, s));
  const std::vector<unsigned char> b = encode_png(render_mesh(cow, s));
  EXPECT_EQ(a, b);
}

TEST(Render, WrongAttributeSizesThrow) {
  const Mesh sphere = uv_sphere(6, 8);
  RenderStyle s;
  s.width = s.height = 16;
  s.color_source = ColorSource::scalar;
  s.scalar = Vector::Zero(3);
  EXPECT_THROW(render_mesh(sphere, s), UsageError);
  s.color_source = ColorSource::face_colors;
  s.colors = ColorMatrix::Zero(sphere.num_vertices(), 3);
  EXPECT_THROW(render_mesh(sphere, s), UsageError);
  s.color_source = ColorSource::vertex_colors;
  EXPECT_NO_THROW(render_mesh(sphere, s));
  // Labels: one per dot, and a font to draw them.
  DotSet d;
  d.points = {sphere.vertex(0), sphere.vertex(1)};
  d.labels = {"1"};
  s.dots = {d};
  s.font = test::dejavu();
  EXPECT_THROW(render_mesh(sphere, s), UsageError);
  d.labels = {"1", "2"};
  s.dots = {d};
  s.font.reset();
  EXPECT_THROW(render_mesh(sphere, s), UsageError);
}

TEST(Render, LandmarkLabelIsWrittenBesideItsDot) {
  const Mesh sphere = uv_sphere();
  RenderStyle s;
  s.width = s.height = 160;
  s.font = test::dejavu();
  const Index front = extreme_vertex(sphere, 2, true);
  DotSet d;
  d.points = {sphere.vertex(front)};
  d.radius = 6;
  const Image unlabelled = [&] {
    RenderStyle u = s;
    u.dots = {d};
    return render_mesh(sphere, u);
  }();
  d.labels = {"17"};
  s.dots = {d};
  const Image labelled = render_mesh(sphere, s);
  // The label's dark ink lies above and to the right of the dot's centre.
  const Vec3 p = camera_for(sphere, s).project(sphere.vertex(front));
  int ink_up_right = 0, changed_elsewhere = 0;
  for (int y = 0; y < labelled.height(); ++y) {
    for (int x = 0; x < labelled.width(); ++x) {
      if (labelled.at(x, y) == unlabelled.at(x, y)) continue;
      const bool up_right = x >= p.x() && y <= p.y();
      const Rgb c = labelled.at(x, y);
      if (up_right && c.r + c.g + c.b < 150) ++ink_up_right;
      if (!up_right) ++changed_elsewhere;
    }
  }
  EXPECT_GT(ink_up_right, 15);
  EXPECT_EQ(changed_elsewhere, 0);
}

TEST(Colormap, EndpointsAndMonotoneLuminance) {
  const Color lo = viridis(0), hi = viridis(1);
  EXPECT_NEAR(lo[0], 0.267004, 1e-6);
  EXPECT_NEAR(lo[1], 0.004874, 1e-6);
  EXPECT_NEAR(lo[2], 0.329415, 1e-6);
  EXPECT_NEAR(hi[0], 0.993248, 1e-6);
  EXPECT_NEAR(hi[1], 0.906157, 1e-6);
  EXPECT_NEAR(hi[2], 0.143936, 1e-6);
  EXPECT_EQ(viridis(-3), lo);
  EXPECT_EQ(viridis(7), hi);
  Scalar prev = -1;
  auto linear = [](Scalar c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  Scalar prev_linear = -1;
  for (int i = 0; i <= 255; ++i) {
    const Color c = viridis(i / 255.0);
    const Scalar l = luminance(c);
    EXPECT_GT(l, prev) << "at " << i;
    prev = l;
    const Scalar ll = luminance(Color(linear(c[0]), linear(c[1]), linear(c[2])));
    EXPECT_GT(ll, prev_linear) << "at " << i;
    prev_linear = ll;
  }
  EXPECT_EQ(colormap_value(5, 0, 10), viridis(0.5));
  EXPECT_NE(label_color(0), label_color(1));
}

TEST(Camera, FitKeepsTheWholeBoxInFrame) {
  const Mesh cow = read_mesh(test::cgal_mesh("cow.off"));
  const Vec3 lo = cow.bbox_min(), hi = cow.bbox_max();
  for (const View v : {View::front, View::side, View::top, View::three_quarter}) {
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{100, 100}, {320, 90}, {60, 400}}) {
      const Camera c = fit_camera(cow, v, w, h);
      EXPECT_NEAR(c.forward.norm(), 1, 1e-12);
      EXPECT_NEAR(c.forward.dot(c.up), 0, 1e-12);
      EXPECT_NEAR(c.forward.dot(c.right), 0, 1e-12);
      bool touches_wide_side = false;
      for (int k = 0; k < 8; ++k) {
        const Vec3 corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                          (k & 4) ? hi.z() : lo.z());
        const Vec3 p = c.project(corner);
        EXPECT_GE(p.x(), 0) << to_string(v);
        EXPECT_LE(p.x(), w) << to_string(v);
        EXPECT_GE(p.y(), 0) << to_string(v);
        EXPECT_LE(p.y(), h) << to_string(v);
        EXPECT_GT(p.z(), 0) << "corner behind the ray origins";
        touches_wide_side |= p.x() < 0.1 * w || p.y() < 0.1 * h;
      }
      EXPECT_TRUE(touches_wide_side) << "fitted, not just inside";
      // A ray through a projected point passes through it.
      const Vec3 q = cow.vertex(17);
      const Vec3 pq = c.project(q);
      const Ray r = c.ray(pq.x(), pq.y());
      EXPECT_LT((r.origin + pq.z() * r.direction - q).norm(), 1e-9);
    }
  }
  // The rendered cow leaves a background frame on all sides.
  RenderStyle s;
  s.width = 200;
  s.height = 150;
  s.view = View::three_quarter;
  const Image im = render_mesh(cow, s);
  for (int x = 0; x < im.width(); ++x) {
    EXPECT_EQ(im.at(x, 0), s.background);
    EXPECT_EQ(im.at(x, im.height() - 1), s.background);
  }
  for (int y = 0; y < im.height(); ++y) {
    EXPECT_EQ(im.at(0, y), s.background);
    EXPECT_EQ(im.at(im.width() - 1, y), s.background);
  }
  EXPECT_EQ(parse_view("three-quarter"), View::three_quarter);
  EXPECT_THROW(parse_view("diagonal"), UsageError);
}

TEST(Compose, PanelsTitlesAndLegend) {
  ComposeOptions o;
  o.font = test::dejavu();
  const Image row =
      compose_row({{Image(30, 20, {1, 2, 3}), "a"}, {Image(50, 40, {4, 5, 6}), "b"}}, o);
  EXPECT_EQ(row.width(), o.gap + 30 + o.gap + 50 + o.gap);
  EXPECT_EQ(row.height(), o.gap + o.font->line_height(o.title_px) + o.gap / 2 + 40 + o.gap);
  // Titles need a font; untitled panels do not.
  ComposeOptions none = o;
  none.font.reset();
  EXPECT_THROW(compose_row({{Image(30, 20), "a"}}, none), UsageError);
  EXPECT_EQ(compose_row({{Image(30, 20), ""}}, none).height(), 20 + 2 * o.gap);

  ColorScale scale;
  scale.lo = 0;
  scale.hi = 0.05;
  const Image legend = legend_bar(200, 12, scale, {"error", false, ""}, o);
  EXPECT_GE(legend.width(), 200);
  // The bar runs from viridis(0) on the left to viridis(1) on the right.
  const int bx = (legend.width() - 200) / 2;
  EXPECT_EQ(legend.at(bx, o.gap + 5), to_rgb(viridis(0)));
  EXPECT_EQ(legend.at(bx + 199, o.gap + 5), to_rgb(viridis(1)));
  // Clipped: an arrow in the top colour after the bar and a note above it.
  const Image clipped = legend_bar(200, 12, scale, {"error", true, "95th percentile"}, o);
  const int line = o.font->line_height(o.label_px);
  const int cx = (clipped.width() - 200 - 12) / 2;
  EXPECT_EQ(clipped.at(cx + 200 + 3, o.gap + line + 6), to_rgb(viridis(1)));
  int note_ink = 0;
  for (int y = 0; y < o.gap + line; ++y) {
    for (int x = 0; x < clipped.width(); ++x) note_ink += clipped.at(x, y) != o.background;
  }
  EXPECT_GT(note_ink, 30);
  EXPECT_THROW(legend_bar(200, 12, scale, {}, none), UsageError);
}

TEST(Figures, Figure62AndFriends) {
  const Mesh a = uv_sphere(12, 24);
  Points squashed = a.vertices();
  squashed.col(1) *= 0.6;
  const Mesh b = uv_sphere(10, 20, 1.5, Vec3(3, 0, 0));
  // Stand-ins for M1' and M2': the spheres moved onto each other's place.
  Points a_on_b = a.vertices() * 1.5;
  a_on_b.col(0).array() += 3;
  const Mesh a_as_b = a.with_vertices(a_on_b);
  Points b_on_a = (b.vertices().rowwise() - Eigen::RowVector3d(3, 0, 0)) / 1.5;
  const Mesh b_as_a = b.with_vertices(b_on_a);
  const Vector e1 = approximation_errors(a_as_b, b), e2 = approximation_errors(b_as_a, a);
  EXPECT_LT(e1.maxCoeff(), 0.05);
  EXPECT_GE(e1.minCoeff(), 0);

  FigureOptions fo;
  fo.panel_width = 120;
  fo.panel_height = 100;
  fo.layout.font = test::dejavu();
  FigureConstraints c;
  c.landmarks1 = {0, 5, 9};
  c.landmarks2 = {1, 6, 12};
  c.enrichment1 = {20, 30};
  c.enrichment2 = {25};
  const Image fig = figure_6_2(a, a_as_b, b, b_as_a, e1, e2, c, fo);
  EXPECT_GE(fig.width(), 4 * 120 + 5 * fo.layout.gap);  // the key and legend may be wider
  EXPECT_GT(fig.height(), 100);
  const std::vector<unsigned char> png = figure_6_2_png(a, a_as_b, b, b_as_a, c, fo);
  EXPECT_TRUE(decode(png) == fig);
  FigureConstraints bad = c;
  bad.enrichment1 = {a.num_vertices()};
  EXPECT_THROW(figure_6_2(a, a_as_b, b, b_as_a, e1, e2, bad, fo), UsageError);
  EXPECT_THROW(figure_6_2(a, b_as_a, b, a_as_b, e1, e2, {}, fo), UsageError);
  FigureOptions no_font = fo;
  no_font.layout.font.reset();
  EXPECT_THROW(figure_6_2(a, a_as_b, b, b_as_a, e1, e2, c, no_font), UsageError);

  const Image strip = morph_strip({a, a.with_vertices(squashed)}, fo);
  EXPECT_EQ(strip.width(), 2 * 120 + 3 * fo.layout.gap);

  std::vector<Index> cell(a.num_faces());
  for (Index f = 0; f < a.num_faces(); ++f) cell[f] = f % 5;
  const Image vor = voronoi_picture(a, cell, {0, 3}, fo);
  EXPECT_EQ(vor.width(), 120);
  EXPECT_THROW(voronoi_picture(a, {1, 2}, {}, fo), UsageError);

  const Vector f = a.vertices().col(0), g = b.vertices().col(1);
  const Image tr = transfer_picture(a, f, b, g, fo);
  // A negative field keeps its own top (not 0): its maximum, -1 on the half
  // x >= 0, gets the top colour.
  const Vector neg = f.cwiseMin(0) - Vector::Ones(f.size());
  FieldPanel only;
  only.mesh = &a;
  only.scalar = neg;
  FigureOptions flat = fo;
  flat.trim_height = false;
  const Image tn = transfer_picture(std::vector<FieldPanel>{only}, flat);
  int top_colour = 0;
  for (int y = 0; y < 100 + 2 * fo.layout.gap; ++y) {
    for (int x = 0; x < tn.width(); ++x) top_colour += tn.at(x, y).r > 200 && tn.at(x, y).b < 80;
  }
  EXPECT_GT(top_colour, 0) << "no panel pixel in the top (yellow) colour";
  EXPECT_EQ(tr.width(), 2 * 120 + 3 * fo.layout.gap);
}

}  // namespace
}  // namespace lsmap
