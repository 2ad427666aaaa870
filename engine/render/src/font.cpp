#include "lsmap/render/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <mutex>

#include "lsmap/core/error.h"

namespace lsmap {

struct Font::Impl {
  std::vector<unsigned char> bytes;  // FreeType reads the face from here: kept alive
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  mutable std::mutex mutex;
  mutable int size_px = 0;

  ~Impl() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
  void set_size(int px) const {
    px = std::clamp(px, 1, 1000);
    if (px == size_px) return;
    FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
    size_px = px;
  }
  // Pen advance of each glyph of `text` (26.6 fixed point), with kerning.
  template <class Visit>
  void walk(const std::string& text, int px, bool render, Visit&& visit) const {
    set_size(px);
    const bool kerning = FT_HAS_KERNING(face);
    FT_UInt previous = 0;
    long pen = 0;
    for (const char32_t c : decode_utf8(text)) {
      const FT_UInt glyph = FT_Get_Char_Index(face, c);
      if (kerning && previous != 0 && glyph != 0) {
        FT_Vector k;
        if (FT_Get_Kerning(face, previous, glyph, FT_KERNING_DEFAULT, &k) == 0) pen += k.x;
      }
      if (FT_Load_Glyph(face, glyph, render ? FT_LOAD_RENDER : FT_LOAD_DEFAULT) != 0) continue;
      visit(pen, face->glyph);
      pen += face->glyph->advance.x;
      previous = glyph;
    }
    visit(pen, nullptr);  // the end of the line
  }
};

Font::Font(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Font::~Font() = default;

std::shared_ptr<const Font> Font::from_bytes(std::vector<unsigned char> bytes,
                                             const std::string& source) {
  auto impl = std::make_unique<Impl>();
  impl->bytes = std::move(bytes);
  if (FT_Init_FreeType(&impl->library) != 0) {
    throw_input_error(source, "", "FreeType could not be initialised to read this font");
  }
  if (impl->bytes.empty() ||
      FT_New_Memory_Face(impl->library, impl->bytes.data(),
                         static_cast<FT_Long>(impl->bytes.size()), 0, &impl->face) != 0) {
    impl->face = nullptr;
    throw_input_error(source, "", "is not a font FreeType can read (expected TrueType/OpenType)");
  }
  if (!FT_IS_SCALABLE(impl->face)) {
    throw_input_error(source, "", "is a bitmap font; expected a scalable TrueType/OpenType font");
  }
  return std::shared_ptr<const Font>(new Font(std::move(impl)));
}

int Font::text_width(const std::string& text, int px) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  long end = 0;
  impl_->walk(text, px, false, [&](long pen, FT_GlyphSlot g) {
    if (g == nullptr) end = pen;
  });
  return static_cast<int>((end + 63) >> 6);
}

int Font::line_height(int px) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->set_size(px);
  const FT_Size_Metrics& m = impl_->face->size->metrics;
  return static_cast<int>((m.ascender - m.descender + 63) >> 6);
}

int Font::ascender(int px) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->set_size(px);
  return static_cast<int>((impl_->face->size->metrics.ascender + 63) >> 6);
}

void Font::draw(Image& image, int x, int y, const std::string& text, Rgb color, int px) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->set_size(px);
  const int baseline = y + static_cast<int>((impl_->face->size->metrics.ascender + 63) >> 6);
  impl_->walk(text, px, true, [&](long pen, FT_GlyphSlot g) {
    if (g == nullptr) return;
    const FT_Bitmap& bm = g->bitmap;
    if (bm.pixel_mode != FT_PIXEL_MODE_GRAY) return;
    const int ox = x + static_cast<int>((pen + 32) >> 6) + g->bitmap_left;
    const int oy = baseline - g->bitmap_top;
    for (unsigned r = 0; r < bm.rows; ++r) {
      const unsigned char* row = bm.buffer + static_cast<long>(r) * bm.pitch;
      for (unsigned c = 0; c < bm.width; ++c) {
        const int a = row[c];
        const int px_x = ox + static_cast<int>(c), px_y = oy + static_cast<int>(r);
        if (a == 0 || !image.contains(px_x, px_y)) continue;
        const Rgb b = image.at(px_x, px_y);
        auto mix = [a](int fg, int bg) {
          return static_cast<std::uint8_t>((fg * a + bg * (255 - a) + 127) / 255);
        };
        image.set(px_x, px_y, {mix(color.r, b.r), mix(color.g, b.g), mix(color.b, b.b)});
      }
    }
  });
}

std::string Font::name() const {
  const FT_Face f = impl_->face;
  std::string n = f->family_name != nullptr ? f->family_name : "";
  if (f->style_name != nullptr) n += std::string(" ") + f->style_name;
  return n;
}

std::vector<char32_t> decode_utf8(const std::string& text) {
  std::vector<char32_t> out;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char b = s[i];
    int extra = 0;
    char32_t c = 0;
    if (b < 0x80) {
      c = b;
    } else if ((b & 0xE0) == 0xC0) {
      c = b & 0x1F;
      extra = 1;
    } else if ((b & 0xF0) == 0xE0) {
      c = b & 0x0F;
      extra = 2;
    } else if ((b & 0xF8) == 0xF0) {
      c = b & 0x07;
      extra = 3;
    } else {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    bool ok = i + static_cast<size_t>(extra) < n;  // the continuation bytes are there
    for (int k = 1; ok && k <= extra; ++k) {
      if ((s[i + k] & 0xC0) != 0x80)
        ok = false;
      else
        c = (c << 6) | (s[i + k] & 0x3F);
    }
    if (!ok) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    out.push_back(c);
    i += 1 + extra;
  }
  return out;
}

}  // namespace lsmap
