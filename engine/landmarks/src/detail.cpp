#include "detail.h"

#include <charconv>

#include "lsmap/core/error.h"

namespace lsmap::landmarks_detail {

void check_index_base(Index base, const char* function) {
  if (base != 0 && base != 1) {
    throw UsageError(std::string(function) + ": index_base must be 0 or 1, got " +
                     std::to_string(base));
  }
}

std::string mesh_label(const char* which, const Mesh& mesh) {
  std::string out = which;
  if (!mesh.source().empty()) out += " (" + mesh.source() + ")";
  return out;
}

std::string format_double(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string format_vec(const Vec3& v) {
  return "(" + format_double(v[0]) + ", " + format_double(v[1]) + ", " + format_double(v[2]) + ")";
}

std::string quote(std::string_view text) {
  constexpr std::size_t max_length = 40;
  std::string out = "\"";
  if (text.size() > max_length) {
    out += text.substr(0, max_length);
    out += "...";
  } else {
    out += text;
  }
  out += '"';
  return out;
}

std::string_view trim(std::string_view text) {
  constexpr std::string_view blanks = " \t\r\n\v\f";
  const std::size_t first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(blanks);
  return text.substr(first, last - first + 1);
}

}  // namespace lsmap::landmarks_detail
