#pragma once
/// @file map_folder.h
/// The output folder of `lsmap map`, written and read in this one place (map
/// writes it; transfer and render read it):
///
/// - `m1_as_m2.{obj,off,ply}`, `m2_as_m1.*`: M1 with M1' positions, M2 with M2';
/// - `correspondences.csv` (vertex of M1, vertex of M2, nearest corners) and
///   `correspondences.json` (the exact points, lsmap's landmark JSON);
/// - `report.json`: inputs (`inputs.m1.path`, ...), options, timings, metrics;
/// - `figure_6_2.png` with `--pictures`;
/// - `m1_to_m2.csv`, `m2_to_m1.csv` where present: for every vertex of the
///   first mesh, the point of the other it maps to, `vertex,face,w0,w1,w2`
///   after a header line of those names.
///
/// Every read error is a MapFolderError (an InputError, exit 3) naming the file.

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap::cli {

class OutputStage;

/// A map folder that is missing, incomplete or holds a malformed file; the
/// message names the file ("source: element: what was expected").
class MapFolderError : public InputError {
 public:
  using InputError::InputError;
};

/// The two directions of a map.
enum class MapDirection { m1_to_m2, m2_to_m1 };

/// The materials of the OBJ `input_path` for an OBJ written to `output_path`:
/// the same `usemtl`s, each relative `mtllib` rewritten relative to the output's
/// folder so that it still names the input's .mtl (absolute ones unchanged).
ObjMaterials obj_materials_for(const ObjMaterials& materials, const std::string& input_path,
                               const std::string& output_path);

/// Writes a map folder through `stage`: nothing appears before stage.commit().
class MapFolderWriter {
 public:
  /// Stages the folder `dir` (see OutputStage::create_folder).
  /// @throws what OutputStage::create_folder throws (UsageError, InputError).
  MapFolderWriter(OutputStage& stage, std::string dir);
  /// m1_as_m2.<format> and m2_as_m1.<format> (format obj, off or ply). As .obj,
  /// M1' keeps M1's materials (`m1_materials`, read from `m1_path`) and M2' M2's,
  /// their .mtl references rewritten relative to the folder (obj_materials_for).
  /// @throws InputError if a file cannot be written.
  void mapped_meshes(const Mesh& m1_as_m2, const Mesh& m2_as_m1, const std::string& format,
                     const ObjMaterials& m1_materials = {}, const std::string& m1_path = {},
                     const ObjMaterials& m2_materials = {}, const std::string& m2_path = {});
  /// correspondences.csv and correspondences.json.
  /// @throws InputError if a file cannot be written.
  void correspondences(const Landmarks& pairs);
  /// m1_to_m2.csv or m2_to_m1.csv: `points[v]` is where vertex v of the first mesh maps.
  /// @throws InputError if the file cannot be written.
  void point_map(MapDirection direction, const std::vector<MeshPoint>& points);
  /// figure_6_2.png.
  /// @throws InputError if the file cannot be written.
  void figure(const std::vector<unsigned char>& png);
  /// report.json (two-space indented).
  /// @throws InputError if the file cannot be written.
  void report(const nlohmann::json& report);

 private:
  std::string file(const std::string& name);
  OutputStage& stage_;
  std::string dir_;
};

/// A map folder opened for reading: report.json is read and parsed up front.
class MapFolder {
 public:
  /// @throws MapFolderError naming DIR/report.json if it is missing or not JSON.
  explicit MapFolder(std::string dir);

  const std::string& dir() const { return dir_; }
  /// DIR/report.json.
  std::string report_path() const;
  const nlohmann::json& report() const { return report_; }

  /// The path of M1 (mesh 1) or M2 (mesh 2) recorded in report.json's
  /// `inputs.m<mesh>.path`: as recorded if it exists, else relative to DIR.
  /// @throws MapFolderError naming report.json and the key if it is missing or
  ///         names no existing file.
  std::string input_path(int mesh) const;
  /// report.json's options.laplacian (default "combinatorial").
  std::string laplacian() const;
  /// report.json's options.alpha (default kDefaultAlpha).
  /// @throws MapFolderError naming report.json if it is not a number.
  double alpha() const;

  /// DIR/<stem>.obj, .off or .ply (the first that exists; stem m1_as_m2 or m2_as_m1).
  /// @throws MapFolderError naming DIR/<stem>.obj if none exists.
  std::string mapped_path(const std::string& stem) const;
  /// Reads the mapped mesh of `direction` (M1' for m1_to_m2) and checks that it
  /// has the vertex count and faces of `original` (M1 for m1_to_m2).
  /// @throws InputError from the mesh reader; MapFolderError naming the file if
  ///         its connectivity differs.
  Mesh read_mapped(MapDirection direction, const Mesh& original) const;

  /// correspondences.json, resolved on M1 and M2 (exact points).
  /// @throws MapFolderError naming the file if it is missing; InputError from the
  ///         landmark parser and resolver (naming the file and the pair).
  Landmarks read_correspondences(const Mesh& m1, const Mesh& m2) const;
  /// correspondences.csv's two columns: the constrained vertices of M1 (n1
  /// vertices) and of M2 (n2), row k of the file at index k of both, in the
  /// file's order (lsmap map writes the user's landmarks first).
  /// @throws MapFolderError naming the file and line for a missing file, a short
  ///         line, a non-integer or an index out of range.
  std::array<std::vector<Index>, 2> read_correspondence_vertices(Index n1, Index n2) const;
  /// m1_to_m2.csv or m2_to_m1.csv if the folder holds it: one point of `target`
  /// per vertex of the source mesh (`source_vertices` of them), every vertex once.
  /// @throws MapFolderError naming the file and line for a wrong header, a
  ///         malformed or repeated row, a face out of range, invalid weights or a
  ///         missing vertex.
  std::optional<std::vector<MeshPoint>> read_point_map(MapDirection direction,
                                                       Index source_vertices,
                                                       const Mesh& target) const;
  /// read_point_map() for a command that cannot do without it.
  /// @param reader       who needs it, for the message ("eval --map")
  /// @param alternative  what the user can do instead, for the message
  /// @throws InputError naming the file ("not found: READER reads the map's dense
  ///         correspondences ...; ALTERNATIVE") if the folder lacks it; else as read_point_map().
  std::vector<MeshPoint> required_point_map(MapDirection direction, Index source_vertices,
                                            const Mesh& target, const std::string& reader,
                                            const std::string& alternative) const;
  /// DIR/m1_to_m2.csv or DIR/m2_to_m1.csv (whether or not it exists).
  std::string point_map_path(MapDirection direction) const;

 private:
  std::string file(const std::string& name) const;
  std::string dir_;
  nlohmann::json report_;
};

}  // namespace lsmap::cli
