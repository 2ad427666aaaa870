#include "lsmap/render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace lsmap {

namespace {

// Viridis control points at t = 0, 1/8, ..., 1 (entries 0, 32, 64, ..., 224, 255
// of the published 256-entry table).
constexpr std::array<std::array<double, 3>, 9> kViridis{{
    {0.267004, 0.004874, 0.329415},
    {0.282623, 0.140926, 0.457517},
    {0.229739, 0.322361, 0.545706},
    {0.172719, 0.448791, 0.557885},
    {0.127568, 0.566949, 0.550556},
    {0.157851, 0.683765, 0.501686},
    {0.369214, 0.788888, 0.382914},
    {0.678489, 0.863742, 0.189503},
    {0.993248, 0.906157, 0.143936},
}};

Color hsv(Scalar h, Scalar s, Scalar v) {
  h = h - std::floor(h);
  const Scalar h6 = h * 6;
  const int sector = static_cast<int>(h6) % 6;
  const Scalar f = h6 - std::floor(h6);
  const Scalar p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

}  // namespace

Color viridis(Scalar t) {
  if (std::isnan(t)) return {0.6, 0.6, 0.6};
  t = std::clamp(t, Scalar(0), Scalar(1));
  const Scalar s = t * (kViridis.size() - 1);
  const size_t i = std::min(static_cast<size_t>(s), kViridis.size() - 2);
  const Scalar f = s - static_cast<Scalar>(i);
  Color c;
  for (int k = 0; k < 3; ++k) c[k] = (1 - f) * kViridis[i][k] + f * kViridis[i + 1][k];
  return c;
}

Color colormap_value(Scalar value, Scalar lo, Scalar hi) {
  if (std::isnan(value)) return viridis(value);
  if (!(hi > lo)) return viridis(0.5);
  return viridis((value - lo) / (hi - lo));
}

Scalar ColorScale::position(Scalar value) const {
  if (std::isnan(value)) return value;
  if (!(hi > lo)) return 0.5;
  Scalar t;
  if (log && lo > 0) {
    t = value > 0 ? std::log(value / lo) / std::log(hi / lo) : 0;
  } else {
    t = (value - lo) / (hi - lo);
  }
  return std::clamp(t, Scalar(0), Scalar(1));
}

Scalar ColorScale::value_at(Scalar t) const {
  t = std::clamp(t, Scalar(0), Scalar(1));
  if (log && lo > 0 && hi > lo) return lo * std::pow(hi / lo, t);
  return lo + t * (hi - lo);
}

Color ColorScale::color(Scalar value) const { return viridis(position(value)); }

Scalar percentile(std::vector<Scalar> values, Scalar p) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](Scalar v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return std::numeric_limits<Scalar>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const Scalar rank = std::clamp(p, Scalar(0), Scalar(100)) / 100 * (values.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(rank));
  if (i + 1 >= values.size()) return values.back();
  const Scalar f = rank - static_cast<Scalar>(i);
  return (1 - f) * values[i] + f * values[i + 1];
}

ColorScale make_color_scale(const std::vector<Scalar>& values, Scalar clip_percentile, bool log,
                            bool from_zero) {
  ColorScale s;
  s.log = log;
  Scalar lo = std::numeric_limits<Scalar>::infinity(), min_positive = lo;
  for (const Scalar v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    if (v > 0) min_positive = std::min(min_positive, v);
  }
  Scalar hi = percentile(values, clip_percentile);
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0;
    hi = 1;
  }
  if (from_zero) lo = std::min(Scalar(0), lo);
  if (log) {
    if (!(hi > 0)) hi = 1;
    lo = std::isfinite(min_positive) ? min_positive : hi / 1000;
    if (lo < hi * 1e-6) lo = hi / 1000;
    if (!(lo < hi)) lo = hi / 10;
  } else if (!(hi > lo)) {
    hi = lo + (lo != 0 ? std::abs(lo) * 1e-3 : 1e-6);
  }
  s.lo = lo;
  s.hi = hi;
  return s;
}

Color label_color(Index i) {
  if (i < 0) return {0.7, 0.7, 0.7};
  const Scalar golden = 0.618033988749895;
  const Scalar h = std::fmod(0.11 + golden * static_cast<Scalar>(i), 1.0);
  static constexpr Scalar kSat[3] = {0.70, 0.50, 0.85};
  static constexpr Scalar kVal[3] = {0.95, 0.80, 0.65};
  return hsv(h, kSat[i % 3], kVal[(i / 3) % 3]);
}

Rgb to_rgb(const Color& c) {
  auto byte = [](Scalar v) {
    if (!(v > 0)) return std::uint8_t{0};
    if (v >= 1) return std::uint8_t{255};
    return static_cast<std::uint8_t>(std::lround(v * 255));
  };
  return {byte(c[0]), byte(c[1]), byte(c[2])};
}

Scalar luminance(const Color& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

}  // namespace lsmap
