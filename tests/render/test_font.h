#pragma once
// The font the render tests draw text with: DejaVu Sans from Debian's
// fonts-dejavu-core (scripts/setup.sh installs it), read as lsmap's tools do.
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lsmap/render/font.h"

namespace lsmap::test {

inline std::shared_ptr<const Font> dejavu() {
  static const std::shared_ptr<const Font> font = [] {
    const std::string path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw std::runtime_error(path + " missing: install fonts-dejavu-core (scripts/setup.sh)");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    return Font::from_bytes(std::move(bytes), path);
  }();
  return font;
}

}  // namespace lsmap::test
