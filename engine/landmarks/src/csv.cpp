// CSV landmark files: `i,j` vertex pairs, optional leading count (`.cons`).

#include <charconv>
#include <istream>
#include <limits>
#include <ostream>

#include "detail.h"
#include "lsmap/core/error.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {

using landmarks_detail::quote;
using landmarks_detail::trim;

namespace {

// Splits a data line into values: commas and/or blanks separate them; a comma
// with nothing on one side of it is an error (an empty field).
std::vector<std::string_view> split_fields(std::string_view line, const std::string& source,
                                           const std::string& element) {
  std::vector<std::string_view> tokens;
  std::size_t start = 0;
  const bool has_comma = line.find(',') != std::string_view::npos;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view field = trim(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (field.empty() && has_comma) {
      throw_input_error(source, element, "empty value between commas; expected \"i,j\"");
    }
    std::size_t pos = 0;
    while (pos < field.size()) {
      const std::size_t first = field.find_first_not_of(" \t\v\f\r", pos);
      if (first == std::string_view::npos) break;
      const std::size_t last = field.find_first_of(" \t\v\f\r", first);
      tokens.push_back(field.substr(
          first, last == std::string_view::npos ? std::string_view::npos : last - first));
      pos = last == std::string_view::npos ? field.size() : last;
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return tokens;
}

// A non-negative integer token; `what` names it in messages.
long long parse_integer(std::string_view token, const std::string& source,
                        const std::string& element, const char* what) {
  long long value = 0;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec == std::errc::result_out_of_range) {
    throw_input_error(source, element, std::string(what) + " " + quote(token) + " is too large");
  }
  if (result.ec != std::errc() || result.ptr != token.data() + token.size()) {
    throw_input_error(source, element,
                      quote(token) + " is not a " + what + " (expected a non-negative integer)");
  }
  if (value < 0) {
    throw_input_error(source, element,
                      std::string(what) + " " + quote(token) + " is negative (expected >= 0)");
  }
  return value;
}

Index vertex_index(std::string_view token, Index index_base, const std::string& source,
                   const std::string& element) {
  const long long value = parse_integer(token, source, element, "vertex index");
  if (value < index_base) {
    throw_input_error(
        source, element,
        "vertex index " + std::string(token) + " is below the index base " +
            std::to_string(index_base) + " (indices start at " + std::to_string(index_base) + ")" +
            (value == 0 && index_base == 1 ? ": the file looks 0-based: drop --index-base 1" : ""));
  }
  if (value - index_base > std::numeric_limits<Index>::max()) {
    throw_input_error(source, element, "vertex index " + std::string(token) + " is too large");
  }
  return static_cast<Index>(value - index_base);
}

}  // namespace

RawLandmarks read_landmarks_csv(std::istream& in, const std::string& source, Index index_base) {
  landmarks_detail::check_index_base(index_base, "read_landmarks_csv");
  RawLandmarks out;
  std::string line;
  Index line_number = 0;
  bool seen_data = false;
  long long count = -1;
  std::string count_element;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string element = "line " + std::to_string(line_number);
    std::string_view text = line;
    // A UTF-8 byte order mark (Windows editors write one) is not part of line 1.
    if (line_number == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    if (const std::size_t hash = text.find('#'); hash != std::string_view::npos) {
      text = text.substr(0, hash);
    }
    text = trim(text);
    if (text.empty()) continue;
    const std::vector<std::string_view> tokens = split_fields(text, source, element);
    if (!seen_data && tokens.size() == 1) {
      count = parse_integer(tokens[0], source, element, "pair count");
      count_element = element;
      seen_data = true;
      continue;
    }
    seen_data = true;
    if (tokens.size() != 2) {
      throw_input_error(source, element,
                        "expected two vertex indices \"i,j\", found " +
                            std::to_string(tokens.size()) +
                            (tokens.size() == 1 ? " value" : " values"));
    }
    RawLandmark r;
    r.src = RawPoint::at_vertex(vertex_index(tokens[0], index_base, source, element));
    r.dst = RawPoint::at_vertex(vertex_index(tokens[1], index_base, source, element));
    r.element = element;
    r.index_base = index_base;
    out.push_back(std::move(r));
  }
  if (in.bad()) throw_input_error(source, "", "read error");
  if (count >= 0 && static_cast<std::size_t>(count) != out.size()) {
    throw_input_error(source, count_element,
                      "the count line says " + std::to_string(count) + " pairs, but the file has " +
                          std::to_string(out.size()));
  }
  return out;
}

void write_landmarks_csv(std::ostream& out, const RawLandmarks& landmarks, Index index_base) {
  landmarks_detail::check_index_base(index_base, "write_landmarks_csv");
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].src.kind != RawPoint::Kind::vertex ||
        landmarks[i].dst.kind != RawPoint::Kind::vertex) {
      throw UsageError("write_landmarks_csv: landmark " + std::to_string(i) +
                       " is not a vertex pair; CSV holds vertex pairs only (use JSON)");
    }
  }
  out << "# landmark pairs: M1 vertex,M2 vertex (" << index_base << "-based)\n";
  for (const RawLandmark& r : landmarks) {
    out << (static_cast<long long>(r.src.vertex) + index_base) << ','
        << (static_cast<long long>(r.dst.vertex) + index_base) << '\n';
  }
}

}  // namespace lsmap
