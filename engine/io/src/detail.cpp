#include "detail.h"

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <utility>

#include "lsmap/io/atomic_file.h"
#include "lsmap/io/input_file.h"

namespace lsmap {

std::uintmax_t require_regular_file(const std::string& path, const std::string& expected) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw_input_error(path, "", std::string("cannot open file (") + std::strerror(errno) + ")");
  }
  const auto kind = [&]() -> const char* {
    if (S_ISDIR(st.st_mode)) return "a directory";
    if (S_ISFIFO(st.st_mode)) return "a FIFO (named pipe)";
    if (S_ISCHR(st.st_mode)) return "a character device";
    if (S_ISBLK(st.st_mode)) return "a block device";
    if (S_ISSOCK(st.st_mode)) return "a socket";
    return "not a regular file";
  };
  if (S_ISDIR(st.st_mode)) throw_input_error(path, "", "is a directory; expected " + expected);
  if (!S_ISREG(st.st_mode)) {
    throw_input_error(path, "",
                      std::string("is ") + kind() + ", not a regular file; expected " + expected);
  }
  note_input_file(path);
  return static_cast<std::uintmax_t>(st.st_size);
}

namespace {
std::mutex g_inputs_mutex;
std::set<std::pair<dev_t, ino_t>> g_inputs;
std::atomic<bool> g_tracking{false};
}  // namespace

void set_input_tracking(bool on) { g_tracking = on; }

void note_input_file(const std::string& path) {
  if (!g_tracking) return;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;
  const std::lock_guard<std::mutex> lock(g_inputs_mutex);
  g_inputs.emplace(st.st_dev, st.st_ino);
}

bool is_input_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  const std::lock_guard<std::mutex> lock(g_inputs_mutex);
  return g_inputs.count({st.st_dev, st.st_ino}) > 0;
}

void refuse_output_over_input(const std::string& path) {
  if (is_input_file(path)) {
    throw UsageError(error_message(shown_output_path(path), "",
                                   "is also an input of this run; expected an output path that "
                                   "is not an input (writing it would replace the input)"));
  }
}

}  // namespace lsmap

namespace lsmap::io_detail {

std::string read_whole_file(const std::string& path) {
  require_regular_file(path, "a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw_input_error(path, "", std::string("cannot open file (") + std::strerror(errno) + ")");
  }
  std::string data;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw_input_error(path, "", "cannot read file (not a regular file?)");
  data.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(data.data(), size)) throw_input_error(path, "", "cannot read file");
  if (data.empty()) throw_input_error(path, "", "file is empty; expected a mesh");
  return data;
}

std::string line_label(std::size_t line) { return "line " + std::to_string(line); }

void reject_nul(std::string_view text, const std::string& path, const char* format) {
  const std::size_t at = text.find('\0');
  if (at == std::string_view::npos) return;
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(
                                   text.begin(), text.begin() + static_cast<long>(at), '\n'));
  throw_input_error(path, line_label(line),
                    std::string("a NUL byte (e.g. inside a number); expected ") + format + " text");
}

bool LineReader::next(std::string_view& line) {
  // A UTF-8 byte order mark (what some Windows editors write) is not part of line 1.
  if (pos_ == 0 && text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  if (pos_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line = text_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++line_;
  return true;
}

namespace {
// '\0' is not a separator: "1.5\0" + "7" must not read as the number 1.5 and a 7.
inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
}  // namespace

void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && is_space(line[i])) ++i;
    if (i >= n) break;
    std::size_t j = i;
    while (j < n && !is_space(line[j])) ++j;
    tokens.push_back(line.substr(i, j - i));
    i = j;
  }
}

namespace {

// For a token from_chars calls out of range: +1 if its decimal order of
// magnitude is >= 0 (an overflow), -1 if below (an underflow to zero), 0 if the
// token is not a plain decimal number. Locale-free, and safe for exponents of
// any length (they saturate).
int out_of_range_direction(std::string_view t) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  long long int_digits = 0, leading_fraction_zeros = 0;
  bool nonzero = false, any = false;
  for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
    any = true;
    if (t[i] != '0') nonzero = true;
    if (nonzero) ++int_digits;
  }
  if (i < t.size() && t[i] == '.') {
    for (++i; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
      any = true;
      if (!nonzero && t[i] == '0') ++leading_fraction_zeros;
      if (t[i] != '0') nonzero = true;
    }
  }
  if (!any || !nonzero) return 0;
  long long exponent = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    const bool negative = i < t.size() && t[i] == '-';
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    if (i >= t.size()) return 0;
    for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
      exponent = std::min(exponent * 10 + (t[i] - '0'), 1000000000LL);
    }
    if (negative) exponent = -exponent;
  }
  if (i != t.size()) return 0;
  const long long order =
      int_digits > 0 ? int_digits - 1 + exponent : exponent - leading_fraction_zeros - 1;
  return order >= 0 ? 1 : -1;
}

}  // namespace

bool parse_double(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const char* first = token.data();
  const char* last = first + token.size();
  const auto result = std::from_chars(first, last, value, std::chars_format::general);
  if (result.ec == std::errc::result_out_of_range && result.ptr == last &&
      out_of_range_direction(token) < 0) {
    value = token[0] == '-' ? -0.0 : 0.0;  // below the smallest subnormal
    return true;
  }
  return result.ec == std::errc() && result.ptr == last;
}

bool overflows_double(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  double value = 0;
  const auto result =
      std::from_chars(token.data(), token.data() + token.size(), value, std::chars_format::general);
  return result.ec == std::errc::result_out_of_range && out_of_range_direction(token) > 0;
}

std::string out_of_range_message(std::string_view token) {
  constexpr std::size_t shown = 40;
  std::string out = "'" + std::string(token.substr(0, shown));
  if (token.size() > shown)
    out += "...' (" + std::to_string(token.size()) + " characters)";
  else
    out += "'";
  return out + " is beyond the range of double (largest magnitude about 1.8e308)";
}

bool parse_int(std::string_view token, std::int64_t& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const char* first = token.data();
  const char* last = first + token.size();
  const auto result = std::from_chars(first, last, value);
  return result.ec == std::errc() && result.ptr == last;
}

bool looks_integral(std::string_view token) {
  for (const char c : token) {
    if (!(c >= '0' && c <= '9') && c != '-' && c != '+') return false;
  }
  return !token.empty();
}

void append_double(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_real(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  const std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  out += text;
  if (text.find_first_of(".eEn") == std::string_view::npos) out += ".0";
}

void append_int(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void fan_triangulate(const Index* polygon, std::size_t n, std::vector<Index>& triangles,
                     MeshReadInfo& info) {
  for (std::size_t i = 1; i + 1 < n; ++i) {
    triangles.push_back(polygon[0]);
    triangles.push_back(polygon[i]);
    triangles.push_back(polygon[i + 1]);
  }
  if (n > 3) ++info.fan_triangulated_polygons;
}

Triangles to_triangles(const std::vector<Index>& flat) {
  Triangles t(static_cast<Eigen::Index>(flat.size() / 3), 3);
  if (!flat.empty()) std::memcpy(t.data(), flat.data(), flat.size() * sizeof(Index));
  return t;
}

Points to_points(const std::vector<double>& flat) {
  Points p(static_cast<Eigen::Index>(flat.size() / 3), 3);
  if (!flat.empty()) std::memcpy(p.data(), flat.data(), flat.size() * sizeof(double));
  return p;
}

Mesh finish_mesh(Points vertices, Triangles faces, VertexAttributes attributes,
                 CornerUVs corner_uvs, const std::string& path, MeshReadInfo& info,
                 MeshReadInfo* out) {
  if (vertices.rows() == 0) throw_input_error(path, "", "no vertices; expected a mesh");
  std::vector<char> used(static_cast<std::size_t>(vertices.rows()), 0);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const Index i = faces(f, c);
      if (i >= 0 && i < vertices.rows()) used[static_cast<std::size_t>(i)] = 1;
    }
  }
  Index unused = 0;
  for (const char u : used) unused += u ? 0 : 1;
  info.unreferenced_vertices = unused;
  Mesh mesh(std::move(vertices), std::move(faces), std::move(attributes), std::move(corner_uvs),
            path);
  if (out) *out = std::move(info);
  return mesh;
}

}  // namespace lsmap::io_detail
