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

struct Box {
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  void add(const Mesh& m) {
    if (m.num_vertices() == 0) return;
    lo = lo.cwiseMin(m.bbox_min());
    hi = hi.cwiseMax(m.bbox_max());
  }
};

Camera camera_for_meshes(std::initializer_list<const Mesh*> meshes, const FigureOptions& o) {
  Box box;
  for (const Mesh* m : meshes) box.add(*m);
  return fit_camera(box.lo, box.hi, o.view, o.panel_width, o.panel_height);
}

RenderStyle base_style(const Camera& camera, const FigureOptions& o) {
  RenderStyle s;
  s.width = camera.width;
  s.height = camera.height;
  s.camera = camera;
  s.view = o.view;
  s.smooth = o.smooth;
  s.background = o.layout.background;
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

void check_size(Index got, Index expected, const std::string& what) {
  if (got != expected) {
    throw UsageError(what + " has " + std::to_string(got) + " entries; expected " +
                     std::to_string(expected));
  }
}

Scalar finite_max(const Vector& v, Scalar start) {
  Scalar m = start;
  for (Index i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) m = std::max(m, v[i]);
  }
  return m;
}

int legend_width(int figure_width) { return std::clamp(figure_width / 2, 120, 640); }

}  // namespace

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
                 const Vector& error1, const Vector& error2, const std::vector<Index>& constrained1,
                 const std::vector<Index>& constrained2, const FigureOptions& options) {
  check_size(m1_as_m2.num_vertices(), m1.num_vertices(), "figure_6_2: M1' (vertices)");
  check_size(m2_as_m1.num_vertices(), m2.num_vertices(), "figure_6_2: M2' (vertices)");
  check_size(static_cast<Index>(error1.size()), m1_as_m2.num_vertices(), "figure_6_2: error1");
  check_size(static_cast<Index>(error2.size()), m2_as_m1.num_vertices(), "figure_6_2: error2");

  // M2' looks like M1 and M1' like M2: each pair shares a camera.
  const Camera cam1 = camera_for_meshes({&m1, &m2_as_m1}, options);
  const Camera cam2 = camera_for_meshes({&m2, &m1_as_m2}, options);
  Scalar hi = options.range_max > 0 ? options.range_max : finite_max(error2, finite_max(error1, 0));
  if (!(hi > 0)) hi = 1e-6;

  RenderStyle in1 = base_style(cam1, options);
  in1.dots = dot_positions(m1, constrained1, "figure_6_2: constrained1");
  RenderStyle in2 = base_style(cam2, options);
  in2.dots = dot_positions(m2, constrained2, "figure_6_2: constrained2");
  RenderStyle ap2 = base_style(cam1, options);
  ap2.color_source = ColorSource::scalar;
  ap2.scalar = error2;
  ap2.scalar_min = 0;
  ap2.scalar_max = hi;
  RenderStyle ap1 = ap2;
  ap1.camera = cam2;
  ap1.width = cam2.width;
  ap1.height = cam2.height;
  ap1.scalar = error1;

  const Image row = compose_row({{render_mesh(m1, in1), "M1"},
                                 {render_mesh(m2_as_m1, ap2), "M2'"},
                                 {render_mesh(m1_as_m2, ap1), "M1'"},
                                 {render_mesh(m2, in2), "M2"}},
                                options.layout);
  const Image legend = legend_bar(legend_width(row.width()), 16, 0, hi,
                                  "approximation error / bbox diagonal", options.layout);
  return compose_column({row, legend}, options.layout);
}

std::vector<unsigned char> figure_6_2_png(const Mesh& m1, const Mesh& m1_as_m2, const Mesh& m2,
                                          const Mesh& m2_as_m1,
                                          const std::vector<Index>& constrained1,
                                          const std::vector<Index>& constrained2,
                                          const FigureOptions& options) {
  const Vector e1 = approximation_errors(m1_as_m2, m2);
  const Vector e2 = approximation_errors(m2_as_m1, m1);
  return encode_png(
      figure_6_2(m1, m1_as_m2, m2, m2_as_m1, e1, e2, constrained1, constrained2, options));
}

Image morph_strip(const std::vector<Mesh>& frames, const FigureOptions& options,
                  const std::vector<std::string>& titles) {
  if (frames.empty()) throw UsageError("morph_strip: no frames");
  if (!titles.empty()) {
    check_size(static_cast<Index>(titles.size()), static_cast<Index>(frames.size()),
               "morph_strip: titles");
  }
  Box box;
  for (const Mesh& m : frames) box.add(m);
  const Camera cam =
      fit_camera(box.lo, box.hi, options.view, options.panel_width, options.panel_height);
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
  RenderStyle style = base_style(camera_for_meshes({&mesh}, options), options);
  style.color_source = ColorSource::face_colors;
  style.colors.resize(mesh.num_faces(), 3);
  for (Index f = 0; f < mesh.num_faces(); ++f)
    style.colors.row(f) = label_color(face_cell[f]).transpose();
  style.dots = dot_positions(mesh, sites, "voronoi_picture: sites");
  return render_mesh(mesh, style);
}

Image transfer_picture(const std::vector<FieldPanel>& panels, const FigureOptions& options) {
  if (panels.empty()) throw UsageError("transfer_picture: no panels");
  Scalar lo = kInf, hi = -kInf;
  for (size_t k = 0; k < panels.size(); ++k) {
    const FieldPanel& p = panels[k];
    const std::string what = "transfer_picture: panel " + std::to_string(k);
    if (p.mesh == nullptr) throw UsageError(what + ": no mesh");
    if (p.scalar.size() > 0) {
      check_size(static_cast<Index>(p.scalar.size()), p.mesh->num_vertices(), what + " scalar");
      for (Index i = 0; i < p.scalar.size(); ++i) {
        if (!std::isfinite(p.scalar[i])) continue;
        lo = std::min(lo, p.scalar[i]);
        hi = std::max(hi, p.scalar[i]);
      }
    } else if (p.colors.rows() > 0) {
      check_size(static_cast<Index>(p.colors.rows()), p.mesh->num_vertices(), what + " colors");
    }
  }
  const bool any_scalar = lo <= hi;
  if (options.range_max > 0) hi = options.range_max;
  if (any_scalar && !(hi > lo)) hi = lo + 1;

  std::vector<Panel> out;
  for (const FieldPanel& p : panels) {
    RenderStyle s = base_style(camera_for_meshes({p.mesh}, options), options);
    if (p.scalar.size() > 0) {
      s.color_source = ColorSource::scalar;
      s.scalar = p.scalar;
      s.scalar_min = lo;
      s.scalar_max = hi;
    } else if (p.colors.rows() > 0) {
      s.color_source = ColorSource::vertex_colors;
      s.colors = p.colors;
    }
    out.push_back({render_mesh(*p.mesh, s), p.title});
  }
  Image row = compose_row(out, options.layout);
  if (!any_scalar) return row;
  return compose_column(
      {row, legend_bar(legend_width(row.width()), 16, lo, hi, "", options.layout)}, options.layout);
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
