#pragma once
// Internal: the process-wide Embree device and error checking.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/core/types.h"

namespace lsmap::detail {

/// The name of an Embree error code, for messages.
inline const char* embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unknown error";
  }
}

/// Turns an Embree error into the lsmap error it is: running out of memory, or
/// a CPU Embree cannot use, is a ResourceError (exit 3: the input is too big
/// for this machine); anything else is an InputError (exit 3) naming `what`
/// (the index and the mesh or point set it was built for).
[[noreturn]] inline void throw_embree_error(RTCError e, const std::string& what) {
  const std::string message = std::string("Embree: ") + embree_error_name(e) + " (error " +
                              std::to_string(static_cast<int>(e)) + ") in " + what;
  if (e == RTC_ERROR_OUT_OF_MEMORY || e == RTC_ERROR_UNSUPPORTED_CPU) throw ResourceError(message);
  throw InputError(message);
}

/// The shared Embree device (created on first use, thread-safe).
/// @throws ResourceError or InputError (throw_embree_error) if Embree cannot create it.
inline RTCDevice embree_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    if (!d) throw_embree_error(rtcGetDeviceError(nullptr), "creating the Embree device");
    return d;
  }();
  return device;
}

/// Throws (throw_embree_error) if the device reported an error since the last check.
inline void check_embree(const std::string& what) {
  const RTCError e = rtcGetDeviceError(embree_device());
  if (e != RTC_ERROR_NONE) throw_embree_error(e, what);
}

/// The state of a nearest query over the primitives of `target` (a mesh's
/// faces, a point set's points): the query point, the scale for widening, and
/// the best answer so far.
template <class Target, class Best>
struct NearestQuery {
  const Target* target;
  Vec3 q;
  double scale;
  Best best;
};

/// Whether a candidate (index i at distance d) beats the best so far; ties go
/// to the lowest index, so answers do not depend on Embree's traversal order.
inline bool improves(double d, Index i, double best_distance, Index best_index) {
  return d < best_distance || (d == best_distance && i < best_index);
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
