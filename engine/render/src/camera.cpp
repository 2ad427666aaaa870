#include "lsmap/render/camera.h"

#include <algorithm>
#include <cmath>

#include "lsmap/core/error.h"

namespace lsmap {

View parse_view(const std::string& name) {
  if (name == "front") return View::front;
  if (name == "side") return View::side;
  if (name == "top") return View::top;
  if (name == "three-quarter" || name == "three_quarter") return View::three_quarter;
  throw UsageError("view '" + name + "': expected front, side, top or three-quarter");
}

std::string to_string(View view) {
  switch (view) {
    case View::front:
      return "front";
    case View::side:
      return "side";
    case View::top:
      return "top";
    case View::three_quarter:
      return "three-quarter";
  }
  return "front";
}

Ray Camera::ray(Scalar x, Scalar y) const {
  const Scalar u = (2 * x / width - 1) * half_width;
  const Scalar v = (1 - 2 * y / height) * half_height;
  return {center - distance * forward + u * right + v * up, forward};
}

Vec3 Camera::project(const Vec3& p) const {
  const Vec3 d = p - center;
  const Scalar x = (d.dot(right) / half_width + 1) * width / 2;
  const Scalar y = (1 - d.dot(up) / half_height) * height / 2;
  return {x, y, d.dot(forward) + distance};
}

namespace {

// Unit view direction and an up hint for each view.
void view_axes(View view, Vec3& forward, Vec3& up_hint) {
  up_hint = Vec3::UnitY();
  switch (view) {
    case View::front:
      forward = -Vec3::UnitZ();
      break;
    case View::side:
      forward = -Vec3::UnitX();
      break;
    case View::top:
      forward = -Vec3::UnitY();
      up_hint = -Vec3::UnitZ();
      break;
    case View::three_quarter: {
      const Scalar pi = std::acos(Scalar(-1));
      const Scalar az = 35 * pi / 180, el = 25 * pi / 180;
      // From the camera towards the scene: the camera sits at +x +y +z.
      forward = -Vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
      break;
    }
  }
}

}  // namespace

Camera fit_camera(const Vec3& lo, const Vec3& hi, View view, int width, int height, Scalar margin) {
  if (width <= 0 || height <= 0) {
    throw UsageError("camera image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected positive sizes");
  }
  Camera c;
  c.width = width;
  c.height = height;
  Vec3 up_hint;
  view_axes(view, c.forward, up_hint);
  c.right = c.forward.cross(up_hint).normalized();
  c.up = c.right.cross(c.forward).normalized();

  const bool valid = lo.allFinite() && hi.allFinite() && (hi - lo).minCoeff() >= 0;
  c.center = valid ? Vec3(0.5 * (lo + hi)) : Vec3::Zero();
  Scalar umax = 0, vmax = 0;
  if (valid) {
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                        (k & 4) ? hi.z() : lo.z());
      umax = std::max(umax, std::abs((corner - c.center).dot(c.right)));
      vmax = std::max(vmax, std::abs((corner - c.center).dot(c.up)));
    }
  }
  const Scalar aspect = static_cast<Scalar>(width) / height;
  Scalar hh = std::max(vmax, umax / aspect);
  if (!(hh > 0)) hh = 1;
  hh *= 1 + std::max(margin, Scalar(0));
  c.half_height = hh;
  c.half_width = hh * aspect;
  const Scalar diag = valid ? (hi - lo).norm() : 0;
  c.distance = diag > 0 ? diag : 1;
  return c;
}

Camera fit_camera(const Mesh& mesh, View view, int width, int height, Scalar margin) {
  if (mesh.num_vertices() == 0)
    return fit_camera(Vec3::Zero(), Vec3::Zero(), view, width, height, margin);
  return fit_camera(mesh.bbox_min(), mesh.bbox_max(), view, width, height, margin);
}

}  // namespace lsmap
