#pragma once
/// @file compose.h
/// Putting pictures together: panels side by side with titles, images stacked,
/// and a colormap legend bar. Text is drawn through FreeType (font.h).

#include <memory>
#include <string>
#include <vector>

#include "lsmap/render/colormap.h"
#include "lsmap/render/font.h"
#include "lsmap/render/image.h"

namespace lsmap {

/// A picture with a title above it.
struct Panel {
  Image image;
  std::string title;
};

/// Layout and text style of the composers.
struct ComposeOptions {
  int gap = 8;        ///< pixels between panels and around the border
  int title_px = 20;  ///< pixel size of titles (0: no title row)
  int label_px = 15;  ///< pixel size of legend labels and captions
  Rgb background{255, 255, 255};
  Rgb text{20, 20, 20};
  /// The font of every title and label. Needed as soon as there is text to draw.
  std::shared_ptr<const Font> font;
};

/// The font of `options`. Throws UsageError naming `what` when there is none.
const Font& require_font(const ComposeOptions& options, const char* what);

/// Draws `text` centred on x (its line's top at y) with options.font at `px`.
/// Throws UsageError when options has no font.
void draw_text_centered(Image& image, int x, int y, const std::string& text, int px,
                        const ComposeOptions& options);

/// Panels side by side, top-aligned, each with its title centred above it.
/// Throws UsageError if a panel has a title and options has no font.
Image compose_row(const std::vector<Panel>& panels, const ComposeOptions& options = {});

/// Images stacked top to bottom, each centred horizontally.
Image compose_column(const std::vector<Image>& images, const ComposeOptions& options = {});

/// What legend_bar() writes besides the colours.
struct LegendOptions {
  std::string caption;        ///< centred under the bar
  bool clipped_high = false;  ///< values above scale.hi exist: the bar ends in an arrow
  std::string high_note;      ///< written above the bar's right end (e.g. "95th percentile")
};

/// A horizontal legend: a `width` x `height` viridis bar along `scale` (log or
/// linear) with a thin frame and tick labels under it (lo, hi and, on a log
/// scale, the powers of ten between them; on a linear one, quarters).
/// @throws UsageError when options has no font, or if the bar with its labels is
///         wider or higher than an Image allows.
Image legend_bar(int width, int height, const ColorScale& scale, const LegendOptions& legend,
                 const ComposeOptions& options);

/// A short decimal form of `v` for labels ("%.3g").
std::string format_value(Scalar v);

}  // namespace lsmap
