#pragma once
/// @file font.h
/// Anti-aliased text through FreeType from a TrueType/OpenType font given as
/// bytes (the caller reads the file: tools/ looks for DejaVu Sans in the
/// standard Debian path, see tools/figure_support.h).

#include <memory>
#include <string>
#include <vector>

#include "lsmap/render/image.h"

namespace lsmap {

/// A scalable font. Text is UTF-8; code points the font lacks show as its
/// missing-glyph box. Sizes are pixel sizes (the em height in pixels).
/// Thread-safe: FreeType's face is used under a mutex.
class Font {
 public:
  /// Parses font bytes with FreeType. `source` names them in errors.
  /// Throws InputError if FreeType cannot read them.
  static std::shared_ptr<const Font> from_bytes(std::vector<unsigned char> bytes,
                                                const std::string& source);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  /// Advance width in pixels of `text` at `px` (kerning included).
  int text_width(const std::string& text, int px) const;
  /// Line height in pixels at `px` (ascender - descender).
  int line_height(int px) const;
  /// Ascender in pixels at `px` (baseline distance below the top of a line).
  int ascender(int px) const;
  /// Draws `text` with the top of its line at y and its origin at x, blending
  /// `color` over the image by coverage. Clipped to the image.
  void draw(Image& image, int x, int y, const std::string& text, Rgb color, int px) const;

  /// The font's family and style as FreeType reports them (e.g. "DejaVu Sans Book").
  std::string name() const;

 private:
  struct Impl;
  explicit Font(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Decodes UTF-8 into code points; malformed bytes become U+FFFD.
std::vector<char32_t> decode_utf8(const std::string& text);

}  // namespace lsmap
