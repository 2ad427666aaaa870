#pragma once
/// @file image.h
/// An 8-bit RGB raster image, the output of every renderer and composer.

#include <cstdint>
#include <vector>

namespace lsmap {

/// One 8-bit RGB pixel.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb& a, const Rgb& c) {
    return a.r == c.r && a.g == c.g && a.b == c.b;
  }
  friend bool operator!=(const Rgb& a, const Rgb& c) { return !(a == c); }
};

/// An RGB8 image of width x height pixels, stored row by row from the top,
/// three bytes (r, g, b) per pixel.
class Image {
 public:
  Image() = default;
  /// A width x height image filled with `fill`. Throws UsageError for a
  /// negative size or one over 32768 pixels per side.
  Image(int width, int height, Rgb fill = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return width_ == 0 || height_ == 0; }

  /// The pixel at column x, row y (no bounds check beyond an assert).
  Rgb at(int x, int y) const;
  /// Sets the pixel at column x, row y; coordinates outside the image are ignored.
  void set(int x, int y, Rgb c);
  /// True if (x, y) is inside the image.
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  /// The raw bytes: height rows of width * 3 bytes.
  const std::vector<std::uint8_t>& data() const { return data_; }
  std::vector<std::uint8_t>& data() { return data_; }

  /// Fills the rectangle [x, x + w) x [y, y + h), clipped to the image.
  void fill_rect(int x, int y, int w, int h, Rgb c);
  /// Copies `src` with its top-left corner at (x, y), clipped to this image.
  void blit(const Image& src, int x, int y);

  friend bool operator==(const Image& a, const Image& b) {
    return a.width_ == b.width_ && a.height_ == b.height_ && a.data_ == b.data_;
  }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> data_;
};

}  // namespace lsmap
