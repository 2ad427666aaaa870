#pragma once
// Private helpers shared by the landmark readers, writers and checks.

#include <string>
#include <string_view>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"

namespace lsmap::landmarks_detail {

/// Throws UsageError unless base is 0 or 1.
void check_index_base(Index base, const char* function);

/// "M1 (path)" or "M1" when the mesh has no source name.
std::string mesh_label(const char* which, const Mesh& mesh);

/// A double in its shortest round-trip form ("0.1", "1e+20").
std::string format_double(double value);

/// "(a, b, c)" with format_double.
std::string format_vec(const Vec3& v);

/// `text` in double quotes, cut to about 40 characters, for quoting bad tokens.
std::string quote(std::string_view text);

/// Removes leading and trailing blanks (space, tab, CR, LF, VT, FF).
std::string_view trim(std::string_view text);

}  // namespace lsmap::landmarks_detail
