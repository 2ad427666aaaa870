#pragma once
// Internal: the process-wide Embree device and error checking.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "lsmap/core/types.h"

namespace lsmap::detail {

/// The shared Embree device (created on first use, thread-safe).
inline RTCDevice embree_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    if (!d) throw std::runtime_error("Embree: cannot create a device");
    return d;
  }();
  return device;
}

/// Throws if the device reported an error since the last check.
inline void check_embree(const char* what) {
  const RTCError e = rtcGetDeviceError(embree_device());
  if (e != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("Embree error ") + std::to_string(static_cast<int>(e)) +
                             " in " + what);
  }
}

/// Widening applied to single-precision culling radii so that double-precision
/// answers are never culled away by float rounding.
inline float widen(double r, double scale) {
  return static_cast<float>(r * (1 + 1e-5) + 1e-6 * scale);
}

/// Shrinks the query sphere to a newly found distance d (widened for float
/// culling); returns whether it shrank, as Embree's callbacks must.
inline bool shrink_query(RTCPointQueryFunctionArguments* args, double d, double scale) {
  const float r = widen(d, scale);
  if (r >= args->query->radius) return false;
  args->query->radius = r;
  return true;
}

/// Runs one single-precision point query around q (radius max_distance, or
/// unbounded), calling `callback` with `state` for every candidate primitive.
inline void run_point_query(RTCScene scene, const Vec3& q, double max_distance, double scale,
                            RTCPointQueryFunction callback, void* state) {
  RTCPointQuery query;
  query.x = static_cast<float>(q.x());
  query.y = static_cast<float>(q.y());
  query.z = static_cast<float>(q.z());
  query.time = 0;
  query.radius = std::isfinite(max_distance) ? widen(max_distance, scale)
                                             : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene, &query, &context, callback, state);
}

/// `one(row)` for every row of `queries`, in parallel (TBB), results in row order.
template <class Result, class One>
std::vector<Result> for_each_query(const Points& queries, const One& one) {
  std::vector<Result> out(static_cast<size_t>(queries.rows()));
  tbb::parallel_for(tbb::blocked_range<Index>(0, static_cast<Index>(queries.rows()), 256),
                    [&](const tbb::blocked_range<Index>& r) {
                      for (Index i = r.begin(); i < r.end(); ++i) {
                        out[static_cast<size_t>(i)] = one(queries.row(i).transpose());
                      }
                    });
  return out;
}

}  // namespace lsmap::detail
