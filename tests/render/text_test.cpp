// Text through FreeType with DejaVu Sans.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/render/compose.h"
#include "lsmap/render/font.h"
#include "test_font.h"

namespace lsmap {
namespace {

int ink(const Image& im, Rgb background) {
  int n = 0;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) n += im.at(x, y) != background;
  }
  return n;
}

TEST(Text, GlyphsMakeInkWithinTheirBox) {
  const auto font = test::dejavu();
  EXPECT_NE(font->name().find("DejaVu Sans"), std::string::npos);
  const Rgb white{255, 255, 255};
  Image im(200, 60, white);
  font->draw(im, 10, 10, "M1' 0.0123", {0, 0, 0}, 20);
  const int n = ink(im, white);
  EXPECT_GT(n, 150);
  // All ink lies in the text's box: x in [10, 10 + width], y in [10, 10 + line height].
  const int w = font->text_width("M1' 0.0123", 20), h = font->line_height(20);
  int outside = 0, darkest = 255;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) {
      if (im.at(x, y) == white) continue;
      darkest = std::min<int>(darkest, im.at(x, y).r);
      outside += x < 10 || x > 10 + w + 1 || y < 10 || y > 10 + h;
    }
  }
  EXPECT_EQ(outside, 0);
  EXPECT_LT(darkest, 40) << "stems are fully covered";
  // Anti-aliased: some pixels are partly covered.
  int grey = 0;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) grey += im.at(x, y).r > 40 && im.at(x, y).r < 215;
  }
  EXPECT_GT(grey, 20);
}

TEST(Text, SizesScale) {
  const auto font = test::dejavu();
  EXPECT_EQ(font->text_width("", 20), 0);
  const int w10 = font->text_width("approximation", 10),
            w20 = font->text_width("approximation", 20);
  EXPECT_GT(w10, 30);
  EXPECT_NEAR(w20, 2 * w10, 0.1 * w20);
  EXPECT_GT(font->text_width("WWW", 16), font->text_width("iii", 16));
  EXPECT_GE(font->line_height(20), 20);
  EXPECT_LT(font->line_height(20), 30);
  EXPECT_GT(font->ascender(20), 10);
  // Clipped at the image border: no crash, some ink.
  Image im(20, 10, {255, 255, 255});
  font->draw(im, -5, -5, "Clipped text", {0, 0, 0}, 16);
  EXPECT_GT(ink(im, {255, 255, 255}), 0);
}

TEST(Text, Utf8AndBadFonts) {
  EXPECT_EQ(decode_utf8("a\xE2\x88\x9A"), (std::vector<char32_t>{U'a', U'\u221A'}));
  EXPECT_EQ(decode_utf8("\xC3"), std::vector<char32_t>{0xFFFD});
  EXPECT_EQ(decode_utf8("\xFFz"), (std::vector<char32_t>{0xFFFD, U'z'}));
  // A non-ASCII glyph DejaVu has draws ink, like ASCII.
  Image im(40, 30, {255, 255, 255});
  test::dejavu()->draw(im, 2, 2, "\xE2\x88\x9A", {0, 0, 0}, 20);  // the square-root sign
  EXPECT_GT(ink(im, {255, 255, 255}), 20);
  EXPECT_THROW(Font::from_bytes({}, "empty.ttf"), InputError);
  EXPECT_THROW(Font::from_bytes({'n', 'o', 't', ' ', 'a', ' ', 'f', 'o', 'n', 't'}, "x.ttf"),
               InputError);
  ComposeOptions o;
  Image any(10, 10);
  EXPECT_THROW(draw_text_centered(any, 5, 0, "x", 10, o), UsageError);
}

}  // namespace
}  // namespace lsmap
