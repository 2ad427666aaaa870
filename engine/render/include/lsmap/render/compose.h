#pragma once
/// @file compose.h
/// Putting pictures together: text in a built-in 5x7 bitmap font, panels side
/// by side with titles, and a colormap legend bar.

#include <string>
#include <vector>

#include "lsmap/render/colormap.h"
#include "lsmap/render/image.h"

namespace lsmap {

/// Width in pixels of `text` drawn with draw_text() at `scale` (6 * scale per
/// character, less the trailing column).
int text_width(const std::string& text, int scale = 1);
/// Height in pixels of one line of text at `scale` (7 * scale).
int text_height(int scale = 1);

/// Draws `text` (printable ASCII; anything else shows as '?') with its top-left
/// corner at (x, y), each font pixel a scale x scale block. Clipped to the image.
void draw_text(Image& image, int x, int y, const std::string& text, Rgb color, int scale = 1);

/// A picture with a title above it.
struct Panel {
  Image image;
  std::string title;
};

/// Layout of compose_row().
struct ComposeOptions {
  int gap = 8;          ///< pixels between panels and around the border
  int title_scale = 2;  ///< font scale of titles (0: no title row)
  Rgb background{255, 255, 255};
  Rgb text{20, 20, 20};
};

/// Panels side by side, top-aligned, each with its title centred above it.
Image compose_row(const std::vector<Panel>& panels, const ComposeOptions& options = {});

/// Images stacked top to bottom, each centred horizontally.
Image compose_column(const std::vector<Image>& images, const ComposeOptions& options = {});

/// A horizontal legend: a `width` x `height` viridis bar from lo (left) to hi
/// (right) with a thin frame, the values of lo and hi written under its ends
/// and `caption` centred under it.
/// @throws UsageError if the bar with its labels is wider or higher than an Image allows.
Image legend_bar(int width, int height, Scalar lo, Scalar hi, const std::string& caption,
                 const ComposeOptions& options = {});

/// A short decimal form of `v` for labels ("%.3g").
std::string format_value(Scalar v);

}  // namespace lsmap
