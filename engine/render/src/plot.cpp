#include "lsmap/render/plot.h"

#include <algorithm>
#include <cmath>

#include "lsmap/core/error.h"

namespace lsmap {

namespace {

// A line of width 2 from (x0, y0) to (x1, y1) (a square brush along a DDA walk).
void line(Image& im, Scalar x0, Scalar y0, Scalar x1, Scalar y1, Rgb c) {
  const int steps = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
  for (int k = 0; k <= steps; ++k) {
    const Scalar t = static_cast<Scalar>(k) / steps;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
    const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    im.fill_rect(x - 1, y - 1, 2, 2, c);
  }
}

// Distinct, dark-enough line colours.
Rgb series_color(size_t k) {
  static const Rgb palette[] = {{31, 119, 180},  {214, 39, 40},  {44, 160, 44},
                                {148, 103, 189}, {255, 127, 14}, {23, 190, 207}};
  return palette[k % (sizeof palette / sizeof palette[0])];
}

}  // namespace

Scalar cumulative_share(const std::vector<Scalar>& sorted_errors, Scalar x) {
  if (sorted_errors.empty()) return 0;
  const auto it = std::upper_bound(sorted_errors.begin(), sorted_errors.end(), x);
  return static_cast<Scalar>(it - sorted_errors.begin()) / sorted_errors.size();
}

Image cumulative_error_plot(const std::vector<CurveSeries>& series, const PlotOptions& options) {
  if (series.empty()) throw UsageError("cumulative_error_plot: no series");
  if (!(options.x_max > 0)) throw UsageError("cumulative_error_plot: expected x_max > 0");
  if (options.width < 200 || options.height < 150) {
    throw UsageError("cumulative_error_plot: " + std::to_string(options.width) + "x" +
                     std::to_string(options.height) + " is too small; expected at least 200x150");
  }
  const ComposeOptions& o = options.layout;
  const Font& font = require_font(o, "cumulative_error_plot");
  const int px = std::max(o.label_px, 6), title_px = std::max(o.title_px, px);
  const int line_h = font.line_height(px);
  Image im(options.width, options.height, o.background);

  // Plot area: room for the title and y label above, tick labels left and below.
  const int left = o.gap + font.text_width("100 %", px) + o.gap;
  const int top = o.gap + (options.title.empty() ? 0 : font.line_height(title_px)) + line_h + o.gap;
  const int right = options.width - o.gap - font.text_width("0.25", px) / 2;
  const int bottom = options.height - o.gap - 2 * line_h - o.gap;
  const int pw = right - left, ph = bottom - top;
  if (pw < 50 || ph < 50) throw UsageError("cumulative_error_plot: no room for the axes");
  auto sx = [&](Scalar x) { return left + x / options.x_max * pw; };
  auto sy = [&](Scalar y) { return bottom - y * ph; };

  if (!options.title.empty()) {
    draw_text_centered(im, options.width / 2, o.gap, options.title, title_px, o);
  }
  font.draw(im, left, top - line_h - o.gap / 2, options.y_label, o.text, px);
  draw_text_centered(im, left + pw / 2, bottom + line_h + o.gap, options.x_label, px, o);

  // Grid and ticks: y every 20 %, x at 5 or 4 steps of a round size.
  const Rgb grid{225, 225, 225};
  for (int k = 0; k <= 5; ++k) {
    const int y = static_cast<int>(std::lround(sy(k / 5.0)));
    im.fill_rect(left, y, pw, 1, grid);
    const std::string t = std::to_string(k * 20) + " %";
    font.draw(im, left - o.gap / 2 - font.text_width(t, px), y - line_h / 2, t, o.text, px);
  }
  const Scalar raw = options.x_max / 5;
  const Scalar mag = std::pow(10.0, std::floor(std::log10(raw)));
  Scalar step = mag;
  for (const Scalar m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw * 0.999) {
      step = m * mag;
      break;
    }
  }
  for (int k = 0; k * step <= options.x_max * (1 + 1e-9); ++k) {
    const int x = static_cast<int>(std::lround(sx(k * step)));
    im.fill_rect(x, top, 1, ph, grid);
    draw_text_centered(im, x, bottom + o.gap / 2, format_value(k * step), px, o);
  }
  // Axes.
  im.fill_rect(left, top, 1, ph + 1, o.text);
  im.fill_rect(left, bottom, pw + 1, 1, o.text);

  // Curves: the exact step function sampled at every pixel column.
  for (size_t s = 0; s < series.size(); ++s) {
    std::vector<Scalar> e = series[s].errors;
    std::sort(e.begin(), e.end());
    const Rgb c = series_color(s);
    Scalar px0 = sx(0), py0 = sy(cumulative_share(e, 0));
    for (int i = 1; i <= pw; ++i) {
      const Scalar x = options.x_max * i / pw;
      const Scalar px1 = sx(x), py1 = sy(cumulative_share(e, x));
      line(im, px0, py0, px1, py1, c);
      px0 = px1;
      py0 = py1;
    }
  }
  // Legend, bottom right inside the axes (curves rise to the top left).
  const bool legend = series.size() > 1 || !series[0].label.empty();
  if (legend) {
    int y = bottom - o.gap - static_cast<int>(series.size()) * line_h;
    for (size_t s = 0; s < series.size(); ++s, y += line_h) {
      const int w = font.text_width(series[s].label, px);
      const int x = right - o.gap - w;
      im.fill_rect(x - 28, y + line_h / 2 - 1, 20, 3, series_color(s));
      font.draw(im, x, y, series[s].label, o.text, px);
    }
  }
  return im;
}

}  // namespace lsmap
