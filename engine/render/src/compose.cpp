#include "lsmap/render/compose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lsmap/core/error.h"

namespace lsmap {

const Font& require_font(const ComposeOptions& options, const char* what) {
  if (!options.font) {
    throw UsageError(std::string(what) + ": text needs a font (ComposeOptions::font is empty)");
  }
  return *options.font;
}

void draw_text_centered(Image& image, int x, int y, const std::string& text, int px,
                        const ComposeOptions& options) {
  const Font& font = require_font(options, "draw_text_centered");
  font.draw(image, x - font.text_width(text, px) / 2, y, text, options.text, px);
}

Image compose_row(const std::vector<Panel>& panels, const ComposeOptions& options) {
  const int gap = std::max(options.gap, 0);
  bool titled = false;
  for (const Panel& p : panels) titled = titled || !p.title.empty();
  titled = titled && options.title_px > 0;
  const int title_h =
      titled ? require_font(options, "compose_row").line_height(options.title_px) + gap / 2 : 0;
  int width = gap, inner_h = 0;
  for (const Panel& p : panels) {
    width += p.image.width() + gap;
    inner_h = std::max(inner_h, p.image.height());
  }
  Image out(width, gap + title_h + inner_h + gap, options.background);
  int x = gap;
  for (const Panel& p : panels) {
    if (titled && !p.title.empty()) {
      draw_text_centered(out, x + p.image.width() / 2, gap, p.title, options.title_px, options);
    }
    out.blit(p.image, x, gap + title_h);
    x += p.image.width() + gap;
  }
  return out;
}

Image compose_column(const std::vector<Image>& images, const ComposeOptions& options) {
  int width = 0, height = 0;
  for (const Image& im : images) {
    width = std::max(width, im.width());
    height += im.height();
  }
  Image out(width, height, options.background);
  int y = 0;
  for (const Image& im : images) {
    out.blit(im, (width - im.width()) / 2, y);
    y += im.height();
  }
  return out;
}

std::string format_value(Scalar v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

namespace {

// Tick values of a legend: the ends and, between them, quarters (linear) or
// powers of ten (log).
std::vector<Scalar> ticks(const ColorScale& s) {
  std::vector<Scalar> t{s.lo};
  if (s.log && s.lo > 0 && s.hi > s.lo) {
    for (int k = static_cast<int>(std::ceil(std::log10(s.lo)));
         k <= static_cast<int>(std::floor(std::log10(s.hi))); ++k) {
      t.push_back(std::pow(10.0, k));
    }
  } else {
    for (int k = 1; k < 4; ++k) t.push_back(s.value_at(k / 4.0));
  }
  t.push_back(s.hi);
  return t;
}

}  // namespace

Image legend_bar(int width, int height, const ColorScale& scale, const LegendOptions& legend,
                 const ComposeOptions& options) {
  const Font& font = require_font(options, "legend_bar");
  const int px = std::max(options.label_px, 6);
  const int gap = std::max(options.gap, 2);
  width = std::max(width, 2);
  height = std::max(height, 2);
  const int line = font.line_height(px);
  const int arrow = legend.clipped_high ? height : 0;  // the arrow's length
  const int caption_w = legend.caption.empty() ? 0 : font.text_width(legend.caption, px);
  const int hi_w = font.text_width(format_value(scale.hi), px);
  const int total_w = std::max(width + arrow + hi_w, caption_w) + 2 * gap;
  const int note_h = legend.high_note.empty() ? 0 : line;
  const int total_h =
      gap + note_h + height + gap / 2 + line + (legend.caption.empty() ? 0 : line + gap / 2) + gap;
  Image out(total_w, total_h, options.background);
  const int bx = (total_w - width - arrow) / 2, by = gap + note_h;
  for (int i = 0; i < width; ++i) {
    const Rgb c = to_rgb(viridis(width > 1 ? static_cast<Scalar>(i) / (width - 1) : 0.5));
    out.fill_rect(bx + i, by, 1, height, c);
  }
  // Frame.
  out.fill_rect(bx - 1, by - 1, width + 2, 1, options.text);
  out.fill_rect(bx - 1, by + height, width + 2, 1, options.text);
  out.fill_rect(bx - 1, by - 1, 1, height + 2, options.text);
  out.fill_rect(bx + width, by - 1, 1, height + 2, options.text);
  if (arrow > 0) {
    // A triangle in the top colour: values above hi are drawn in it.
    const Rgb top = to_rgb(viridis(1));
    for (int i = 0; i < arrow; ++i) {
      const int half = static_cast<int>(std::lround((height / 2.0) * (1.0 - (i + 0.5) / arrow)));
      out.fill_rect(bx + width + 1 + i, by + height / 2 - half, 1, 2 * half, top);
    }
  }
  if (!legend.high_note.empty()) {
    const int w = font.text_width(legend.high_note, px);
    font.draw(out, std::max(bx + width - w, 0), gap, legend.high_note, options.text, px);
  }
  // Tick marks and labels: both ends always, then the inner ticks whose
  // labels keep clear of every label placed so far.
  const int ly = by + height + gap / 2;
  const std::vector<Scalar> tv = ticks(scale);
  struct Placed {
    int x, left, right;
    std::string text;
  };
  std::vector<Placed> placed;
  auto place = [&](Scalar value, bool force) {
    const int x = bx + static_cast<int>(std::lround(scale.position(value) * (width - 1)));
    const std::string text = format_value(value);
    const int w = font.text_width(text, px);
    const int tx = std::clamp(x - w / 2, 0, total_w - w);
    for (const Placed& p : placed) {
      if (!force && tx < p.right + px / 2 && tx + w + px / 2 > p.left) return;
    }
    placed.push_back({x, tx, tx + w, text});
  };
  place(tv.front(), true);
  place(tv.back(), true);
  for (size_t k = 1; k + 1 < tv.size(); ++k) place(tv[k], false);
  for (const Placed& p : placed) {
    out.fill_rect(p.x, by + height, 1, gap / 2, options.text);
    font.draw(out, p.left, ly, p.text, options.text, px);
  }
  if (!legend.caption.empty()) {
    font.draw(out, (total_w - caption_w) / 2, ly + line + gap / 2, legend.caption, options.text,
              px);
  }
  return out;
}

}  // namespace lsmap
