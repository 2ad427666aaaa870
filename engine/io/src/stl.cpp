// STL reader (ascii and binary). STL is a triangle soup: corners with exactly the
// same position are welded into one vertex, in first-occurrence order.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "detail.h"

namespace lsmap {
namespace {

using io_detail::line_label;

struct KeyHash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (const std::uint64_t v : k) {
      h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

/// Welds exact duplicate positions in first-occurrence order.
class Welder {
 public:
  Index add(double x, double y, double z) {
    std::array<std::uint64_t, 3> key{};
    const double p[3] = {x + 0.0, y + 0.0, z + 0.0};  // -0.0 + 0.0 == +0.0
    for (int a = 0; a < 3; ++a) std::memcpy(&key[static_cast<std::size_t>(a)], &p[a], 8);
    const auto [it, inserted] = map_.emplace(key, static_cast<Index>(positions_.size() / 3));
    if (inserted) positions_.insert(positions_.end(), p, p + 3);
    ++corners_;
    return it->second;
  }
  std::vector<double>& positions() { return positions_; }
  Index welded() const { return static_cast<Index>(corners_ - positions_.size() / 3); }

 private:
  std::unordered_map<std::array<std::uint64_t, 3>, Index, KeyHash> map_;
  std::vector<double> positions_;
  std::size_t corners_ = 0;
};

/// Bytes of a UTF-8 byte order mark at the start of `data` (3 or 0).
std::size_t bom_size(const std::string& data) {
  return data.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
}

bool looks_ascii(const std::string& data) {
  std::size_t i = bom_size(data);
  while (i < data.size() &&
         (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n'))
    ++i;
  if (data.compare(i, 5, "solid") != 0) return false;
  // Some binary files start with "solid" too: an ascii file has no NUL in its first bytes.
  const std::size_t probe = std::min<std::size_t>(data.size(), 512);
  return std::memchr(data.data(), '\0', probe) == nullptr;
}

void read_binary(const std::string& data, const std::string& path, Welder& welder,
                 std::vector<Index>& triangles, MeshReadInfo& info) {
  if (data.size() < 84) {
    throw_input_error(path, "header",
                      "file has " + std::to_string(data.size()) +
                          " bytes; expected an ascii STL ('solid ...') or a binary STL with an "
                          "84-byte header");
  }
  std::uint32_t count = 0;
  const unsigned char* b = reinterpret_cast<const unsigned char*>(data.data()) + 80;
  count = static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
          (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
  const std::uint64_t expected = 84 + 50ULL * count;
  if (data.size() < expected) {
    const std::uint64_t complete = (data.size() - 84) / 50;
    throw_input_error(path, "triangle " + std::to_string(complete),
                      "unexpected end of file; the header declares " + std::to_string(count) +
                          " triangles (" + std::to_string(expected) + " bytes), the file has " +
                          std::to_string(data.size()) + " bytes");
  }
  if (data.size() > expected) {
    info.notes.push_back(std::to_string(data.size() - expected) +
                         " bytes after the last triangle ignored");
  }
  if (count > static_cast<std::uint32_t>(INT32_MAX / 3)) {
    throw_input_error(path, "header", "too many triangles for 32-bit indices");
  }
  triangles.reserve(3ULL * count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const unsigned char* rec = reinterpret_cast<const unsigned char*>(data.data()) + 84 + 50ULL * t;
    for (int c = 0; c < 3; ++c) {
      double p[3];
      for (int a = 0; a < 3; ++a) {
        const unsigned char* q = rec + 12 + 12 * c + 4 * a;
        const std::uint32_t bits =
            static_cast<std::uint32_t>(q[0]) | (static_cast<std::uint32_t>(q[1]) << 8) |
            (static_cast<std::uint32_t>(q[2]) << 16) | (static_cast<std::uint32_t>(q[3]) << 24);
        float f;
        std::memcpy(&f, &bits, 4);
        p[a] = static_cast<double>(f);
        if (!std::isfinite(p[a])) {
          throw_input_error(path, "triangle " + std::to_string(t),
                            "vertex coordinates are not finite; expected finite numbers");
        }
      }
      triangles.push_back(welder.add(p[0], p[1], p[2]));
    }
  }
  info.file_faces = static_cast<Index>(count);
}

/// Token reader over ascii STL that tracks line numbers.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  bool next(std::string_view& token) {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  std::size_t line() const { return line_; }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  }
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

void read_ascii(const std::string& data, const std::string& path, Welder& welder,
                std::vector<Index>& triangles, MeshReadInfo& info) {
  io_detail::reject_nul(data, path, "ascii STL");
  Tokens tokens(std::string_view(data).substr(bom_size(data)));
  std::string_view tok;
  Index facet = 0;
  auto expect = [&](const char* word) {
    if (!tokens.next(tok)) {
      throw_input_error(path, line_label(tokens.line()) + ": facet " + std::to_string(facet),
                        std::string("unexpected end of file; expected '") + word + "'");
    }
    if (tok != word) {
      throw_input_error(path, line_label(tokens.line()) + ": facet " + std::to_string(facet),
                        "found '" + std::string(tok.substr(0, 40)) + "'; expected '" + word + "'");
    }
  };
  auto real = [&](const char* what) {
    double x = 0;
    const bool found = tokens.next(tok);
    if (found && !io_detail::parse_double(tok, x) && io_detail::overflows_double(tok)) {
      throw_input_error(path, line_label(tokens.line()) + ": facet " + std::to_string(facet),
                        std::string(what) + ": " + io_detail::out_of_range_message(tok) +
                            "; expected a finite number");
    }
    if (!found || !io_detail::parse_double(tok, x) || !std::isfinite(x)) {
      throw_input_error(path, line_label(tokens.line()) + ": facet " + std::to_string(facet),
                        std::string("expected a finite number (") + what + ")");
    }
    return x;
  };
  std::vector<Index> polygon;
  bool in_solid = false;
  while (tokens.next(tok)) {
    if (tok == "solid") {
      tokens.skip_line();
      in_solid = true;
      continue;
    }
    if (tok == "endsolid") {
      tokens.skip_line();
      in_solid = false;
      continue;
    }
    if (tok != "facet" || !in_solid) {
      throw_input_error(path, line_label(tokens.line()) + ": facet " + std::to_string(facet),
                        "found '" + std::string(tok.substr(0, 40)) + "'; expected '" +
                            (in_solid ? "facet' or 'endsolid'" : "solid'"));
    }
    expect("normal");
    for (int a = 0; a < 3; ++a) real("facet normal");
    expect("outer");
    expect("loop");
    polygon.clear();
    while (tokens.next(tok) && tok == "vertex") {
      const double x = real("vertex x"), y = real("vertex y"), z = real("vertex z");
      polygon.push_back(welder.add(x, y, z));
    }
    if (tok != "endloop") {
      throw_input_error(path, line_label(tokens.line()) + ": facet " + std::to_string(facet),
                        "expected 'vertex' or 'endloop'");
    }
    if (polygon.size() < 3) {
      throw_input_error(path, line_label(tokens.line()) + ": facet " + std::to_string(facet),
                        "has " + std::to_string(polygon.size()) + " vertices; expected at least 3");
    }
    expect("endfacet");
    io_detail::fan_triangulate(polygon.data(), polygon.size(), triangles, info);
    ++facet;
  }
  if (in_solid) info.notes.push_back("missing 'endsolid' at the end of the file");
  info.file_faces = facet;
}

}  // namespace

Mesh read_stl(const std::string& path, MeshReadInfo* info_out) {
  const std::string data = io_detail::read_whole_file(path);
  MeshReadInfo info;
  Welder welder;
  std::vector<Index> triangles;
  bool binary = true;
  if (data.size() >= 84) {
    const unsigned char* b = reinterpret_cast<const unsigned char*>(data.data()) + 80;
    const std::uint64_t count =
        static_cast<std::uint64_t>(b[0]) | (static_cast<std::uint64_t>(b[1]) << 8) |
        (static_cast<std::uint64_t>(b[2]) << 16) | (static_cast<std::uint64_t>(b[3]) << 24);
    binary = data.size() == 84 + 50 * count || !looks_ascii(data);
  } else {
    binary = !looks_ascii(data);
  }
  if (binary) {
    info.format = "stl-binary";
    read_binary(data, path, welder, triangles, info);
  } else {
    info.format = "stl-ascii";
    read_ascii(data, path, welder, triangles, info);
  }
  info.welded_vertices = welder.welded();
  if (info.welded_vertices > 0) {
    info.notes.push_back(std::to_string(info.welded_vertices) +
                         " duplicate corner positions welded");
  }
  return io_detail::finish_mesh(io_detail::to_points(welder.positions()),
                                io_detail::to_triangles(triangles), {}, {}, path, info, info_out);
}

}  // namespace lsmap
