#include "lsmap/render/render.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

namespace {

constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

void check_rows(Index rows, Index expected, const char* what, const char* per) {
  if (rows != expected) {
    throw UsageError(std::string("render_mesh: ") + what + " has " + std::to_string(rows) +
                     " rows; expected one per " + per + " (" + std::to_string(expected) + ")");
  }
}

// Face normals (cross products, length = twice the area) and, for smooth
// shading, their per-vertex sums.
void normals(const Mesh& mesh, Points& face_normals, Points& vertex_normals, bool smooth) {
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  face_normals.resize(F.rows(), 3);
  for (Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    face_normals.row(f) = (b - a).cross(c - a).transpose();
  }
  if (!smooth) return;
  vertex_normals = Points::Zero(V.rows(), 3);
  for (Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) vertex_normals.row(F(f, k)) += face_normals.row(f);
  }
}

// A label with a one-pixel light halo, so that it reads on any surface colour.
void draw_label(Image& image, const Font& font, int x, int y, const std::string& text, int px) {
  const Rgb halo{255, 255, 255}, ink{15, 15, 15};
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx != 0 || dy != 0) font.draw(image, x + dx, y + dy, text, halo, px);
    }
  }
  font.draw(image, x, y, text, ink, px);
}

// The dots of `style` over the rendered image (depth: the surface's ray
// parameter per pixel). Far dots first so that nearer ones overlap them;
// labels last, over every dot.
void draw_dots(const Mesh& mesh, const SurfaceIndex& index, const Camera& cam,
               const std::vector<Scalar>& depth, const RenderStyle& style, Image& image) {
  const int W = cam.width, H = cam.height;
  const Scalar diag = mesh.bbox_diagonal();
  const Scalar center_tol = std::max(1e-4 * diag, 0.5 * cam.pixel_size());
  struct Label {
    int x, y;
    const std::string* text;
  };
  std::vector<Label> labels;
  for (const DotSet& set : style.dots) {
    const Scalar radius = set.radius > 0 ? set.radius : std::max(2.5, std::min(W, H) / 130.0);
    const Scalar disc_tol = 2 * radius * cam.pixel_size() + center_tol;
    std::vector<Vec3> projected(set.points.size());
    for (size_t i = 0; i < set.points.size(); ++i) projected[i] = cam.project(set.points[i]);
    std::vector<size_t> order(set.points.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return projected[a].z() > projected[b].z(); });
    const Rgb fill = to_rgb(set.color);
    const Rgb rim = to_rgb(0.45 * set.color);
    const Scalar rim_width = radius >= 2.5 ? 1.25 : 0;
    for (const size_t i : order) {
      const Vec3& p = projected[i];
      if (!p.allFinite()) continue;
      // The dot's centre must be the first thing its ray meets.
      const Ray ray = cam.ray(p.x(), p.y());
      const RayHit hit = index.intersect(ray.origin, ray.direction, 0, kInf);
      if (hit.hit() && hit.t < p.z() - center_tol) continue;
      const int x0 = static_cast<int>(std::floor(p.x() - radius));
      const int x1 = static_cast<int>(std::ceil(p.x() + radius));
      const int y0 = static_cast<int>(std::floor(p.y() - radius));
      const int y1 = static_cast<int>(std::ceil(p.y() + radius));
      for (int y = std::max(y0, 0); y <= std::min(y1, H - 1); ++y) {
        for (int x = std::max(x0, 0); x <= std::min(x1, W - 1); ++x) {
          const Scalar d = std::hypot(x + 0.5 - p.x(), y + 0.5 - p.y());
          if (d > radius) continue;
          // Per pixel: not behind another part of the surface.
          if (depth[static_cast<size_t>(y) * W + x] < p.z() - disc_tol) continue;
          image.set(x, y, d > radius - rim_width ? rim : fill);
        }
      }
      if (!set.labels.empty()) {
        // Above right of the dot; left of it or below it where that leaves the image.
        const int w = style.font->text_width(set.labels[i], style.label_px);
        const int h = style.font->line_height(style.label_px);
        int lx = static_cast<int>(std::lround(p.x() + 0.8 * radius));
        int ly = static_cast<int>(std::lround(p.y() - 0.8 * radius)) - h;
        if (lx + w > W) lx = static_cast<int>(std::lround(p.x() - 0.8 * radius)) - w;
        if (ly < 0) ly = static_cast<int>(std::lround(p.y() + 0.8 * radius));
        labels.push_back({lx, ly, &set.labels[i]});
      }
    }
  }
  for (const Label& l : labels) draw_label(image, *style.font, l.x, l.y, *l.text, style.label_px);
}

}  // namespace

ColorScale scalar_scale(const RenderStyle& style) {
  if (style.scale) return *style.scale;
  Scalar lo = kInf, hi = -kInf;
  for (Index i = 0; i < style.scalar.size(); ++i) {
    const Scalar v = style.scalar[i];
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  ColorScale s;
  if (lo <= hi) {
    s.lo = lo;
    s.hi = hi;
  }
  return s;
}

Camera camera_for(const Mesh& mesh, const RenderStyle& style) {
  if (style.camera) return *style.camera;
  return fit_camera(mesh, style.view, style.width, style.height);
}

Image render_mesh(const Mesh& mesh, const RenderStyle& style) {
  const Camera cam = camera_for(mesh, style);
  if (cam.width <= 0 || cam.height <= 0) {
    throw UsageError("render_mesh: image size " + std::to_string(cam.width) + "x" +
                     std::to_string(cam.height) + ": expected positive sizes");
  }
  switch (style.color_source) {
    case ColorSource::uniform:
      break;
    case ColorSource::vertex_colors:
      check_rows(static_cast<Index>(style.colors.rows()), mesh.num_vertices(), "colors", "vertex");
      break;
    case ColorSource::face_colors:
      check_rows(static_cast<Index>(style.colors.rows()), mesh.num_faces(), "colors", "face");
      break;
    case ColorSource::scalar:
      check_rows(static_cast<Index>(style.scalar.size()), mesh.num_vertices(), "scalar", "vertex");
      break;
  }
  for (const DotSet& d : style.dots) {
    if (d.labels.empty()) continue;
    if (d.labels.size() != d.points.size()) {
      throw UsageError("render_mesh: a dot set has " + std::to_string(d.labels.size()) +
                       " labels; expected one per point (" + std::to_string(d.points.size()) +
                       ") or none");
    }
    if (!style.font) throw UsageError("render_mesh: dot labels need RenderStyle::font");
  }

  Image image(cam.width, cam.height, style.background);
  const int W = cam.width, H = cam.height;
  std::vector<Scalar> depth(static_cast<size_t>(W) * H, kInf);
  if (mesh.num_faces() == 0) return image;

  const SurfaceIndex index(mesh);
  Points face_normals, vertex_normals;
  normals(mesh, face_normals, vertex_normals, style.smooth);
  const ColorScale scale = scalar_scale(style);
  const auto& F = mesh.faces();
  // A headlight: it moves with the camera, slightly above and left of the view
  // direction so that shapes read better than under light exactly along it.
  const Vec3 light = (-cam.forward + 0.35 * cam.up - 0.2 * cam.right).normalized();
  const Scalar ambient = std::clamp(style.ambient, Scalar(0), Scalar(1));

  tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      for (int x = 0; x < W; ++x) {
        const Ray ray = cam.ray(x + 0.5, y + 0.5);
        const RayHit hit = index.intersect(ray.origin, ray.direction, 0, kInf);
        if (!hit.hit()) continue;
        const Index f = hit.face;
        const Vec3& w = hit.weights;
        Vec3 n = face_normals.row(f).transpose();
        if (style.smooth) {
          const Vec3 s = w[0] * vertex_normals.row(F(f, 0)).transpose() +
                         w[1] * vertex_normals.row(F(f, 1)).transpose() +
                         w[2] * vertex_normals.row(F(f, 2)).transpose();
          // Where interpolated normals turn away from the face (creases, flips),
          // the face's own normal is the better guess.
          if (s.norm() > 0 && s.dot(n) > 0) n = s;
        }
        const Scalar len = n.norm();
        n = len > 0 ? Vec3(n / len) : Vec3(-cam.forward);
        if (n.dot(cam.forward) > 0) n = -n;  // two-sided: face the camera
        const Scalar diffuse = std::max(Scalar(0), n.dot(light));
        const Scalar shade = ambient + (1 - ambient) * diffuse;

        Color albedo = style.base_color;
        switch (style.color_source) {
          case ColorSource::uniform:
            break;
          case ColorSource::vertex_colors:
            albedo = w[0] * style.colors.row(F(f, 0)).transpose() +
                     w[1] * style.colors.row(F(f, 1)).transpose() +
                     w[2] * style.colors.row(F(f, 2)).transpose();
            break;
          case ColorSource::face_colors:
            albedo = style.colors.row(f).transpose();
            break;
          case ColorSource::scalar: {
            const Scalar v = w[0] * style.scalar[F(f, 0)] + w[1] * style.scalar[F(f, 1)] +
                             w[2] * style.scalar[F(f, 2)];
            albedo = scale.color(v);
            break;
          }
        }
        image.set(x, y, to_rgb(shade * albedo));
        depth[static_cast<size_t>(y) * W + x] = hit.t;
      }
    }
  });

  if (style.dots.empty()) return image;
  draw_dots(mesh, index, cam, depth, style, image);
  return image;
}

}  // namespace lsmap
