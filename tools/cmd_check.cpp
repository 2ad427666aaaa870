// lsmap check MESH [--json]: reads a mesh and reports its topology and defects.
#include <algorithm>
#include <array>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/mesh/topology.h"

namespace lsmap::cli {
namespace {

constexpr const char* kFieldHelp = R"(
Fields (text and --json; counts unless stated):
  vertices                  all vertices in the file, unreferenced ones included
  faces                     triangles (polygons are fan-triangulated on reading)
  edges                     unique undirected edges
  euler_characteristic      V - E + F over the referenced vertices
  components[]              connected pieces (faces sharing a vertex), each with
                            vertices, faces, edges, euler_characteristic (V-E+F of
                            the piece), genus ((2 - chi - b)/2; -1 = unknown, i.e.
                            the piece is not an orientable manifold), boundary_loops,
                            orientable (faces can be oriented consistently),
                            consistently_oriented (they already are)
  boundary_loops            closed loops of edges that have exactly one face (plus
                            open chains left over around non-manifold edges)
  non_manifold_edges        edges shared by more than two faces
  non_manifold_vertices     "pinch" vertices whose faces form more than one fan
  degenerate_faces          faces with a repeated vertex index or zero area
  duplicate_faces           faces with the same vertex set as an earlier face
  unreferenced_vertices     vertices no face uses (kept in the mesh)
  inconsistent_orientation_edges
                            edges that both of their faces traverse in the same
                            direction (the normals flip there)
  welded_vertices           duplicate positions merged while reading (STL only)
  fan_triangulated          polygons with more than 3 sides split into triangles
  notes                     what the reader ignored or converted
JSON only: path, format, closed_boundary_loops, boundary_loop_sizes (vertices
per loop), boundary_edges, repeated_index_faces (degenerate by index),
orientable (all components), closed_manifold (every component an orientable
closed manifold, no degenerate or duplicate faces), and examples{}: the first
--list element ids of each defect (edges as [a, b]).
Exit codes: 0 the mesh was read and checked (whatever it contains), 3 unreadable
or malformed file.
)";

/// The first `limit` entries of a list, as "a, b, c, ..." (empty if the list is).
template <class T, class F>
std::string sample(const std::vector<T>& items, size_t limit, F format) {
  if (items.empty() || limit == 0) return {};
  std::ostringstream s;
  s << " (";
  for (size_t i = 0; i < items.size() && i < limit; ++i) s << (i ? ", " : "") << format(items[i]);
  if (items.size() > limit) s << ", ...";
  s << ")";
  return s.str();
}

std::string index_text(Index i) { return std::to_string(i); }
std::string edge_text(const std::array<Index, 2>& e) {
  return std::to_string(e[0]) + "-" + std::to_string(e[1]);
}

/// Why a component's genus is unknown, or an empty string if it is known.
std::string genus_reason(const ComponentCheck& c) {
  if (c.genus >= 0) return {};
  if (c.non_manifold_edges > 0) return "non-manifold edges";
  if (c.non_manifold_vertices > 0) return "non-manifold vertices";
  if (!c.orientable) return "not orientable";
  return "faces with a repeated vertex index";
}

nlohmann::ordered_json to_json(const std::string& path, const MeshReadInfo& info,
                               const MeshCheck& c, size_t limit) {
  using json = nlohmann::ordered_json;
  json comps = json::array();
  for (const ComponentCheck& cc : c.components) {
    comps.push_back({{"vertices", cc.vertices},
                     {"faces", cc.faces},
                     {"edges", cc.edges},
                     {"euler_characteristic", cc.euler_characteristic},
                     {"genus", cc.genus},
                     {"boundary_loops", cc.boundary_loops},
                     {"boundary_edges", cc.boundary_edges},
                     {"orientable", cc.orientable},
                     {"consistently_oriented", cc.consistently_oriented},
                     {"non_manifold_edges", cc.non_manifold_edges},
                     {"non_manifold_vertices", cc.non_manifold_vertices},
                     {"inconsistent_orientation_edges", cc.inconsistent_orientation_edges}});
  }
  auto first = [limit](const auto& v) {
    json a = json::array();
    for (size_t i = 0; i < v.size() && i < limit; ++i) a.push_back(v[i]);
    return a;
  };
  json loop_sizes = json::array();
  for (const auto& loop : c.boundary_loops) loop_sizes.push_back(loop.size());
  return {{"path", path},
          {"format", info.format},
          {"vertices", c.vertices},
          {"faces", c.faces},
          {"edges", c.edges},
          {"euler_characteristic", c.euler_characteristic},
          {"components", comps},
          {"boundary_loops", static_cast<Index>(c.boundary_loops.size())},
          {"closed_boundary_loops", c.closed_boundary_loops},
          {"boundary_loop_sizes", loop_sizes},
          {"boundary_edges", c.boundary_edges},
          {"non_manifold_edges", static_cast<Index>(c.non_manifold_edges.size())},
          {"non_manifold_vertices", static_cast<Index>(c.non_manifold_vertices.size())},
          {"degenerate_faces", static_cast<Index>(c.degenerate_faces.size())},
          {"repeated_index_faces", c.repeated_index_faces},
          {"duplicate_faces", static_cast<Index>(c.duplicate_faces.size())},
          {"unreferenced_vertices", static_cast<Index>(c.unreferenced_vertices.size())},
          {"inconsistent_orientation_edges",
           static_cast<Index>(c.inconsistent_orientation_edges.size())},
          {"orientable", c.orientable},
          {"closed_manifold", c.is_closed_manifold()},
          {"welded_vertices", info.welded_vertices},
          {"fan_triangulated", info.fan_triangulated_polygons},
          {"notes", info.notes},
          {"examples",
           {{"non_manifold_edges", first(c.non_manifold_edges)},
            {"non_manifold_vertices", first(c.non_manifold_vertices)},
            {"degenerate_faces", first(c.degenerate_faces)},
            {"duplicate_faces", first(c.duplicate_faces)},
            {"unreferenced_vertices", first(c.unreferenced_vertices)},
            {"inconsistent_orientation_edges", first(c.inconsistent_orientation_edges)}}}};
}

void print_text(std::ostream& out, const std::string& path, const MeshReadInfo& info,
                const MeshCheck& c, size_t limit) {
  out << "mesh: " << path << " (" << info.format << ")\n";
  out << "vertices: " << c.vertices << "\nfaces: " << c.faces << "\nedges: " << c.edges
      << "\neuler characteristic: " << c.euler_characteristic << "\n";
  out << "components: " << c.components.size() << "\n";
  const size_t shown = std::min<size_t>(c.components.size(), std::max<size_t>(limit, 1) * 2);
  for (size_t i = 0; i < shown; ++i) {
    const ComponentCheck& cc = c.components[i];
    out << "  #" << i << ": " << cc.vertices << " vertices, " << cc.faces << " faces, chi "
        << cc.euler_characteristic << ", genus ";
    if (cc.genus >= 0) {
      out << cc.genus;
    } else {
      out << "unknown (" << genus_reason(cc) << ")";
    }
    out << ", " << cc.boundary_loops << " boundary loop" << (cc.boundary_loops == 1 ? "" : "s")
        << ", " << (cc.orientable ? "orientable" : "not orientable");
    if (cc.orientable && !cc.consistently_oriented) out << " (inconsistently oriented)";
    out << "\n";
  }
  if (shown < c.components.size()) out << "  ... " << c.components.size() - shown << " more\n";

  std::vector<Index> loop_sizes;
  for (const auto& loop : c.boundary_loops) loop_sizes.push_back(static_cast<Index>(loop.size()));
  out << "boundary loops: " << c.boundary_loops.size()
      << sample(loop_sizes, limit, [](Index n) { return std::to_string(n) + " vertices"; });
  const size_t open = c.boundary_loops.size() - static_cast<size_t>(c.closed_boundary_loops);
  if (open > 0) out << ", " << open << " of them open chain" << (open == 1 ? "" : "s");
  out << "\nboundary edges: " << c.boundary_edges << "\n";
  out << "non-manifold edges: " << c.non_manifold_edges.size()
      << sample(c.non_manifold_edges, limit, edge_text) << "\n";
  out << "non-manifold vertices: " << c.non_manifold_vertices.size()
      << sample(c.non_manifold_vertices, limit, index_text) << "\n";
  out << "degenerate faces: " << c.degenerate_faces.size()
      << sample(c.degenerate_faces, limit, index_text);
  if (c.repeated_index_faces > 0) out << ", " << c.repeated_index_faces << " with a repeated index";
  out << "\n";
  out << "duplicate faces: " << c.duplicate_faces.size()
      << sample(c.duplicate_faces, limit, index_text) << "\n";
  out << "unreferenced vertices: " << c.unreferenced_vertices.size()
      << sample(c.unreferenced_vertices, limit, index_text) << "\n";
  out << "inconsistent orientation edges: " << c.inconsistent_orientation_edges.size()
      << sample(c.inconsistent_orientation_edges, limit, edge_text) << "\n";
  out << "orientable: " << (c.orientable ? "yes" : "no") << "\n";
  out << "welded vertices: " << info.welded_vertices << "\n";
  out << "fan-triangulated polygons: " << info.fan_triangulated_polygons << "\n";
  for (const std::string& note : info.notes) out << "note: " << note << "\n";
  out << "summary: ";
  if (c.is_closed_manifold()) {
    out << "closed orientable manifold";
  } else if (!c.components.empty() && c.degenerate_faces.empty() && c.duplicate_faces.empty() &&
             std::all_of(c.components.begin(), c.components.end(),
                         [](const ComponentCheck& cc) { return cc.genus >= 0; })) {
    out << "orientable manifold with boundary";
  } else {
    out << "has defects (see above)";
  }
  out << "\n";
}

const Register kRegister{
    Command{"check", "Report a mesh's topology (components, genus, boundary) and defects",
            [](CLI::App& app) -> std::function<int()> {
              auto path = std::make_shared<std::string>();
              auto json = std::make_shared<bool>(false);
              auto limit = std::make_shared<size_t>(10);
              app.add_option("MESH", *path, "Mesh file (.obj, .off, .ply, .stl)")->required();
              app.add_flag("--json", *json, "Print one JSON object instead of text");
              app.add_option("--list", *limit, "Show up to N element ids per defect (edges as a-b)")
                  ->default_val(10)
                  ->check(CLI::NonNegativeNumber);
              app.footer(kFieldHelp);
              return [path, json, limit]() {
                MeshReadInfo info;
                const Mesh mesh = read_mesh(*path, &info);
                const MeshCheck check = check_mesh(mesh);
                if (*json) {
                  std::cout << to_json(*path, info, check, *limit).dump(2) << "\n";
                } else {
                  print_text(std::cout, *path, info, check, *limit);
                }
                return 0;
              };
            }}};

}  // namespace
}  // namespace lsmap::cli
