#pragma once
/// @file landmark_file.h
/// Landmark files (docs/formats.md): parsing into raw records, writing, and resolving
/// raw records into MeshPoint pairs on two meshes.
///
/// Three formats are read and written:
/// - CSV: one `i,j` vertex pair per line (`i j`, `i, j` and tabs too), `#`
///   comments and blank lines, and an optional first line holding only the pair
///   count (the `.cons` format of Sumner's deformation transfer markers);
/// - JSON: `{"format": "landmark-pairs", "version": 1, "index_base": 0,
///   "pairs": [{"name": ..., "src": {...}, "dst": {...}}]}` where a side is
///   `{"vertex": i}`, `{"face": f, "w": [a, b, c]}` or `{"position": [x, y, z]}`;
/// - MeshLab picked points (`.pp`, XML): one file per mesh holding named
///   positions, paired by name with pair_picked_points().
///
/// Nothing here opens a file: readers take a stream and a `source` name that
/// every error message starts with ("horse_camel.cons: line 7: ..."), writers
/// take a stream. Every malformed input throws InputError (exit code 3).

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {

/// One side of a landmark as written in a file, before it is checked against a mesh.
struct RawPoint {
  /// What the file gave for this side.
  enum class Kind { vertex, face, position };
  Kind kind = Kind::vertex;
  /// Vertex index (0-based, whatever the file's index base), for Kind::vertex.
  Index vertex = -1;
  /// Face index (0-based), for Kind::face.
  Index face = -1;
  /// Barycentric weights in the face's corner order, for Kind::face (as written, unchecked).
  Vec3 weights = Vec3::Zero();
  /// Position in the mesh's coordinates, for Kind::position.
  Vec3 position = Vec3::Zero();

  /// A vertex side (0-based index).
  static RawPoint at_vertex(Index v);
  /// A point on face f (0-based) with barycentric weights w.
  static RawPoint on_face(Index f, const Vec3& w);
  /// A position to be snapped to the surface.
  static RawPoint at_position(const Vec3& p);
};

/// One landmark pair as written in a file.
struct RawLandmark {
  std::string name;  ///< optional (JSON, .pp); empty for CSV
  RawPoint src;      ///< the side on M1
  RawPoint dst;      ///< the side on M2
  /// Where the pair was found, for messages: "line 7" (CSV), "pair 3" (JSON,
  /// 0-based array index), "point \"nose\"" (.pp).
  std::string element;
  /// The file's index base (0 or 1); indices above are already 0-based, this
  /// only lets messages quote the value as it was written.
  Index index_base = 0;
};

/// Raw landmark records in file order.
using RawLandmarks = std::vector<RawLandmark>;

/// Landmark file formats.
enum class LandmarkFormat { csv, json, picked_points };

/// The format a path's extension (case-insensitive) implies: `.json` -> json,
/// `.pp` -> picked_points, `.csv`, `.txt`, `.cons` -> csv. Throws UsageError for
/// any other extension. Only looks at the string; opens nothing.
LandmarkFormat landmark_format_from_path(const std::string& path);

/// Reads a CSV landmark file of vertex pairs.
///
/// Each data line holds two integers separated by a comma and/or whitespace;
/// `#` starts a comment that runs to the end of the line; blank lines and CR
/// line ends are accepted. If the first data line holds a single integer, it is
/// the number of pairs that follow and must match (the `.cons` format).
/// @param index_base  0 (default) or 1: the index of the first vertex in the file.
/// @throws InputError  naming `source` and the line for a non-numeric or negative
///   token, an index below `index_base` or too large, a line without exactly two
///   values, or a count that does not match.
/// @throws UsageError  if index_base is neither 0 nor 1.
RawLandmarks read_landmarks_csv(std::istream& in, const std::string& source, Index index_base = 0);

/// Deepest nesting of arrays and objects read_landmarks_json() accepts. A
/// landmark file needs 4 levels; the limit keeps hostile input (100k nested
/// `[`) from costing unbounded memory or recursion. The picker uses it for its
/// request bodies too.
constexpr int max_json_depth = 64;

/// Reads a JSON landmark file (schema above and in docs/formats.md). The
/// file's own `index_base` (0 or 1, default 0) applies to its vertex and face
/// indices. Unknown keys are ignored. An index written as `-0` is 0.
/// @throws InputError  for invalid JSON (naming the line and column), nesting
///   deeper than max_json_depth (naming the byte offset), a wrong `format` or
///   `version`, and a missing key or a value of the wrong type (naming the pair's
///   array index and the key).
RawLandmarks read_landmarks_json(std::istream& in, const std::string& source);

/// One point of a MeshLab picked points file.
struct PickedPoint {
  std::string name;
  Vec3 position = Vec3::Zero();
  /// False for `active="0"`: a point of the template that was not placed.
  bool active = true;
  /// Line of the `<point>` element in its file (1-based; 0 if not read from a file).
  Index line = 0;
};

/// The points of one MeshLab `.pp` file, in file order (inactive ones included).
struct PickedPoints {
  /// Name used in messages (usually the file path).
  std::string source;
  /// The `<DataFileName name=...>` of DocumentData, if present (empty otherwise).
  std::string mesh_file;
  std::vector<PickedPoint> points;
};

/// Reads a MeshLab picked points file: `<!DOCTYPE PickedPoints>` (optional),
/// root `<PickedPoints>`, optional `<DocumentData>`, then `<point x= y= z=
/// name= active=/>` elements with attributes in any order and single or
/// double quotes (`active` defaults to 1). Other elements are ignored.
/// @throws InputError  naming `source` and the line for malformed XML, a root
///   element other than PickedPoints, a point without x, y, z or name, a
///   non-numeric coordinate, an `active` other than 0 or 1, or two active
///   points with the same name.
PickedPoints read_picked_points(std::istream& in, const std::string& source);

/// Pairs the active points of two `.pp` files (one picked on M1, one on M2) by
/// name, in the order of `m1_points`. Each pair is two positions.
/// @throws InputError  naming the point and both files if an active name of one
///   file is not an active point of the other.
RawLandmarks pair_picked_points(const PickedPoints& m1_points, const PickedPoints& m2_points);

/// Writes vertex pairs as CSV: a `#` header comment, then `i,j` per line.
/// @param index_base  0 or 1, the base of the written indices.
/// @throws UsageError  if a side is not a vertex (CSV holds vertex pairs only)
///   or index_base is neither 0 nor 1.
void write_landmarks_csv(std::ostream& out, const RawLandmarks& landmarks, Index index_base = 0);

/// Writes the JSON format read by read_landmarks_json(); doubles are written so
/// that they read back exactly. Names are written when not empty.
/// @throws UsageError  if index_base is neither 0 nor 1.
void write_landmarks_json(std::ostream& out, const RawLandmarks& landmarks, Index index_base = 0);

/// Writes a MeshLab picked points file (all points, with their active flags);
/// coordinates read back exactly. `points.mesh_file`, if not empty, is written
/// as DocumentData's DataFileName.
void write_picked_points(std::ostream& out, const PickedPoints& points);

/// Resolved landmarks as raw records (vertex sides stay vertices, points on
/// faces become face sides), e.g. to write what a run actually used.
RawLandmarks to_raw(const Landmarks& landmarks);

/// Which mesh of a landmark pair.
enum class LandmarkSide { src, dst };

/// The positions of one side of resolved landmarks on `mesh`, as picked points
/// named after the landmarks ("1", "2", ... where a landmark has no name).
/// @param source  goes into the result's `source`.
PickedPoints to_picked_points(const Landmarks& landmarks, const Mesh& mesh, LandmarkSide side,
                              const std::string& source = {});

/// Options of resolve_landmarks().
struct ResolveOptions {
  /// A snapped position further than this fraction of the mesh's bounding-box
  /// diagonal from the surface gets a note (it is still used).
  Scalar snap_warning_fraction = 0.01;
};

/// How one position side was snapped to its surface.
struct SnapRecord {
  std::size_t landmark = 0;               ///< index into the raw records
  LandmarkSide side = LandmarkSide::src;  ///< which mesh
  Scalar distance = 0;                    ///< from the given position to the surface
  Scalar relative = 0;                    ///< distance / the mesh's bbox diagonal
};

/// What resolve_landmarks() did beside producing the landmarks.
struct ResolveReport {
  /// Per landmark, where it came from (the raw record's element, e.g. "line 7"),
  /// for validate_landmarks() messages.
  std::vector<std::string> elements;
  /// One record per snapped position side.
  std::vector<SnapRecord> snaps;
  /// Human-readable warnings (one sentence each), e.g. far snaps.
  std::vector<std::string> notes;
};

/// Turns raw records into MeshPoint pairs on M1 (src) and M2 (dst):
/// a vertex side becomes MeshPoint::at_vertex, a face side MeshPoint::on_face,
/// and a position the closest point of the surface (SurfaceIndex), always a
/// point on a face. Snapping further than options.snap_warning_fraction of the
/// bounding-box diagonal adds a note rather than failing.
/// @param source  the landmark file's name, which messages start with.
/// @param report  if not null, receives elements, snap distances and notes.
/// @throws InputError  naming `source`, the record's element and the mesh
///   (M1/M2 and its source) for a vertex or face index out of range, face weights
///   that are not finite, non-negative and summing to 1, a non-finite position,
///   or a position on a mesh without faces; and for a 0-based file that looks
///   1-based: on one side no vertex index is 0 and one equals that mesh's vertex
///   count (the message says "looks 1-based: pass --index-base 1").
Landmarks resolve_landmarks(const RawLandmarks& raw, const Mesh& m1, const Mesh& m2,
                            const std::string& source, const ResolveOptions& options = {},
                            ResolveReport* report = nullptr);

}  // namespace lsmap
