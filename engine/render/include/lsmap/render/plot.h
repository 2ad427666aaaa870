#pragma once
/// @file plot.h
/// The cumulative ground-truth error curve that correspondence papers plot:
/// x = error (geodesic / sqrt(area)), y = the share of points with an error at
/// most x.

#include <string>
#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/render/compose.h"
#include "lsmap/render/image.h"

namespace lsmap {

/// One curve: the errors of the evaluated points (+infinity: unreachable,
/// which counts as never below any x).
struct CurveSeries {
  std::string label;
  std::vector<Scalar> errors;
};

/// Options of cumulative_error_plot().
struct PlotOptions {
  int width = 640, height = 480;  ///< the whole picture, pixels
  Scalar x_max = 0.25;            ///< right end of the x axis
  std::string title;
  std::string x_label = "geodesic error / sqrt(area)";
  std::string y_label = "share of vertices";
  ComposeOptions layout;  ///< its font is required
};

/// Share of `errors` that are <= x (0 for no errors).
Scalar cumulative_share(const std::vector<Scalar>& sorted_errors, Scalar x);

/// The curves on one pair of axes (x from 0 to x_max, y from 0 to 100 %), with
/// grid lines, tick labels, axis labels, a title and, for more than one series
/// or a labelled one, a legend. Throws UsageError for no series, a non-positive
/// x_max, a picture under 200 x 150 pixels, or no font.
Image cumulative_error_plot(const std::vector<CurveSeries>& series, const PlotOptions& options);

}  // namespace lsmap
