#pragma once
/// @file text_table.h
/// The one reader of the plain-text tables the subcommands take: fields
/// (transfer's --field/--truth/--panel CSVs), per-vertex scalars and vertex
/// lists (render's --scalar/--dots, a map folder's correspondences.csv) and
/// constraint vertex files (lsmesh --constraints). A `#` starts a comment that
/// runs to the end of the line; blank lines are skipped; CR of CRLF files is
/// dropped.

#include <string>
#include <vector>

#include "lsmap/core/types.h"

namespace lsmap::cli {

/// How the fields of a line are separated.
enum class Separators {
  commas,           ///< CSV: every comma separates, fields are trimmed, an empty field is an error
  commas_or_blanks  ///< any run of commas, blanks and tabs separates (no empty fields)
};

/// One content line of a table: its 1-based line number and its fields.
struct TableRow {
  long long line = 0;
  std::vector<std::string> fields;
};

/// Reads the content lines of the text file `path`.
/// @throws InputError naming `path` if it cannot be opened, and (Separators::commas)
///         naming the line of an empty field ("empty value after the last comma",
///         "'' is not a number").
std::vector<TableRow> read_table(const std::string& path, Separators separators);

/// The number in `field` of line `line` of `path`.
/// @throws InputError naming the file and line if it is not a number
///         ("'x' is not a number<expected>"), or not finite when `finite` is set.
Scalar parse_number(const std::string& path, long long line, const std::string& field,
                    bool finite = true, const std::string& expected = "");

/// The vertex index in `field`, in 0..n-1 of the mesh called `what`.
/// @throws InputError naming the file and line if it is not an integer or out of range.
Index parse_vertex(const std::string& path, long long line, const std::string& field, Index n,
                   const std::string& what);
/// parse_vertex() for other elements: a `noun` ("face") index in 0..n-1, of
/// which `what` has n `nouns` ("faces").
/// @throws InputError naming the file and line if it is not an integer or out of range.
Index parse_index(const std::string& path, long long line, const std::string& field, Index n,
                  const std::string& noun, const std::string& nouns, const std::string& what);

/// A dense matrix from a Separators::commas table: one row per line, the same
/// number of finite numbers on every row, `expected_rows` rows.
/// @throws InputError naming the file (and line) for an unreadable file, a
///         non-number, a ragged row or a wrong row count (`rows_what` says what
///         a row is, e.g. "one per vertex of the source mesh (1000)").
Matrix read_matrix_csv(const std::string& path, Index expected_rows, const std::string& rows_what);

}  // namespace lsmap::cli
