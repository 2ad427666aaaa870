#pragma once
/// @file detail.h
/// Helpers shared by the mesh readers and writers (not installed).

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"

namespace lsmap::io_detail {

/// The whole file as bytes. Throws InputError if it is not a regular file (checked
/// before opening it: a FIFO or device would block or never end), cannot be opened
/// or read, or is empty.
std::string read_whole_file(const std::string& path);

/// "line N".
std::string line_label(std::size_t line);

/// Throws InputError `path: line N: a NUL byte (...); expected FORMAT text` for
/// the first NUL in `text` (a text format has none; a message quoting the token
/// would be cut at it).
void reject_nul(std::string_view text, const std::string& path, const char* format);

/// Splits `text` into lines ('\n' separated, a trailing '\r' removed), counting from 1.
/// A UTF-8 byte order mark at the start of the text is skipped.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  /// Next line (without its end), or false at the end of the text.
  bool next(std::string_view& line);
  /// Number of the line last returned (1-based).
  std::size_t line_number() const { return line_; }
  /// Bytes not yet returned.
  std::size_t remaining() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }
  /// Offset of the first byte not yet returned.
  std::size_t offset() const { return pos_ < text_.size() ? pos_ : text_.size(); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// Splits on spaces, tabs and other ASCII whitespace (including a stray '\r'; not
/// '\0', so that a NUL inside a number makes the token invalid instead of shorter).
void split_tokens(std::string_view line, std::vector<std::string_view>& tokens);

/// Parses the whole token as a double (accepts a leading '+', "nan", "inf"). False if
/// it is not a number, has trailing characters or its magnitude exceeds the largest
/// double (see overflows_double()); a magnitude below the smallest subnormal rounds to
/// a signed zero, as any decimal rounds to its nearest double.
bool parse_double(std::string_view token, double& value);
/// True if the token is a decimal number whose magnitude exceeds the largest double
/// (about 1.8e308: "1e400", 309 or more integer digits), so that a reader can say so
/// instead of "not a number".
bool overflows_double(std::string_view token);
/// The message part for such a token: "'1e400' is beyond the range of double (largest
/// magnitude about 1.8e308)", the token cut to 40 characters ("'99999…' (320
/// characters)").
std::string out_of_range_message(std::string_view token);
/// Parses the whole token as a signed 64-bit integer (accepts a leading '+').
bool parse_int(std::string_view token, std::int64_t& value);
/// True if the token is written as an integer (no '.', exponent, nan or inf).
bool looks_integral(std::string_view token);

/// Appends the shortest decimal that reads back to exactly `value`.
void append_double(std::string& out, double value);
/// As append_double, but always with a '.' or exponent so that it reads as a real.
void append_real(std::string& out, double value);
/// Appends a decimal integer.
void append_int(std::string& out, std::int64_t value);

/// Appends the fan triangulation (v0, vi, vi+1) of `polygon` to `triangles`
/// (3 indices per triangle) and counts it in `info` if it had more than 3 vertices.
void fan_triangulate(const Index* polygon, std::size_t n, std::vector<Index>& triangles,
                     MeshReadInfo& info);

/// Moves flat 3-per-row data into a Triangles matrix.
Triangles to_triangles(const std::vector<Index>& flat);
/// Moves flat 3-per-row data into a Points matrix.
Points to_points(const std::vector<double>& flat);

/// Builds the Mesh, fills `info.unreferenced_vertices` and copies `info` to `out`.
Mesh finish_mesh(Points vertices, Triangles faces, VertexAttributes attributes,
                 CornerUVs corner_uvs, const std::string& path, MeshReadInfo& info,
                 MeshReadInfo* out);

}  // namespace lsmap::io_detail
