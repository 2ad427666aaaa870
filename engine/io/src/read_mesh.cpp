#include <algorithm>
#include <cctype>
#include <string>

#include "detail.h"
#include "lsmap/io/atomic_file.h"

namespace lsmap {
namespace {

std::string lower_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

Mesh read_mesh(const std::string& path, MeshReadInfo* info) {
  const std::string ext = lower_extension(path);
  if (ext == "obj") return read_obj(path, info);
  if (ext == "off") return read_off(path, info);
  if (ext == "ply") return read_ply(path, info);
  if (ext == "stl") return read_stl(path, info);
  throw_input_error(path, "",
                    "unknown mesh file extension '" + ext + "'; expected .obj, .off, .ply or .stl");
}

void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext == "obj") return write_obj(path, mesh, options);
  if (ext == "off") return write_off(path, mesh, options);
  if (ext == "ply") return write_ply(path, mesh, options);
  throw UsageError(error_message(
      shown_output_path(path), "",
      "cannot write mesh files with extension '" + ext + "'; expected .obj, .off or .ply"));
}

}  // namespace lsmap
