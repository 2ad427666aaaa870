// OFF reader: OFF, COFF, NOFF, STOFF and their combinations ([ST][C][N]OFF).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "detail.h"

namespace lsmap {
namespace {

using io_detail::line_label;

/// Content lines of an OFF file: '#' comments stripped, blank lines skipped.
class OffLines {
 public:
  explicit OffLines(std::string_view data) : lines_(data) {}
  bool next(std::vector<std::string_view>& tokens) {
    std::string_view line;
    while (lines_.next(line)) {
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      io_detail::split_tokens(line, tokens);
      if (!tokens.empty()) return true;
    }
    tokens.clear();
    return false;
  }
  std::size_t line() const { return lines_.line_number(); }
  std::size_t remaining() const { return lines_.remaining(); }

 private:
  io_detail::LineReader lines_;
};

struct OffHeader {
  bool texcoords = false, colors = false, normals = false, keyword = true;
};

bool parse_keyword(std::string_view word, OffHeader& h) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  std::string_view prefix = word.substr(0, word.size() - 3);
  if (prefix.substr(0, 2) == "ST") {
    h.texcoords = true;
    prefix.remove_prefix(2);
  }
  if (!prefix.empty() && prefix[0] == 'C') {
    h.colors = true;
    prefix.remove_prefix(1);
  }
  if (!prefix.empty() && prefix[0] == 'N') {
    h.normals = true;
    prefix.remove_prefix(1);
  }
  return prefix.empty() || prefix == "4" || prefix == "n" || prefix == "4n";
}

double real_at(const std::vector<std::string_view>& tokens, std::size_t k, const std::string& path,
               std::size_t line, const std::string& element, const char* what) {
  double x = 0;
  if (!io_detail::parse_double(tokens[k], x)) {
    if (io_detail::overflows_double(tokens[k])) {
      throw_input_error(path, line_label(line) + ": " + element,
                        io_detail::out_of_range_message(tokens[k]) + "; expected " + what);
    }
    throw_input_error(
        path, line_label(line) + ": " + element,
        std::string("'") + std::string(tokens[k]) + "' is not a number; expected " + what);
  }
  if (!std::isfinite(x)) {
    throw_input_error(path, line_label(line) + ": " + element,
                      std::string(what) + " '" + std::string(tokens[k]) +
                          "' is not finite; expected a finite number");
  }
  return x;
}

}  // namespace

Mesh read_off(const std::string& path, MeshReadInfo* info_out) {
  const std::string data = io_detail::read_whole_file(path);
  io_detail::reject_nul(data, path, "OFF");
  MeshReadInfo info;
  info.format = "off";
  OffLines lines(data);
  std::vector<std::string_view> tokens;
  if (!lines.next(tokens)) throw_input_error(path, "", "no content; expected an OFF header");

  OffHeader h;
  std::size_t first_count = 1;
  if (!parse_keyword(tokens[0], h)) {
    std::int64_t probe = 0;
    if (!io_detail::parse_int(tokens[0], probe)) {
      throw_input_error(path, line_label(lines.line()),
                        "'" + std::string(tokens[0]) +
                            "' is not an OFF header; expected OFF, COFF, NOFF, STOFF or "
                            "CNOFF");
    }
    h.keyword = false;
    first_count = 0;
    info.notes.push_back("no OFF keyword; read as plain OFF");
  }
  if (h.keyword && tokens[0].size() > 3) {
    const std::string_view w = tokens[0];
    if (w.find('4') != std::string_view::npos || w[w.size() - 4] == 'n') {
      throw_input_error(path, line_label(lines.line()),
                        "'" + std::string(w) +
                            "' (4D or n-dimensional OFF) is not supported; "
                            "expected 3D OFF");
    }
  }
  if (tokens.size() > first_count && tokens[first_count] == "BINARY") {
    throw_input_error(path, line_label(lines.line()),
                      "binary OFF is not supported; expected ASCII OFF");
  }
  if (tokens.size() <= first_count) {
    if (!lines.next(tokens)) {
      throw_input_error(path, line_label(lines.line()),
                        "unexpected end of file; expected the counts 'vertices faces edges'");
    }
    first_count = 0;
  }
  if (tokens.size() < first_count + 2) {
    throw_input_error(path, line_label(lines.line()),
                      "expected the counts 'vertices faces [edges]'");
  }
  std::int64_t nv = 0, nf = 0;
  if (!io_detail::parse_int(tokens[first_count], nv) ||
      !io_detail::parse_int(tokens[first_count + 1], nf) || nv < 0 || nf < 0) {
    throw_input_error(path, line_label(lines.line()),
                      "bad counts '" + std::string(tokens[first_count]) + " " +
                          std::string(tokens[first_count + 1]) +
                          "'; expected non-negative integers 'vertices faces [edges]'");
  }
  if (nv > INT32_MAX || nf > INT32_MAX) {
    throw_input_error(
        path, line_label(lines.line()),
        "counts " + std::to_string(nv) + " " + std::to_string(nf) + " exceed 32-bit indices");
  }
  // Never allocate for more lines than the file can hold (each takes at least 2 bytes);
  // a short file fails at the first missing line instead.
  const std::size_t max_lines = lines.remaining() / 2 + 1;
  auto capped = [&](std::int64_t n) {
    return std::min<std::size_t>(static_cast<std::size_t>(n), max_lines);
  };

  std::vector<double> positions, normals, colors, uvs;
  positions.reserve(3 * capped(nv));
  std::size_t color_channels = 0;
  bool integral_colors = true, extra_noted = false;
  for (std::int64_t i = 0; i < nv; ++i) {
    const std::string element = "vertex " + std::to_string(i);
    if (!lines.next(tokens)) {
      throw_input_error(path, line_label(lines.line()) + ": " + element,
                        "unexpected end of file; expected " + std::to_string(nv) + " vertex lines");
    }
    const std::size_t ln = lines.line();
    const std::size_t fixed = 3 + (h.normals ? 3 : 0) + (h.texcoords ? 2 : 0);
    if (tokens.size() < fixed + (h.colors ? 3 : 0)) {
      throw_input_error(path, line_label(ln) + ": " + element,
                        "has " + std::to_string(tokens.size()) + " values; expected " +
                            std::to_string(fixed + (h.colors ? 3 : 0)));
    }
    std::size_t k = 0;
    for (int a = 0; a < 3; ++a)
      positions.push_back(real_at(tokens, k++, path, ln, element, "a coordinate"));
    if (h.normals) {
      for (int a = 0; a < 3; ++a)
        normals.push_back(real_at(tokens, k++, path, ln, element, "a normal component"));
    }
    const std::size_t extra = tokens.size() - fixed;
    if (h.colors) {
      if (color_channels == 0) {
        if (extra != 3 && extra != 4) {
          throw_input_error(path, line_label(ln) + ": " + element,
                            "has " + std::to_string(extra) + " colour values; expected 3 or 4");
        }
        color_channels = extra;
      } else if (extra != color_channels) {
        throw_input_error(path, line_label(ln) + ": " + element,
                          "has " + std::to_string(extra) + " colour values; expected " +
                              std::to_string(color_channels) + " like the first vertex");
      }
      for (std::size_t a = 0; a < color_channels; ++a, ++k) {
        integral_colors = integral_colors && io_detail::looks_integral(tokens[k]);
        colors.push_back(real_at(tokens, k, path, ln, element, "a colour component"));
      }
    } else if (extra > 0 && !extra_noted) {
      info.notes.push_back(line_label(ln) + ": extra values on vertex lines ignored");
      extra_noted = true;
    }
    if (h.texcoords) {
      for (int a = 0; a < 2; ++a)
        uvs.push_back(real_at(tokens, k++, path, ln, element, "a texture coordinate"));
    }
  }

  std::vector<Index> triangles;
  triangles.reserve(3 * capped(nf));
  std::vector<Index> polygon;
  bool face_colors_noted = false;
  for (std::int64_t f = 0; f < nf; ++f) {
    const std::string element = "face " + std::to_string(f);
    if (!lines.next(tokens)) {
      throw_input_error(path, line_label(lines.line()) + ": " + element,
                        "unexpected end of file; expected " + std::to_string(nf) + " face lines");
    }
    const std::size_t ln = lines.line();
    std::int64_t n = 0;
    if (!io_detail::parse_int(tokens[0], n)) {
      throw_input_error(
          path, line_label(ln) + ": " + element,
          "'" + std::string(tokens[0]) + "' is not a vertex count; expected an integer");
    }
    if (n < 3) {
      throw_input_error(path, line_label(ln) + ": " + element,
                        "has " + std::to_string(n) + " vertices; expected at least 3");
    }
    if (tokens.size() < static_cast<std::size_t>(n) + 1) {
      throw_input_error(
          path, line_label(ln) + ": " + element,
          "has " + std::to_string(tokens.size() - 1) + " indices; expected " + std::to_string(n));
    }
    polygon.clear();
    for (std::int64_t c = 1; c <= n; ++c) {
      std::int64_t idx = 0;
      if (!io_detail::parse_int(tokens[static_cast<std::size_t>(c)], idx)) {
        throw_input_error(path, line_label(ln) + ": " + element,
                          "'" + std::string(tokens[static_cast<std::size_t>(c)]) +
                              "' is not a vertex index; expected an integer");
      }
      if (idx < 0 || idx >= nv) {
        throw_input_error(path, line_label(ln) + ": " + element,
                          "vertex index " + std::to_string(idx) + " out of range; expected 0.." +
                              std::to_string(nv - 1));
      }
      polygon.push_back(static_cast<Index>(idx));
    }
    if (tokens.size() > static_cast<std::size_t>(n) + 1 && !face_colors_noted) {
      info.notes.push_back("per-face colours ignored");
      face_colors_noted = true;
    }
    io_detail::fan_triangulate(polygon.data(), polygon.size(), triangles, info);
  }
  info.file_faces = static_cast<Index>(nf);
  // Records beyond the header's counts are an error, not dropped: a header that
  // undercounts means a broken writer, and the faces it would lose are the mesh's.
  if (lines.next(tokens)) {
    throw_input_error(path, line_label(lines.line()),
                      "data after the " + std::to_string(nv) + " vertices and " +
                          std::to_string(nf) +
                          " faces the header declares; expected the end of the file (or a "
                          "header that counts every record)");
  }

  VertexAttributes attributes;
  if (h.normals) attributes.normals = io_detail::to_points(normals);
  if (h.colors && nv > 0) {
    attributes.colors =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            colors.data(), nv, static_cast<Eigen::Index>(color_channels));
    if (integral_colors) attributes.colors /= 255.0;
  }
  if (h.texcoords && nv > 0) {
    attributes.uvs = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
        uvs.data(), nv, 2);
  }
  return io_detail::finish_mesh(io_detail::to_points(positions), io_detail::to_triangles(triangles),
                                std::move(attributes), {}, path, info, info_out);
}

}  // namespace lsmap
