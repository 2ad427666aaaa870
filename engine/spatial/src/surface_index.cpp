#include "lsmap/spatial/surface_index.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "embree_device.h"
#include "lsmap/spatial/closest_point_triangle.h"

namespace lsmap {

struct SurfaceIndex::Impl {
  RTCScene scene = nullptr;
  double scale = 1;  // bounding-box diagonal, for the culling slack
  // Per face its bounding sphere (centroid x, y, z, largest corner distance): a face whose
  // sphere lies beyond the best distance so far cannot improve on it, so its exact test is
  // skipped (closest_point_callback).
  std::vector<double> spheres;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

namespace {

struct QueryState {
  const Mesh* target;
  Vec3 q;
  double scale;
  SurfacePoint best;
  const double* spheres;  // SurfaceIndex::Impl::spheres
};

// Whether face f's bounding sphere (4 entries at `sphere`) lies farther from q than `best`
// (with a margin well above the round-off of the exact test): then every point of the face
// is farther than best, so the face cannot improve on it (detail::improves) and its exact
// test can be skipped without changing the answer.
bool beyond(const double* sphere, const Vec3& q, double best, double scale) {
  const double dx = q.x() - sphere[0], dy = q.y() - sphere[1], dz = q.z() - sphere[2];
  const double reach = sphere[3] + best * (1 + 1e-9) + 1e-12 * scale;
  return dx * dx + dy * dy + dz * dz > reach * reach;
}

bool closest_point_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<QueryState*>(args->userPtr);
  const Index f = static_cast<Index>(args->primID);
  if (s->best.found() &&
      beyond(s->spheres + 4 * static_cast<std::size_t>(f), s->q, s->best.distance, s->scale))
    return false;
  const Mesh& mesh = *s->target;
  const auto& F = mesh.faces();
  const TrianglePoint tp = closest_point_on_triangle(s->q, mesh.vertex(F(f, 0)),
                                                     mesh.vertex(F(f, 1)), mesh.vertex(F(f, 2)));
  const double d = std::sqrt(tp.squared_distance);
  if (!detail::improves(d, f, s->best.distance, s->best.face)) return false;
  s->best = {f, tp.weights, tp.point, d};
  return detail::shrink_query(args, d, s->scale);
}

}  // namespace

SurfaceIndex::SurfaceIndex(const Mesh& mesh) : mesh_(&mesh), impl_(std::make_unique<Impl>()) {
  RTCDevice device = detail::embree_device();
  impl_->scale = std::max(mesh.bbox_diagonal(), 1e-300);
  impl_->scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_MEDIUM);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  const Index n = mesh.num_vertices(), m = mesh.num_faces();
  if (m == 0) {  // nothing to index: every query misses
    rtcCommitScene(impl_->scene);
    return;
  }
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 3 * sizeof(float), n));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m));
  const std::string what = "the SurfaceIndex of " + mesh.source() + " (" + std::to_string(n) +
                           " vertices, " + std::to_string(m) + " faces)";
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE || !vb || !ib) {
    const RTCError e = rtcGetDeviceError(device);
    rtcReleaseGeometry(geom);
    detail::throw_embree_error(e == RTC_ERROR_NONE ? RTC_ERROR_OUT_OF_MEMORY : e, what);
  }
  for (Index i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(mesh.vertices()(i, k));
  }
  for (Index f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(mesh.faces()(f, k));
  }
  impl_->spheres.resize(4 * static_cast<std::size_t>(m));
  for (Index f = 0; f < m; ++f) {
    const Vec3 a = mesh.vertex(mesh.faces()(f, 0)), b = mesh.vertex(mesh.faces()(f, 1)),
               c = mesh.vertex(mesh.faces()(f, 2));
    const Vec3 center = (a + b + c) / 3;
    double* sphere = impl_->spheres.data() + 4 * static_cast<std::size_t>(f);
    for (int k = 0; k < 3; ++k) sphere[k] = center[k];
    sphere[3] = std::max({(a - center).norm(), (b - center).norm(), (c - center).norm()});
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  detail::check_embree(what);
}

SurfaceIndex::~SurfaceIndex() = default;
SurfaceIndex::SurfaceIndex(SurfaceIndex&&) noexcept = default;
SurfaceIndex& SurfaceIndex::operator=(SurfaceIndex&&) noexcept = default;

SurfacePoint SurfaceIndex::closest_point(const Vec3& q, Scalar max_distance) const {
  QueryState state{mesh_, q, impl_->scale, {}, impl_->spheres.data()};
  if (mesh_->num_faces() == 0) return state.best;
  detail::run_point_query(impl_->scene, q, max_distance, impl_->scale, closest_point_callback,
                          &state);
  if (state.best.found() && state.best.distance > max_distance) state.best = SurfacePoint{};
  return state.best;
}

std::vector<SurfacePoint> SurfaceIndex::closest_points(const Points& queries,
                                                       Scalar max_distance) const {
  return detail::for_each_query<SurfacePoint>(
      queries, [&](const Vec3& q) { return closest_point(q, max_distance); });
}

RayHit SurfaceIndex::intersect(const Vec3& origin, const Vec3& direction, Scalar t_near,
                               Scalar t_far) const {
  RayHit out;
  if (mesh_->num_faces() == 0) return out;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = static_cast<float>(t_near);
  rh.ray.tfar =
      std::isfinite(t_far) ? static_cast<float>(t_far) : std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.face = static_cast<Index>(rh.hit.primID);
  out.t = rh.ray.tfar;
  // Embree's (u, v) weight the second and third corners.
  out.weights = Vec3(1 - rh.hit.u - rh.hit.v, rh.hit.u, rh.hit.v);
  return out;
}

}  // namespace lsmap
