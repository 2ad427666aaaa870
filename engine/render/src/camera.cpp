#include "lsmap/render/camera.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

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

void check_image_size(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw UsageError("camera image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected positive sizes");
  }
}

}  // namespace

Camera fit_camera(const Vec3& lo, const Vec3& hi, View view, int width, int height, Scalar margin) {
  check_image_size(width, height);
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

UpAxis parse_up_axis(const std::string& name) {
  if (name == "auto") return UpAxis::automatic;
  if (name == "x" || name == "+x") return UpAxis::x;
  if (name == "y" || name == "+y") return UpAxis::y;
  if (name == "z" || name == "+z") return UpAxis::z;
  if (name == "-x") return UpAxis::minus_x;
  if (name == "-y") return UpAxis::minus_y;
  if (name == "-z") return UpAxis::minus_z;
  throw UsageError("up axis '" + name + "': expected auto, x, y, z, -x, -y or -z");
}

namespace {

Vec3 up_vector(UpAxis up) {
  switch (up) {
    case UpAxis::x:
      return Vec3::UnitX();
    case UpAxis::minus_x:
      return -Vec3::UnitX();
    case UpAxis::z:
      return Vec3::UnitZ();
    case UpAxis::minus_z:
      return -Vec3::UnitZ();
    case UpAxis::minus_y:
      return -Vec3::UnitY();
    default:
      return Vec3::UnitY();
  }
}

// The world axis index (0, 1, 2) closest to direction d.
int closest_axis(const Vec3& d) {
  int k = 0;
  d.cwiseAbs().maxCoeff(&k);
  return k;
}

}  // namespace

Frame pca_frame(const Points& points, UpAxis up) {
  Frame f;
  const Index n = points.rows();
  Vec3 thin = Vec3::UnitZ();
  Vec3 middle = Vec3::UnitX();
  bool spread = false;
  if (n > 0) f.origin = points.colwise().mean().transpose();
  if (n >= 3 && points.allFinite()) {
    const Points c = points.rowwise() - f.origin.transpose();
    const Eigen::Matrix3d cov = (c.transpose() * c) / static_cast<Scalar>(n);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // 3x3: ascending eigenvalues
    if (eig.info() == Eigen::Success && eig.eigenvalues()[2] > 0) {
      thin = eig.eigenvectors().col(0);
      middle = eig.eigenvectors().col(1);
      spread = true;
    }
  }
  if (up == UpAxis::automatic) {
    // Meshes come y-up or z-up. Thinnest along z: y-up, facing z. Along y:
    // z-up, facing y. Along x (either, facing x): the one of y, z the shape
    // spreads less along, as an animal's height is less than its length.
    up = UpAxis::y;
    if (spread) {
      const int t = closest_axis(thin);
      const Points c = points.rowwise() - f.origin.transpose();
      if (t == 1 || (t == 0 && c.col(2).squaredNorm() < c.col(1).squaredNorm())) up = UpAxis::z;
    }
  }
  const Vec3 y = up_vector(up);
  if (!spread) {
    // World axes, turned so that Y is the chosen up.
    thin = std::abs(y.z()) < 0.5 ? Vec3::UnitZ() : Vec3(-Vec3::UnitY());
    middle = Vec3::UnitX();
  }
  Vec3 z = thin - thin.dot(y) * y;
  if (z.norm() < 0.3) z = middle - middle.dot(y) * y;  // the thin axis is (nearly) up
  z.normalize();
  int k = 0;
  z.cwiseAbs().maxCoeff(&k);
  if (spread && z[k] < 0) z = -z;
  f.axes.col(1) = y;
  f.axes.col(2) = z;
  f.axes.col(0) = y.cross(z);
  return f;
}

Camera fit_camera(const std::vector<const Points*>& point_sets, View view, const Frame& frame,
                  int width, int height, Scalar margin) {
  check_image_size(width, height);
  Camera c;
  c.width = width;
  c.height = height;
  Vec3 forward, up_hint;
  view_axes(view, forward, up_hint);
  c.forward = (frame.axes * forward).normalized();
  const Vec3 up_world = frame.axes * up_hint;
  c.right = c.forward.cross(up_world).normalized();
  c.up = c.right.cross(c.forward).normalized();

  constexpr Scalar inf = std::numeric_limits<Scalar>::infinity();
  Vec3 lo = Vec3::Constant(inf), hi = Vec3::Constant(-inf);  // in (right, up, -forward)
  for (const Points* set : point_sets) {
    if (set == nullptr) continue;
    for (Index i = 0; i < set->rows(); ++i) {
      const Vec3 p = set->row(i).transpose();
      if (!p.allFinite()) continue;
      const Vec3 q(p.dot(c.right), p.dot(c.up), -p.dot(c.forward));
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  if (!(lo.x() <= hi.x())) {
    c.center = frame.origin;
    c.half_height = 1;
    c.half_width = static_cast<Scalar>(width) / height;
    return c;
  }
  const Vec3 mid = 0.5 * (lo + hi);
  c.center = mid.x() * c.right + mid.y() * c.up - mid.z() * c.forward;
  const Scalar aspect = static_cast<Scalar>(width) / height;
  Scalar hh = std::max(0.5 * (hi.y() - lo.y()), 0.5 * (hi.x() - lo.x()) / aspect);
  if (!(hh > 0)) hh = 1;
  hh *= 1 + std::max(margin, Scalar(0));
  c.half_height = hh;
  c.half_width = hh * aspect;
  // Rays start in front of everything: half the depth extent, plus slack.
  const Scalar size = (hi - lo).norm();
  c.distance = 0.5 * (hi.z() - lo.z()) + std::max(size, Scalar(1e-9));
  return c;
}

Camera fit_camera(const Mesh& mesh, View view, int width, int height, Scalar margin) {
  if (mesh.num_vertices() == 0)
    return fit_camera(Vec3::Zero(), Vec3::Zero(), view, width, height, margin);
  return fit_camera(mesh.bbox_min(), mesh.bbox_max(), view, width, height, margin);
}

}  // namespace lsmap
