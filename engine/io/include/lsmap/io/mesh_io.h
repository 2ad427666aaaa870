#pragma once
/// @file mesh_io.h
/// Reading and writing triangle meshes: OBJ, OFF, PLY (read and write) and STL (read).
///
/// Readers keep the file's vertex order and keep unreferenced vertices; polygons are
/// fan-triangulated from their first vertex (polygon v0 v1 ... vn-1 becomes the
/// triangles (v0, vi, vi+1)). Only STL, which has no shared vertices, is welded: exact
/// duplicate positions are merged in first-occurrence order. Faces with fewer than
/// three vertices are rejected.
///
/// Every malformed input throws InputError whose message names the file, the line
/// (text formats) or element (binary formats) and what was expected.

#include <string>
#include <utility>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// An OBJ's material references (issue 14), kept so that a written OBJ with the
/// same connectivity stays textured: its `mtllib` files and where each `usemtl`
/// starts. The .mtl files themselves are not read.
struct ObjMaterials {
  /// The `mtllib` arguments in file order, as written (relative to the OBJ's folder
  /// unless absolute).
  std::vector<std::string> libraries;
  /// Per `usemtl`: the first triangle (after fan triangulation) it applies to and the
  /// material name, in file order.
  std::vector<std::pair<Index, std::string>> uses;
  bool empty() const { return libraries.empty() && uses.empty(); }
};

/// What a reader found beside the mesh itself.
struct MeshReadInfo {
  /// "obj", "off", "ply-ascii", "ply-binary-le", "ply-binary-be", "stl-ascii", "stl-binary".
  std::string format;
  /// Face records in the file (polygons before triangulation; STL: triangles).
  Index file_faces = 0;
  /// Polygons with more than three vertices that were fan-triangulated.
  Index fan_triangulated_polygons = 0;
  /// Vertices removed by welding exact duplicate positions (STL only; 0 otherwise).
  Index welded_vertices = 0;
  /// Vertices that no face references (kept in the mesh).
  Index unreferenced_vertices = 0;
  /// Human-readable notes on what was ignored or converted (one sentence each).
  std::vector<std::string> notes;
  /// OBJ only: `mtllib` and `usemtl` (empty for other formats).
  ObjMaterials obj_materials{};
};

/// Options of the writers.
struct WriteOptions {
  /// PLY only: write binary little-endian instead of ASCII. Binary PLY stores
  /// coordinates, normals and UVs as `double` properties.
  bool binary = false;
  /// How PLY stores vertex colours (OBJ and OFF always write decimal text).
  enum class PlyColor { uchar8, float32, float64 };
  /// PLY colour type; uchar8 (0-255) is what most viewers expect.
  PlyColor ply_color = PlyColor::uchar8;
  /// PLY only: extra `double` vertex properties after the standard ones, each a
  /// name (no blanks) and one value per vertex, e.g. a transferred field (NaN
  /// is written as `nan` in ASCII). write_ply throws UsageError for an empty or
  /// blank-holding name, a name that repeats, or a wrong number of values.
  std::vector<std::pair<std::string, Vector>> ply_vertex_properties{};
  /// OBJ only: `mtllib` lines written after the header and a `usemtl` line before
  /// each use's first triangle (uses past the last face after it). Other
  /// writers ignore it.
  ObjMaterials obj_materials{};
};

/// Reads a mesh, choosing the format from the extension (case-insensitive):
/// .obj, .off, .ply, .stl. Throws InputError for an unknown extension, a missing,
/// unreadable or empty file, and any malformed content.
/// @param info  if not null, receives format details and notes.
Mesh read_mesh(const std::string& path, MeshReadInfo* info = nullptr);

/// Reads Wavefront OBJ (through tinyobjloader, double precision). `v x y z r g b`
/// colours become vertex colours (0-255 values are scaled to [0, 1]); `vt` become
/// CornerUVs (seams kept); `vn` become per-vertex normals when every corner of a vertex
/// refers to the same normal, otherwise they are dropped with a note. `mtllib` and
/// `usemtl` are returned in `info->obj_materials` (the .mtl files are not read).
/// @throws InputError naming the file and line for a missing, unreadable or malformed file.
Mesh read_obj(const std::string& path, MeshReadInfo* info = nullptr);

/// Reads OFF and its variants [ST][C][N]OFF (header keyword on its own line or
/// followed by the counts; `#` comments; CRLF). Vertex lines are `x y z [nx ny nz]
/// [r g b [a]] [s t]`; colours given as integers are 0-255, otherwise 0-1. Per-face
/// colours are ignored with a note.
/// @throws InputError naming the file and line for a missing, unreadable or malformed file.
Mesh read_off(const std::string& path, MeshReadInfo* info = nullptr);

/// Reads PLY (ascii, binary_little_endian, binary_big_endian), any scalar type. Reads
/// vertex `x y z`, `nx ny nz`, colours `red green blue [alpha]` or `r g b [a]`, UVs
/// `u v` / `s t` / `texture_u texture_v`; face list `vertex_indices` or `vertex_index`,
/// and a face list `texcoord` (2 values per corner) as CornerUVs. Unknown elements
/// and properties are skipped.
/// @throws InputError naming the file and the line or element for a missing,
///         unreadable or malformed file.
Mesh read_ply(const std::string& path, MeshReadInfo* info = nullptr);

/// Reads STL, ascii or binary (told apart by content: a binary file's size is
/// 84 + 50 * triangle count). Exact duplicate positions are welded in first-occurrence
/// order, and the count removed is reported in `info->welded_vertices`.
/// @throws InputError naming the file and the line or triangle for a missing,
///         unreadable or malformed file.
Mesh read_stl(const std::string& path, MeshReadInfo* info = nullptr);

/// Writes a mesh, choosing the format from the extension (case-insensitive): .obj,
/// .off or .ply. Atomic (see write_file_atomically). Doubles round-trip exactly:
/// text uses the shortest representation that reads back to the same double, and
/// binary PLY writes doubles. Throws UsageError for an unsupported extension and
/// InputError if the file cannot be written.
void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

/// Writes OBJ: `mtllib` lines of `options.obj_materials`, `v x y z [r g b]` (alpha is
/// dropped), `vn` per vertex, `vt` from the CornerUVs if present, else from per-vertex
/// UVs; faces 1-based, each `usemtl` of `options.obj_materials` before its first face.
/// @throws InputError if the file cannot be written.
void write_obj(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

/// Writes OFF, as [ST][C][N]OFF when the mesh has per-vertex UVs, colours or normals
/// (colours as 0-1 decimals with a decimal point). CornerUVs cannot be stored in OFF
/// and are dropped.
/// @throws InputError if the file cannot be written.
void write_off(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

/// Writes PLY (ascii unless `options.binary`): double `x y z`, `nx ny nz`, `u v`,
/// colours as `options.ply_color`, then `options.ply_vertex_properties`, face
/// list `uchar int vertex_indices` and, with CornerUVs, a face list `uchar
/// double texcoord`. Throws UsageError for invalid extra properties (see
/// WriteOptions) and InputError if the file cannot be written.
void write_ply(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

}  // namespace lsmap
