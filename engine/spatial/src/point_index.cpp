#include "lsmap/spatial/point_index.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "embree_device.h"

namespace lsmap {

struct PointIndex::Impl {
  Points points;
  double scale = 1;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

namespace {

void point_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* impl = static_cast<const Points*>(args->geometryUserPtr);
  const auto p = impl->row(args->primID);
  // Round outwards so the float box contains the double point.
  RTCBounds* b = args->bounds_o;
  b->lower_x = std::nextafter(static_cast<float>(p(0)), -INFINITY);
  b->lower_y = std::nextafter(static_cast<float>(p(1)), -INFINITY);
  b->lower_z = std::nextafter(static_cast<float>(p(2)), -INFINITY);
  b->upper_x = std::nextafter(static_cast<float>(p(0)), INFINITY);
  b->upper_y = std::nextafter(static_cast<float>(p(1)), INFINITY);
  b->upper_z = std::nextafter(static_cast<float>(p(2)), INFINITY);
}

using QueryState = detail::NearestQuery<Points, NearestPoint>;

bool nearest_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<QueryState*>(args->userPtr);
  const Index i = static_cast<Index>(args->primID);
  const double d = (s->target->row(i).transpose() - s->q).norm();
  if (!detail::improves(d, i, s->best.distance, s->best.index)) return false;
  s->best = {i, d};
  return detail::shrink_query(args, d, s->scale);
}

struct WithinState {
  const Points* points;
  Vec3 q;
  double radius;
  std::vector<Index> found;
};

bool within_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<WithinState*>(args->userPtr);
  const Index i = static_cast<Index>(args->primID);
  if ((s->points->row(i).transpose() - s->q).norm() <= s->radius) s->found.push_back(i);
  return false;  // the sphere never shrinks: we want all of them
}

}  // namespace

PointIndex::PointIndex(const Points& points) : impl_(std::make_unique<Impl>()) {
  impl_->points = points;
  if (points.rows() > 0) {
    impl_->scale =
        std::max((points.colwise().maxCoeff() - points.colwise().minCoeff()).norm(), 1e-300);
  }
  RTCDevice device = detail::embree_device();
  impl_->scene = rtcNewScene(device);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(points.rows()));
  rtcSetGeometryUserData(geom, &impl_->points);
  rtcSetGeometryBoundsFunction(geom, point_bounds, &impl_->points);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  detail::check_embree("the PointIndex of " + std::to_string(points.rows()) + " points");
}

PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

Index PointIndex::size() const { return static_cast<Index>(impl_->points.rows()); }

NearestPoint PointIndex::nearest(const Vec3& q, Scalar max_distance) const {
  QueryState state{&impl_->points, q, impl_->scale, {}};
  if (impl_->points.rows() == 0) return state.best;
  detail::run_point_query(impl_->scene, q, max_distance, impl_->scale, nearest_callback, &state);
  if (state.best.found() && state.best.distance > max_distance) state.best = NearestPoint{};
  return state.best;
}

std::vector<Index> PointIndex::within(const Vec3& q, Scalar radius) const {
  WithinState state{&impl_->points, q, radius, {}};
  if (impl_->points.rows() == 0 || !(radius >= 0)) return state.found;
  detail::run_point_query(impl_->scene, q, radius, impl_->scale, within_callback, &state);
  std::sort(state.found.begin(), state.found.end());
  return state.found;
}

std::vector<NearestPoint> PointIndex::nearest_all(const Points& queries,
                                                  Scalar max_distance) const {
  return detail::for_each_query<NearestPoint>(
      queries, [&](const Vec3& q) { return nearest(q, max_distance); });
}

}  // namespace lsmap
