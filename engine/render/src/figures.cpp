#include "lsmap/render/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/render/png.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

namespace {

constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

const Color kLandmarkColor{0.93, 0.30, 0.10};    // orange-red: the user's landmarks
const Color kEnrichmentColor{0.15, 0.35, 0.85};  // blue: the pairs the enrichment added

// One camera for `sets`; with o.trim_height, the panel loses the rows the
// content leaves empty (a wide animal in a square panel), down to a third.
Camera camera_for_sets(const std::vector<const Points*>& sets, const Frame& frame,
                       const FigureOptions& o) {
  const Camera cam = fit_camera(sets, o.view, frame, o.panel_width, o.panel_height);
  if (!o.trim_height) return cam;
  Scalar lo = kInf, hi = -kInf;
  for (const Points* p : sets) {
    for (Index i = 0; i < p->rows(); ++i) {
      const Scalar v = (p->row(i).transpose() - cam.center).dot(cam.up);
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(hi > lo)) return cam;
  const Scalar needed = (hi - lo) / cam.pixel_size() * 1.08;  // the fit's margin and a little
  const int h = std::clamp(static_cast<int>(std::ceil(needed)), std::max(1, o.panel_height / 3),
                           o.panel_height);
  if (h >= o.panel_height) return cam;
  return fit_camera(sets, o.view, frame, o.panel_width, h);
}

Camera camera_for_mesh(const Mesh& mesh, const FigureOptions& o) {
  return camera_for_sets({&mesh.vertices()}, pca_frame(mesh.vertices(), o.up), o);
}

RenderStyle base_style(const Camera& camera, const FigureOptions& o) {
  RenderStyle s;
  s.width = camera.width;
  s.height = camera.height;
  s.camera = camera;
  s.view = o.view;
  s.smooth = o.smooth;
  s.background = o.layout.background;
  s.font = o.layout.font;
  s.label_px = std::max(12, std::min(o.panel_width, o.panel_height) / 28);
  return s;
}

std::vector<Vec3> dot_positions(const Mesh& mesh, const std::vector<Index>& vertices,
                                const char* what) {
  std::vector<Vec3> dots;
  dots.reserve(vertices.size());
  for (const Index v : vertices) {
    if (v < 0 || v >= mesh.num_vertices()) {
      throw UsageError(std::string(what) + ": vertex " + std::to_string(v) +
                       " out of range; expected 0 to " + std::to_string(mesh.num_vertices() - 1));
    }
    dots.push_back(mesh.vertex(v));
  }
  return dots;
}

// Landmarks (large, numbered) over enrichment constraints (small).
std::vector<DotSet> constraint_dots(const Mesh& mesh, const std::vector<Index>& landmarks,
                                    const std::vector<Index>& enrichment, const Camera& cam,
                                    const char* what) {
  const Scalar side = std::min(cam.width, cam.height);
  DotSet small;
  small.points = dot_positions(mesh, enrichment, what);
  small.color = kEnrichmentColor;
  small.radius = std::max(1.5, side / 260);
  DotSet large;
  large.points = dot_positions(mesh, landmarks, what);
  large.color = kLandmarkColor;
  large.radius = std::max(4.0, side / 70);
  for (size_t k = 0; k < landmarks.size(); ++k) large.labels.push_back(std::to_string(k + 1));
  return {small, large};
}

void check_size(Index got, Index expected, const std::string& what) {
  if (got != expected) {
    throw UsageError(what + " has " + std::to_string(got) + " entries; expected " +
                     std::to_string(expected));
  }
}

Scalar finite_max(const std::vector<Scalar>& v) {
  Scalar m = -kInf;
  for (const Scalar x : v) {
    if (std::isfinite(x)) m = std::max(m, x);
  }
  return m;
}

int legend_width(int figure_width) { return std::clamp(figure_width / 2, 120, 640); }

Points moved(const Points& p, const Eigen::Affine3d& a) {
  Points out = p * a.linear().transpose();
  out.rowwise() += a.translation().transpose();
  return out;
}

// A row explaining the dots: a large orange dot, "landmarks (n, numbered)",
// a small blue dot, "enrichment constraints (m)".
Image dot_key(size_t landmarks, size_t enrichment, const ComposeOptions& o) {
  const Font& font = require_font(o, "figure_6_2");
  const int px = std::max(o.label_px, 6);
  const std::string a = std::to_string(landmarks) + " landmarks (numbered in input order)";
  const std::string b = std::to_string(enrichment) + " enrichment constraints";
  const int line = font.line_height(px), r_big = line / 3, r_small = std::max(2, line / 8);
  const int w = o.gap + 2 * r_big + 6 + font.text_width(a, px) + 3 * o.gap + 2 * r_big + 6 +
                font.text_width(b, px) + o.gap;
  Image out(w, line + o.gap, o.background);
  auto disc = [&](int cx, int cy, int r, const Color& c) {
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) {
        if (x * x + y * y <= r * r) out.set(cx + x, cy + y, to_rgb(c));
      }
    }
  };
  int x = o.gap;
  const int cy = line / 2;
  disc(x + r_big, cy, r_big, kLandmarkColor);
  x += 2 * r_big + 6;
  font.draw(out, x, 0, a, o.text, px);
  x += font.text_width(a, px) + 3 * o.gap;
  disc(x + r_big, cy, r_small, kEnrichmentColor);
  x += 2 * r_big + 6;
  font.draw(out, x, 0, b, o.text, px);
  return out;
}

}  // namespace

ColorScale figure_scale(const std::vector<Scalar>& values, const FigureOptions& options) {
  if (options.range_max > 0) {
    ColorScale s = make_color_scale(values, 100, options.log_scale, true);
    s.hi = options.range_max;
    if (!(s.lo < s.hi)) s.lo = options.log_scale ? s.hi / 1000 : 0;
    return s;
  }
  return make_color_scale(values, options.clip_percentile, options.log_scale, true);
}

Vector approximation_errors(const Mesh& mapped, const Mesh& target) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "has no faces; approximation errors need a surface");
  }
  const Scalar diag = target.bbox_diagonal();
  if (!(diag > 0)) {
    throw_input_error(target.source(), "", "has a zero bounding-box diagonal");
  }
  const SurfaceIndex index(target);
  const std::vector<SurfacePoint> hits = index.closest_points(mapped.vertices());
  Vector e(mapped.num_vertices());
  for (Index i = 0; i < mapped.num_vertices(); ++i) {
    e[i] = hits[i].found() ? hits[i].distance / diag : std::numeric_limits<Scalar>::quiet_NaN();
  }
  return e;
}

Image figure_6_2(const Mesh& m1, const Mesh& m1_as_m2, const Mesh& m2, const Mesh& m2_as_m1,
                 const Vector& error1, const Vector& error2, const FigureConstraints& constraints,
                 const FigureOptions& options) {
  check_size(m1_as_m2.num_vertices(), m1.num_vertices(), "figure_6_2: M1' (vertices)");
  check_size(m2_as_m1.num_vertices(), m2.num_vertices(), "figure_6_2: M2' (vertices)");
  check_size(static_cast<Index>(error1.size()), m1_as_m2.num_vertices(), "figure_6_2: error1");
  check_size(static_cast<Index>(error2.size()), m2_as_m1.num_vertices(), "figure_6_2: error2");
  require_font(options.layout, "figure_6_2");

  // M1 and M2' (M1's shape) in M2's frame; one camera for all four panels.
  const Eigen::Affine3d align = options.m1_to_m2.value_or(Eigen::Affine3d::Identity());
  const Mesh a1 = m1.with_vertices(moved(m1.vertices(), align));
  const Mesh a2 = m2_as_m1.with_vertices(moved(m2_as_m1.vertices(), align));
  const Frame frame = pca_frame(m2.vertices(), options.up);
  const Camera cam = camera_for_sets(
      {&a1.vertices(), &a2.vertices(), &m1_as_m2.vertices(), &m2.vertices()}, frame, options);

  std::vector<Scalar> values(error1.data(), error1.data() + error1.size());
  values.insert(values.end(), error2.data(), error2.data() + error2.size());
  const ColorScale scale = figure_scale(values, options);
  const Scalar max_error = finite_max(values);

  RenderStyle in1 = base_style(cam, options);
  in1.dots = constraint_dots(a1, constraints.landmarks1, constraints.enrichment1, cam,
                             "figure_6_2: constraints on M1");
  RenderStyle in2 = base_style(cam, options);
  in2.dots = constraint_dots(m2, constraints.landmarks2, constraints.enrichment2, cam,
                             "figure_6_2: constraints on M2");
  RenderStyle ap2 = base_style(cam, options);
  ap2.color_source = ColorSource::scalar;
  ap2.scalar = error2;
  ap2.scale = scale;
  RenderStyle ap1 = ap2;
  ap1.scalar = error1;

  const Image row = compose_row({{render_mesh(a1, in1), "M1"},
                                 {render_mesh(a2, ap2), "M2' (M2 onto M1)"},
                                 {render_mesh(m1_as_m2, ap1), "M1' (M1 onto M2)"},
                                 {render_mesh(m2, in2), "M2"}},
                                options.layout);
  LegendOptions legend;
  legend.clipped_high = max_error > scale.hi;
  legend.caption = std::string("approximation error / bbox diagonal") +
                   (scale.log ? ", log scale" : "") + " (max " + format_value(max_error) + ")";
  if (legend.clipped_high && options.range_max <= 0) {
    legend.high_note = format_value(options.clip_percentile) + "th percentile";
  }
  const Image bar = legend_bar(legend_width(row.width()), 16, scale, legend, options.layout);
  const Image key =
      dot_key(constraints.landmarks1.size(), constraints.enrichment1.size(), options.layout);
  return compose_column({row, key, bar}, options.layout);
}

std::vector<unsigned char> figure_6_2_png(const Mesh& m1, const Mesh& m1_as_m2, const Mesh& m2,
                                          const Mesh& m2_as_m1,
                                          const FigureConstraints& constraints,
                                          const FigureOptions& options) {
  const Vector e1 = approximation_errors(m1_as_m2, m2);
  const Vector e2 = approximation_errors(m2_as_m1, m1);
  return encode_png(figure_6_2(m1, m1_as_m2, m2, m2_as_m1, e1, e2, constraints, options));
}

Image morph_strip(const std::vector<Mesh>& frames, const FigureOptions& options,
                  const std::vector<std::string>& titles) {
  if (frames.empty()) throw UsageError("morph_strip: no frames");
  if (!titles.empty()) {
    check_size(static_cast<Index>(titles.size()), static_cast<Index>(frames.size()),
               "morph_strip: titles");
  }
  std::vector<const Points*> sets;
  for (const Mesh& m : frames) sets.push_back(&m.vertices());
  const Camera cam =
      camera_for_sets(sets, pca_frame(frames.back().vertices(), options.up), options);
  const RenderStyle style = base_style(cam, options);
  std::vector<Panel> panels;
  const size_t n = frames.size();
  for (size_t k = 0; k < n; ++k) {
    std::string title = titles.empty()
                            ? "t = " + format_value(n > 1 ? static_cast<Scalar>(k) / (n - 1) : 0)
                            : titles[k];
    panels.push_back({render_mesh(frames[k], style), std::move(title)});
  }
  return compose_row(panels, options.layout);
}

Image voronoi_picture(const Mesh& mesh, const std::vector<Index>& face_cell,
                      const std::vector<Index>& sites, const FigureOptions& options) {
  check_size(static_cast<Index>(face_cell.size()), mesh.num_faces(), "voronoi_picture: face_cell");
  RenderStyle style = base_style(camera_for_mesh(mesh, options), options);
  style.color_source = ColorSource::face_colors;
  style.colors.resize(mesh.num_faces(), 3);
  for (Index f = 0; f < mesh.num_faces(); ++f)
    style.colors.row(f) = label_color(face_cell[f]).transpose();
  DotSet dots;
  dots.points = dot_positions(mesh, sites, "voronoi_picture: sites");
  style.dots = {dots};
  return render_mesh(mesh, style);
}

Image transfer_picture(const std::vector<FieldPanel>& panels, const FigureOptions& options) {
  if (panels.empty()) throw UsageError("transfer_picture: no panels");
  std::vector<Scalar> values;
  for (size_t k = 0; k < panels.size(); ++k) {
    const FieldPanel& p = panels[k];
    const std::string what = "transfer_picture: panel " + std::to_string(k);
    if (p.mesh == nullptr) throw UsageError(what + ": no mesh");
    if (p.scalar.size() > 0) {
      check_size(static_cast<Index>(p.scalar.size()), p.mesh->num_vertices(), what + " scalar");
      values.insert(values.end(), p.scalar.data(), p.scalar.data() + p.scalar.size());
    } else if (p.colors.rows() > 0) {
      check_size(static_cast<Index>(p.colors.rows()), p.mesh->num_vertices(), what + " colors");
    }
  }
  const bool any_scalar = std::isfinite(finite_max(values));
  // Fields are not errors: the full extent (no clipping), from their minimum.
  ColorScale scale = make_color_scale(values, 100, options.log_scale, false);
  if (options.range_max > 0 && options.range_max > scale.lo) scale.hi = options.range_max;

  std::vector<Panel> out;
  for (const FieldPanel& p : panels) {
    RenderStyle s = base_style(camera_for_mesh(*p.mesh, options), options);
    if (p.scalar.size() > 0) {
      s.color_source = ColorSource::scalar;
      s.scalar = p.scalar;
      s.scale = scale;
    } else if (p.colors.rows() > 0) {
      s.color_source = ColorSource::vertex_colors;
      s.colors = p.colors;
    }
    out.push_back({render_mesh(*p.mesh, s), p.title});
  }
  Image row = compose_row(out, options.layout);
  if (!any_scalar) return row;
  return compose_column({row, legend_bar(legend_width(row.width()), 16, scale, {}, options.layout)},
                        options.layout);
}

Image transfer_picture(const Mesh& m1, const Vector& f, const Mesh& m2, const Vector& g,
                       const FigureOptions& options) {
  FieldPanel a, b;
  a.mesh = &m1;
  a.scalar = f;
  a.title = "f on M1";
  b.mesh = &m2;
  b.scalar = g;
  b.title = "g on M2";
  return transfer_picture({a, b}, options);
}

}  // namespace lsmap
