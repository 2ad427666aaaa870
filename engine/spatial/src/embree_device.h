#pragma once
// Internal: the process-wide Embree device and error checking.
#include <embree3/rtcore.h>

#include <stdexcept>
#include <string>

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

}  // namespace lsmap::detail
