#include "text_table.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "lsmap/core/error.h"
#include "lsmap/io/input_file.h"

namespace lsmap::cli {
namespace {

std::string trimmed(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string where(long long line) { return "line " + std::to_string(line); }

}  // namespace

std::vector<TableRow> read_table(const std::string& path, Separators separators) {
  std::ifstream in = open_text_input(path, "a text table");
  std::vector<TableRow> rows;
  std::string line;
  long long number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    line = trimmed(line);
    if (line.empty()) continue;
    TableRow row{number, {}};
    if (separators == Separators::commas) {
      size_t start = 0;
      while (true) {
        const size_t comma = line.find(',', start);
        row.fields.push_back(trimmed(line.substr(start, comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      if (row.fields.back().empty() && row.fields.size() > 1) {
        throw_input_error(path, where(number), "empty value after the last comma");
      }
      for (const std::string& f : row.fields) {
        if (f.empty()) throw_input_error(path, where(number), "'' is not a number");
      }
    } else {
      std::string cur;
      for (const char ch : line) {
        if (ch == ',' || ch == ' ' || ch == '\t') {
          if (!cur.empty()) row.fields.push_back(cur);
          cur.clear();
        } else {
          cur.push_back(ch);
        }
      }
      if (!cur.empty()) row.fields.push_back(cur);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

Scalar parse_number(const std::string& path, long long line, const std::string& field, bool finite,
                    const std::string& expected) {
  char* end = nullptr;
  const Scalar v = std::strtod(field.c_str(), &end);
  if (field.empty() || end != field.c_str() + field.size()) {
    throw_input_error(path, where(line), "'" + field + "' is not a number" + expected);
  }
  if (finite && !std::isfinite(v)) {
    throw_input_error(path, where(line), "'" + field + "' is not a finite number");
  }
  return v;
}

Index parse_vertex(const std::string& path, long long line, const std::string& field, Index n,
                   const std::string& what) {
  return parse_index(path, line, field, n, "vertex", "vertices", what);
}

Index parse_index(const std::string& path, long long line, const std::string& field, Index n,
                  const std::string& noun, const std::string& nouns, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(field.c_str(), &end, 10);
  if (field.empty() || *end != '\0' || errno != 0) {
    throw_input_error(
        path, where(line),
        "'" + field + "' is not an integer; expected a " + noun + " index of " + what);
  }
  if (v < 0 || v >= n) {
    throw_input_error(path, where(line),
                      noun + " " + field + " out of range; expected 0 to " + std::to_string(n - 1) +
                          " (" + what + " has " + std::to_string(n) + " " + nouns + ")");
  }
  return static_cast<Index>(v);
}

Matrix read_matrix_csv(const std::string& path, Index expected_rows, const std::string& rows_what) {
  const std::vector<TableRow> rows = read_table(path, Separators::commas);
  const size_t cols = rows.empty() ? 0 : rows.front().fields.size();
  for (const TableRow& r : rows) {
    if (r.fields.size() != cols) {
      throw_input_error(path, where(r.line),
                        std::to_string(r.fields.size()) + " values, expected " +
                            std::to_string(cols) + " as on the first row");
    }
  }
  if (static_cast<Index>(rows.size()) != expected_rows) {
    throw_input_error(path, "",
                      std::to_string(rows.size()) + " rows, expected " + rows_what + " (" +
                          std::to_string(expected_rows) + ")");
  }
  Matrix m(expected_rows, static_cast<Index>(cols));
  for (Index i = 0; i < expected_rows; ++i) {
    const TableRow& r = rows[static_cast<size_t>(i)];
    for (Index j = 0; j < static_cast<Index>(cols); ++j) {
      m(i, j) = parse_number(path, r.line, r.fields[static_cast<size_t>(j)]);
    }
  }
  return m;
}

}  // namespace lsmap::cli
