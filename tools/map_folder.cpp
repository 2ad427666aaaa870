#include "map_folder.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "cli_inputs.h"
#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/input_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/lsmesh/least_squares_mesh.h"
#include "output_stage.h"
#include "text_table.h"

namespace lsmap::cli {
namespace fs = std::filesystem;
namespace {

const char* const kPointMapHeader = "vertex,face,w0,w1,w2";

[[noreturn]] void fail(const std::string& file, const std::string& element,
                       const std::string& expected) {
  throw MapFolderError(error_message(file, element, expected));
}

// Runs `read`, turning the InputErrors of the generic readers (which already
// name the file and line) into MapFolderErrors.
template <class F>
auto as_folder_error(F&& read) {
  try {
    return read();
  } catch (const MapFolderError&) {
    throw;
  } catch (const ResourceError&) {
    throw;
  } catch (const InputError& e) {
    throw MapFolderError(e.what());
  }
}

std::string stem_of(MapDirection d) {
  return d == MapDirection::m1_to_m2 ? "m1_as_m2" : "m2_as_m1";
}
std::string point_map_name(MapDirection d) {
  return d == MapDirection::m1_to_m2 ? "m1_to_m2.csv" : "m2_to_m1.csv";
}

std::string shortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

nlohmann::json point_json(const MeshPoint& p) {
  if (p.is_vertex()) return {{"vertex", p.vertices[0]}};
  return {{"face", p.face}, {"w", {p.weights[0], p.weights[1], p.weights[2]}}};
}

}  // namespace

// ---------------------------------------------------------------------------
// Writing

MapFolderWriter::MapFolderWriter(OutputStage& stage, std::string dir)
    : stage_(stage), dir_(std::move(dir)) {
  stage_.create_folder(dir_);
}

std::string MapFolderWriter::file(const std::string& name) {
  return stage_.path_for((fs::path(dir_) / name).string());
}

ObjMaterials obj_materials_for(const ObjMaterials& materials, const std::string& input_path,
                               const std::string& output_path) {
  ObjMaterials out = materials;
  if (out.libraries.empty() || input_path.empty() || output_path.empty()) return out;
  const fs::path from = fs::absolute(fs::path(input_path)).parent_path();
  const fs::path to = fs::absolute(fs::path(output_path)).parent_path();
  for (std::string& library : out.libraries) {
    const fs::path lib(library);
    if (lib.is_absolute()) continue;
    const fs::path rel = (from / lib).lexically_normal().lexically_relative(to.lexically_normal());
    if (!rel.empty()) library = rel.generic_string();
  }
  return out;
}

void MapFolderWriter::mapped_meshes(const Mesh& m1_as_m2, const Mesh& m2_as_m1,
                                    const std::string& format, const ObjMaterials& m1_materials,
                                    const std::string& m1_path, const ObjMaterials& m2_materials,
                                    const std::string& m2_path) {
  const std::string p1 = (fs::path(dir_) / ("m1_as_m2." + format)).string();
  const std::string p2 = (fs::path(dir_) / ("m2_as_m1." + format)).string();
  WriteOptions o1, o2;
  if (format == "obj") {  // M1' has M1's faces (and corner UVs): its materials still fit
    o1.obj_materials = obj_materials_for(m1_materials, m1_path, p1);
    o2.obj_materials = obj_materials_for(m2_materials, m2_path, p2);
  }
  write_mesh(stage_.path_for(p1), m1_as_m2, o1);
  write_mesh(stage_.path_for(p2), m2_as_m1, o2);
}

void MapFolderWriter::correspondences(const Landmarks& pairs) {
  std::ostringstream csv;
  csv << "# final correspondences: vertex of M1, vertex of M2 (0-based); points on\n"
         "# triangles are given by their nearest corner here and exactly in correspondences.json\n";
  nlohmann::json list = nlohmann::json::array();
  for (const LandmarkPair& p : pairs) {
    csv << p.src.nearest_vertex() << "," << p.dst.nearest_vertex() << "\n";
    nlohmann::json j = {{"src", point_json(p.src)}, {"dst", point_json(p.dst)}};
    if (!p.name.empty()) j["name"] = p.name;
    list.push_back(j);
  }
  const nlohmann::json json = {
      {"format", "landmark-pairs"}, {"version", 1}, {"index_base", 0}, {"pairs", list}};
  write_text(file("correspondences.csv"), csv.str());
  write_text(file("correspondences.json"), json.dump(1) + "\n");
}

void MapFolderWriter::point_map(MapDirection direction, const std::vector<MeshPoint>& points) {
  std::string s = std::string(kPointMapHeader) + "\n";
  for (size_t v = 0; v < points.size(); ++v) {
    const MeshPoint& p = points[v];
    if (p.is_vertex()) {
      throw UsageError(point_map_name(direction) + ": vertex " + std::to_string(v) +
                       " maps to a vertex point; expected a point on a face");
    }
    s += std::to_string(v) + "," + std::to_string(p.face);
    for (int c = 0; c < 3; ++c) s += "," + shortest(p.weights[c]);
    s += "\n";
  }
  write_text(file(point_map_name(direction)), s);
}

void MapFolderWriter::figure(const std::vector<unsigned char>& png) {
  write_file_atomically(file("figure_6_2.png"), [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });
}

void MapFolderWriter::report(const nlohmann::json& report) {
  write_text(file("report.json"), report.dump(2) + "\n");
}

// ---------------------------------------------------------------------------
// Reading

MapFolder::MapFolder(std::string dir) : dir_(std::move(dir)) {
  const std::string path = report_path();
  std::ifstream in = as_folder_error(
      [&] { return open_text_input(path, "the report.json of an lsmap map output folder"); });
  try {
    report_ = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    fail(path, "", std::string("is not valid JSON: ") + e.what());
  }
  if (!report_.is_object()) fail(path, "", "expected a JSON object");
}

std::string MapFolder::file(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

std::string MapFolder::report_path() const { return file("report.json"); }

std::string MapFolder::input_path(int mesh) const {
  const std::string which = "m" + std::to_string(mesh);
  const std::string key = "inputs." + which + ".path";
  std::string path;
  try {
    path = report_.at("inputs").at(which).at("path").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    fail(report_path(), key, "missing or not a string; expected the path of the input mesh");
  }
  if (fs::exists(path)) return path;
  const fs::path alt = fs::path(dir_) / path;
  if (fs::path(path).is_relative() && fs::exists(alt)) return alt.string();
  fail(report_path(), key,
       "'" + path + "' does not exist (relative paths are tried from the current folder and from " +
           dir_ + ")");
}

std::string MapFolder::laplacian() const {
  const auto options = report_.find("options");
  if (options == report_.end() || !options->is_object()) return "combinatorial";
  const auto it = options->find("laplacian");
  if (it == options->end()) return "combinatorial";
  if (!it->is_string()) fail(report_path(), "options.laplacian", "expected a string");
  return it->get<std::string>();
}

double MapFolder::alpha() const {
  const auto options = report_.find("options");
  if (options == report_.end() || !options->is_object()) return kDefaultAlpha;
  const auto it = options->find("alpha");
  if (it == options->end()) return kDefaultAlpha;
  if (!it->is_number()) fail(report_path(), "options.alpha", "expected a number");
  return it->get<double>();
}

std::string MapFolder::mapped_path(const std::string& stem) const {
  for (const char* ext : {".obj", ".off", ".ply"}) {
    const std::string p = file(stem + ext);
    if (fs::exists(p)) return p;
  }
  fail(file(stem + ".obj"), "",
       "not found (nor " + stem + ".off / .ply); expected the output of lsmap map");
}

Mesh MapFolder::read_mapped(MapDirection direction, const Mesh& original) const {
  const std::string path = mapped_path(stem_of(direction));
  Mesh mapped = read_mesh(path);
  const char* like = direction == MapDirection::m1_to_m2 ? "M1" : "M2";
  if (mapped.num_vertices() != original.num_vertices()) {
    fail(path, "",
         "has " + std::to_string(mapped.num_vertices()) + " vertices; expected " +
             std::to_string(original.num_vertices()) + " like " + like + " (" + original.source() +
             ")");
  }
  if (mapped.faces() != original.faces()) {
    fail(path, "",
         std::string("does not have the faces of ") + like + " (" + original.source() + ")");
  }
  return mapped;
}

Landmarks MapFolder::read_correspondences(const Mesh& m1, const Mesh& m2) const {
  const std::string path = file("correspondences.json");
  std::ifstream in = as_folder_error(
      [&] { return open_text_input(path, "the correspondences of an lsmap map output folder"); });
  return as_folder_error(
      [&] { return resolve_landmarks(read_landmarks_json(in, path), m1, m2, path); });
}

std::array<std::vector<Index>, 2> MapFolder::read_correspondence_vertices(Index n1,
                                                                          Index n2) const {
  const std::string path = file("correspondences.csv");
  return as_folder_error([&] {
    std::array<std::vector<Index>, 2> out;
    for (const TableRow& row : read_table(path, Separators::commas_or_blanks)) {
      if (row.fields.size() < 2) {
        fail(path, "line " + std::to_string(row.line),
             "has " + std::to_string(row.fields.size()) + " fields; expected at least 2");
      }
      out[0].push_back(parse_vertex(path, row.line, row.fields[0], n1, "M1"));
      out[1].push_back(parse_vertex(path, row.line, row.fields[1], n2, "M2"));
    }
    return out;
  });
}

std::vector<MeshPoint> MapFolder::required_point_map(MapDirection direction, Index source_vertices,
                                                     const Mesh& target, const std::string& reader,
                                                     const std::string& alternative) const {
  std::optional<std::vector<MeshPoint>> points = read_point_map(direction, source_vertices, target);
  if (!points) {
    throw_input_error(point_map_path(direction), "",
                      "not found: " + reader +
                          " reads the map's dense correspondences (lsmap map writes them); " +
                          alternative);
  }
  return std::move(*points);
}

std::string MapFolder::point_map_path(MapDirection direction) const {
  return file(point_map_name(direction));
}

std::optional<std::vector<MeshPoint>> MapFolder::read_point_map(MapDirection direction,
                                                                Index source_vertices,
                                                                const Mesh& target) const {
  const std::string path = file(point_map_name(direction));
  if (!fs::exists(path)) return std::nullopt;
  return as_folder_error([&] {
    const std::vector<TableRow> rows = read_table(path, Separators::commas);
    if (rows.empty() ||
        rows.front().fields != std::vector<std::string>{"vertex", "face", "w0", "w1", "w2"}) {
      fail(path, rows.empty() ? "" : "line " + std::to_string(rows.front().line),
           std::string("expected the header line ") + kPointMapHeader);
    }
    std::vector<MeshPoint> points(static_cast<size_t>(source_vertices));
    std::vector<char> seen(static_cast<size_t>(source_vertices), 0);
    for (size_t r = 1; r < rows.size(); ++r) {
      const TableRow& row = rows[r];
      const std::string where = "line " + std::to_string(row.line);
      if (row.fields.size() != 5) {
        fail(path, where,
             std::to_string(row.fields.size()) + " values; expected 5 (" + kPointMapHeader + ")");
      }
      const Index v = parse_vertex(path, row.line, row.fields[0], source_vertices,
                                   direction == MapDirection::m1_to_m2 ? "M1" : "M2");
      const Index f = parse_index(path, row.line, row.fields[1], target.num_faces(), "face",
                                  "faces", direction == MapDirection::m1_to_m2 ? "M2" : "M1");
      Vec3 w;
      for (int c = 0; c < 3; ++c) w[c] = parse_number(path, row.line, row.fields[2 + c]);
      if (!valid_barycentric_weights(w)) {
        fail(path, where, "weights must be non-negative and sum to 1");
      }
      if (seen[static_cast<size_t>(v)]) fail(path, where, "vertex " + row.fields[0] + " repeats");
      seen[static_cast<size_t>(v)] = 1;
      points[static_cast<size_t>(v)] = MeshPoint::on_face(target, f, w);
    }
    const auto missing = std::find(seen.begin(), seen.end(), 0);
    if (missing != seen.end()) {
      fail(path, "",
           "has no row for vertex " + std::to_string(missing - seen.begin()) +
               "; expected one per vertex (" + std::to_string(source_vertices) + ")");
    }
    return points;
  });
}

}  // namespace lsmap::cli
