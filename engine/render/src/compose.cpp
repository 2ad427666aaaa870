#include "lsmap/render/compose.h"

#include <algorithm>
#include <cstdio>

#include "font.h"

namespace lsmap {

int text_width(const std::string& text, int scale) {
  if (text.empty()) return 0;
  return (6 * static_cast<int>(text.size()) - 1) * scale;
}

int text_height(int scale) { return 7 * scale; }

void draw_text(Image& image, int x, int y, const std::string& text, Rgb color, int scale) {
  scale = std::max(scale, 1);
  for (size_t k = 0; k < text.size(); ++k) {
    const std::uint8_t* rows = detail::glyph(text[k]);
    const int gx = x + static_cast<int>(k) * 6 * scale;
    for (int r = 0; r < 7; ++r) {
      for (int c = 0; c < 5; ++c) {
        if (rows[r] & (1u << (4 - c)))
          image.fill_rect(gx + c * scale, y + r * scale, scale, scale, color);
      }
    }
  }
}

Image compose_row(const std::vector<Panel>& panels, const ComposeOptions& options) {
  const int gap = std::max(options.gap, 0);
  const int title_h = options.title_scale > 0 ? text_height(options.title_scale) + gap : 0;
  int width = gap, inner_h = 0;
  for (const Panel& p : panels) {
    width += p.image.width() + gap;
    inner_h = std::max(inner_h, p.image.height());
  }
  Image out(width, gap + title_h + inner_h + gap, options.background);
  int x = gap;
  for (const Panel& p : panels) {
    if (title_h > 0 && !p.title.empty()) {
      const int tx = x + (p.image.width() - text_width(p.title, options.title_scale)) / 2;
      draw_text(out, tx, gap, p.title, options.text, options.title_scale);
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

Image legend_bar(int width, int height, Scalar lo, Scalar hi, const std::string& caption,
                 const ComposeOptions& options) {
  const int scale = std::max(options.title_scale, 1);
  const int gap = std::max(options.gap, 2);
  width = std::max(width, 2);
  height = std::max(height, 2);
  const std::string lo_text = format_value(lo), hi_text = format_value(hi);
  const int label_h = text_height(scale);
  const int caption_w = text_width(caption, scale);
  const int total_w =
      std::max({width, caption_w, text_width(lo_text, scale) + text_width(hi_text, scale) + gap}) +
      2 * gap;
  const int total_h = gap + height + gap + label_h + (caption.empty() ? 0 : gap + label_h) + gap;
  Image out(total_w, total_h, options.background);
  const int bx = (total_w - width) / 2, by = gap;
  for (int i = 0; i < width; ++i) {
    const Rgb c = to_rgb(viridis(width > 1 ? static_cast<Scalar>(i) / (width - 1) : 0.5));
    out.fill_rect(bx + i, by, 1, height, c);
  }
  // Frame.
  out.fill_rect(bx - 1, by - 1, width + 2, 1, options.text);
  out.fill_rect(bx - 1, by + height, width + 2, 1, options.text);
  out.fill_rect(bx - 1, by - 1, 1, height + 2, options.text);
  out.fill_rect(bx + width, by - 1, 1, height + 2, options.text);
  const int ly = by + height + gap;
  draw_text(out, std::max(bx - text_width(lo_text, scale) / 2, 0), ly, lo_text, options.text,
            scale);
  draw_text(
      out,
      std::min(bx + width - text_width(hi_text, scale) / 2, total_w - text_width(hi_text, scale)),
      ly, hi_text, options.text, scale);
  if (!caption.empty()) {
    draw_text(out, (total_w - caption_w) / 2, ly + label_h + gap, caption, options.text, scale);
  }
  return out;
}

}  // namespace lsmap
