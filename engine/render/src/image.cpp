#include "lsmap/render/image.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

Image::Image(int width, int height, Rgb fill) {
  constexpr int kMaxSide = 32768;
  if (width < 0 || height < 0 || width > kMaxSide || height > kMaxSide) {
    throw UsageError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected 0 to " + std::to_string(kMaxSide) + " pixels per side");
  }
  width_ = width;
  height_ = height;
  data_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
  for (size_t i = 0; i < data_.size(); i += 3) {
    data_[i] = fill.r;
    data_[i + 1] = fill.g;
    data_[i + 2] = fill.b;
  }
}

Rgb Image::at(int x, int y) const {
  assert(contains(x, y));
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width_) + x) * 3;
  return {data_[i], data_[i + 1], data_[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (!contains(x, y)) return;
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width_) + x) * 3;
  data_[i] = c.r;
  data_[i + 1] = c.g;
  data_[i + 2] = c.b;
}

void Image::fill_rect(int x, int y, int w, int h, Rgb c) {
  const int x0 = std::max(x, 0), y0 = std::max(y, 0);
  const int x1 = std::min(x + w, width_), y1 = std::min(y + h, height_);
  for (int j = y0; j < y1; ++j) {
    for (int i = x0; i < x1; ++i) set(i, j, c);
  }
}

void Image::blit(const Image& src, int x, int y) {
  const int i0 = std::max(0, -x), j0 = std::max(0, -y);
  const int i1 = std::min(src.width(), width_ - x), j1 = std::min(src.height(), height_ - y);
  if (i1 <= i0) return;
  for (int j = j0; j < j1; ++j) {
    const auto* from = src.data_.data() + (static_cast<size_t>(j) * src.width_ + i0) * 3;
    auto* to = data_.data() + (static_cast<size_t>(j + y) * width_ + (i0 + x)) * 3;
    std::copy(from, from + static_cast<size_t>(i1 - i0) * 3, to);
  }
}

}  // namespace lsmap
