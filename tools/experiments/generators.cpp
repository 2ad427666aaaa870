// The E2, E3 and E4 experiment pairs (see generators.h and data/README.md).
#include "generators.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/mesh/geodesic.h"
#include "lsmap/mesh/subdivide.h"
#include "lsmap/mesh/topology.h"
#include "mesh_ops.h"

namespace lsmap::experiments {
namespace {

// Binary PLY output (the generated meshes are large).
WriteOptions binary_ply() {
  WriteOptions w;
  w.binary = true;
  return w;
}

constexpr double kPi = 3.14159265358979323846;
using Json = nlohmann::ordered_json;

std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

void make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_input_error(dir, "", "cannot create the output folder: " + ec.message());
}

Mesh read_shared(const GeneratorOptions& o, const std::string& relative) {
  const std::string path = join(o.shared_data, relative);
  if (!std::filesystem::exists(path)) {
    throw_input_error(path, "", "missing shared input (set --data to the shared/data folder)");
  }
  return geometry_only(read_mesh(path), relative);
}

/// Topology summary of a generated mesh (what `lsmap check` reports).
Json topology_json(const Mesh& m) {
  const MeshCheck c = check_mesh(m);
  Json j;
  j["vertices"] = m.num_vertices();
  j["faces"] = m.num_faces();
  j["edges"] = c.edges;
  j["components"] = c.components.size();
  j["genus"] = c.components.size() == 1 ? c.components[0].genus : -1;
  j["boundary_loops"] = c.closed_boundary_loops;
  std::vector<Index> sizes;
  for (const auto& loop : c.boundary_loops) sizes.push_back(static_cast<Index>(loop.size()));
  j["boundary_loop_sizes"] = sizes;
  j["non_manifold_vertices"] = c.non_manifold_vertices.size();
  j["degenerate_faces"] = c.degenerate_faces.size();
  j["clean_single_surface"] = c.is_clean_single_surface();
  // Triangle quality q = 2 r_in / r_circ = (b+c-a)(c+a-b)(a+b-c) / (abc), 1 = equilateral.
  Scalar qsum = 0, qmin = 1;
  Index low = 0;
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Vec3 p0 = m.vertex(m.faces()(f, 0)), p1 = m.vertex(m.faces()(f, 1)),
               p2 = m.vertex(m.faces()(f, 2));
    const Scalar a = (p1 - p2).norm(), b = (p2 - p0).norm(), e = (p0 - p1).norm();
    const Scalar q = a * b * e > 0 ? (b + e - a) * (e + a - b) * (a + b - e) / (a * b * e) : 0;
    qsum += q;
    qmin = std::min(qmin, q);
    low += q < 0.1 ? 1 : 0;
  }
  j["quality_mean"] = m.num_faces() > 0 ? qsum / m.num_faces() : 0.0;
  j["quality_min"] = qmin;
  j["quality_below_0_1"] = low;
  return j;
}

/// Position normalised to the unit bounding box: (p − min) / diagonal.
Vec3 unit_box(const Mesh& m, const Vec3& p) { return (p - m.bbox_min()) / m.bbox_diagonal(); }

struct Pair {
  Index i, j;
};

void write_landmarks(const std::string& path, const std::string& header,
                     const std::vector<Pair>& pairs) {
  write_file_atomically(path, [&](std::ostream& os) {
    std::istringstream lines(header);
    for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
    for (const Pair& p : pairs) os << p.i << "," << p.j << "\n";
  });
}

// A dense ground-truth map (lsmap eval --gt-format dense): line v holds the
// vertex of m2 that m1's vertex v corresponds to, zero-based, no comments.
void write_dense_map(const std::string& path, const std::vector<Index>& map) {
  write_file_atomically(path, [&](std::ostream& os) {
    for (Index j : map) os << j << "\n";
  });
}

void write_json(const std::string& path, const Json& j) {
  write_file_atomically(path, [&](std::ostream& os) { os << j.dump(2) << "\n"; });
}

/// Distances between the landmark positions of the two meshes after each is
/// normalised to its unit bounding box; printed and returned as stats.
Json landmark_report(const std::string& name, const Mesh& m1, const Mesh& m2,
                     const std::vector<Pair>& pairs, const std::vector<Scalar>& extra,
                     const std::string& extra_name, bool verbose) {
  std::vector<Scalar> d;
  for (const Pair& p : pairs) {
    d.push_back((unit_box(m1, m1.vertex(p.i)) - unit_box(m2, m2.vertex(p.j))).norm());
  }
  Json j;
  Scalar sum = 0, mx = 0, sum_e = 0, mx_e = 0;
  for (Scalar x : d) sum += x, mx = std::max(mx, x);
  for (Scalar x : extra) sum_e += x, mx_e = std::max(mx_e, x);
  j["unit_box_distance_mean"] = d.empty() ? 0.0 : sum / static_cast<Scalar>(d.size());
  j["unit_box_distance_max"] = mx;
  if (!extra.empty()) {
    j[extra_name + "_mean"] = sum_e / static_cast<Scalar>(extra.size());
    j[extra_name + "_max"] = mx_e;
  }
  if (verbose) {
    std::cout << name << " landmarks (" << pairs.size()
              << " pairs), distance after normalising each mesh to its unit bounding box:\n";
    std::cout << "   #      m1      m2   unit-box" << (extra.empty() ? "" : "   " + extra_name)
              << "\n";
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      std::cout << std::setw(4) << k << std::setw(8) << pairs[k].i << std::setw(8) << pairs[k].j
                << std::fixed << std::setprecision(5) << std::setw(11) << d[k];
      if (!extra.empty()) std::cout << std::setw(11) << extra[k];
      std::cout << std::defaultfloat << "\n";
    }
    std::cout << "  unit-box distance: mean " << j["unit_box_distance_mean"].get<double>()
              << ", max " << mx << "\n";
    if (!extra.empty()) {
      std::cout << "  " << extra_name << ": mean " << j[extra_name + "_mean"].get<double>()
                << ", max " << mx_e << "\n";
    }
  }
  return j;
}

void print_mesh(const std::string& label, const Json& t) {
  std::cout << "  " << label << ": " << t["vertices"] << " vertices, " << t["faces"]
            << " faces, genus " << t["genus"] << ", " << t["boundary_loops"]
            << " boundary loop(s), clean " << (t["clean_single_surface"].get<bool>() ? "yes" : "no")
            << ", triangle quality mean " << t["quality_mean"].get<double>() << " min "
            << t["quality_min"].get<double>() << "\n";
}

/// Writes OUT/info.json of a generated pair: `info` (the keys "experiment" and
/// "recipe", then the generator's own parameters, in order), both meshes'
/// topology_json(), the landmark count and, unless `landmark_check` is empty,
/// the "landmark_check" it returns. When verbose, prints a heading and the
/// meshes' summaries first (landmark_check may print the landmark table).
void write_info(const GeneratorOptions& o, Json info, const Mesh& m1, const std::string& m1_label,
                const Mesh& m2, const std::string& m2_label, std::size_t landmarks,
                const std::function<Json()>& landmark_check) {
  info["m1"] = topology_json(m1);
  info["m2"] = topology_json(m2);
  info["landmarks"] = landmarks;
  if (o.verbose) {
    std::cout << info["experiment"].get<std::string>() << " -> " << o.out_dir << "\n";
    print_mesh(m1_label, info["m1"]);
    print_mesh(m2_label, info["m2"]);
  }
  if (landmark_check) info["landmark_check"] = landmark_check();
  write_json(join(o.out_dir, "info.json"), info);
}

Mesh torus(Scalar R, Scalar r, int nu, int nv) {
  Points p(nu * nv, 3);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const Scalar u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      p.row(j * nu + i) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
          r * std::sin(v);
    }
  }
  Triangles t(2 * nu * nv, 3);
  auto id = [nu, nv](int i, int j) { return static_cast<Index>((j % nv) * nu + (i % nu)); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const Index k = 2 * (j * nu + i);
      t.row(k) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      t.row(k + 1) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  }
  return Mesh(std::move(p), std::move(t), {}, {}, "torus");
}

}  // namespace

void generate_tori(const GeneratorOptions& o) {
  constexpr int nu = 40, nv = 25;
  make_dir(o.out_dir);
  const Mesh m1 = torus(1.0, 0.5, nu, nv);
  const Mesh m2 = torus(1.0, 0.2, nu, nv);
  // 4 x 4 parameter grid: u index 0, 10, 20, 30 (every 90°), v index 0, 6, 13, 19
  // (0°, 86.4°, 187.2°, 273.6°: outer equator, top, inner side, bottom).
  std::vector<Pair> pairs;
  for (int j : {0, 6, 13, 19}) {
    for (int i : {0, 10, 20, 30}) pairs.push_back({j * nu + i, j * nu + i});
  }
  write_mesh(join(o.out_dir, "m1.off"), m1);
  write_mesh(join(o.out_dir, "m2.off"), m2);
  write_landmarks(join(o.out_dir, "landmarks.csv"),
                  "lsmap-experiments tori: E2 analogue (thesis: Large Torus <-> Small Torus, 16 "
                  "landmarks)\n"
                  "m1.off: torus R=1 r=0.5, m2.off: torus R=1 r=0.2, both a 40 x 25 grid "
                  "(vertex j*40+i at u=2pi i/40, v=2pi j/25)\n"
                  "pairs: i in {0,10,20,30} x j in {0,6,13,19}, the same parameters on both\n"
                  "i,j = vertex of m1 <-> vertex of m2, zero-based",
                  pairs);
  const Json info{
      {"experiment", "E2"},
      {"recipe",
       "m1: torus R=1, r=0.5; m2: torus R=1, r=0.2; 40 (around the ring) x 25 (around the tube) "
       "parametric grid, vertex j*40+i at u=2*pi*i/40, v=2*pi*j/25, quads split along "
       "(i,j)-(i+1,j+1); "
       "16 landmarks at i in {0,10,20,30} x j in {0,6,13,19} on both"}};
  write_info(o, info, m1, "m1 (large torus)", m2, "m2 (small torus)", pairs.size(),
             [&] { return landmark_report("E2", m1, m2, pairs, {}, "", o.verbose); });
}

void generate_e3(const GeneratorOptions& o) {
  const Mesh src = read_shared(o, "paper-substitutes/armadillo-43k/armadillo.obj");
  const Mesh remesh = read_shared(o, "paper-substitutes/armadillo-15k/armadillo.obj");
  make_dir(o.out_dir);

  // The warp: a twist about the vertical (y) axis growing smoothly from 0 at the
  // feet to 35° at the top, then a sideways (x) bend of 12% of the height at the
  // top, growing with the square of the height. Both are injective.
  const Vec3 lo = src.bbox_min(), hi = src.bbox_max();
  const Vec3 c = 0.5 * (lo + hi);
  const Scalar h = hi.y() - lo.y();
  const Scalar twist = 35.0 * kPi / 180.0, bend = 0.12;
  auto warp = [=](const Vec3& p) {
    const Scalar t = std::clamp((p.y() - lo.y()) / h, 0.0, 1.0);
    const Scalar s = t * t * (3 - 2 * t);
    const Scalar a = twist * s, ca = std::cos(a), sa = std::sin(a);
    const Scalar x = p.x() - c.x(), z = p.z() - c.z();
    return Vec3(c.x() + ca * x - sa * z + bend * h * t * t, p.y(), c.z() + sa * x + ca * z);
  };

  const Mesh m1 = geometry_only(loop_subdivide(src), "e3/m1");
  const Mesh m2 = geometry_only(warped(loop_subdivide(sqrt3_subdivide(remesh)), warp), "e3/m2");

  const std::vector<Index> sites = farthest_point_sample(src, 41);
  Points q1(static_cast<Index>(sites.size()), 3), q2(static_cast<Index>(sites.size()), 3);
  for (std::size_t k = 0; k < sites.size(); ++k) {
    q1.row(static_cast<Index>(k)) = src.vertices().row(sites[k]);
    q2.row(static_cast<Index>(k)) = warp(src.vertex(sites[k])).transpose();
  }
  const std::vector<Index> l1 = nearest_vertices(m1, q1), l2 = nearest_vertices(m2, q2);
  std::vector<Pair> pairs;
  std::vector<Scalar> residual;  // |warp(m1 landmark) - m2 landmark| / diagonal of m2
  for (std::size_t k = 0; k < sites.size(); ++k) {
    pairs.push_back({l1[k], l2[k]});
    residual.push_back((warp(m1.vertex(l1[k])) - m2.vertex(l2[k])).norm() / m2.bbox_diagonal());
  }

  write_mesh(join(o.out_dir, "m1.ply"), m1, binary_ply());
  write_mesh(join(o.out_dir, "m2.ply"), m2, binary_ply());
  // Ground truth: m1's vertex v corresponds to the vertex of m2 nearest to warp(v).
  write_dense_map(join(o.out_dir, "ground_truth.txt"),
                  nearest_vertices(m2, warped(m1, warp).vertices()));
  const std::string recipe =
      "m1: armadillo-43k (43243 v) Loop-subdivided once; m2: armadillo-15k remesh (14587 v), "
      "sqrt(3)-subdivided once then Loop-subdivided once (different connectivity), then warped: "
      "twist about the vertical axis through the bbox centre of armadillo-43k, angle "
      "35deg*smoothstep(t), t = (y - ymin)/height, plus x += 0.12*height*t^2; landmarks: 41 "
      "farthest-point samples (edge-graph distance, first = farthest vertex from the bbox centre) "
      "on armadillo-43k, each mapped to the nearest vertex of m1 and the nearest vertex of m2 to "
      "its warped position";
  write_landmarks(join(o.out_dir, "landmarks.csv"),
                  "lsmap-experiments e3: E3 analogue (thesis: Armadillo 172974 v <-> Deformed "
                  "Armadillo 165954 v, 41 landmarks)\n" +
                      recipe + "\ni,j = vertex of m1.ply <-> vertex of m2.ply, zero-based",
                  pairs);
  write_info(o, Json{{"experiment", "E3"}, {"recipe", recipe}}, m1, "m1 (armadillo)", m2,
             "m2 (deformed armadillo)", pairs.size(), [&] {
               return landmark_report("E3", m1, m2, pairs, residual, "warp_residual", o.verbose);
             });
}

void generate_e4(const GeneratorOptions& o) {
  const Mesh base = read_shared(o, "topology/pairs/falconstatue/falconstatue.obj");
  make_dir(o.out_dir);

  // The hole: a geodesic (edge-graph) disc of radius 1.5% of the bbox diagonal
  // around the topmost vertex of the statue (highest y, lowest id on ties).
  Index tip = 0;
  for (Index v = 1; v < base.num_vertices(); ++v) {
    if (base.vertices()(v, 1) > base.vertices()(tip, 1)) tip = v;
  }
  const Scalar radius = 0.015 * base.bbox_diagonal();

  const Mesh m1 = geometry_only(matched_bisect(base), "e4/m1");
  const Mesh loop = loop_subdivide(base);  // base vertex i is vertex i of `loop`
  const Vector dl = EdgeGraphGeodesics(loop).distances_from(tip);
  std::vector<bool> keep(static_cast<std::size_t>(loop.num_faces()), true);
  for (Index f = 0; f < loop.num_faces(); ++f) {
    bool inside = true;
    for (int k = 0; k < 3; ++k) inside = inside && dl[loop.faces()(f, k)] < radius;
    keep[static_cast<std::size_t>(f)] = !inside;
  }
  const Mesh m2 = geometry_only(keep_faces(loop, keep), "e4/m2");
  {
    const MeshCheck c = check_mesh(m2);
    if (c.closed_boundary_loops != 1 || !c.non_manifold_vertices.empty() ||
        !c.is_clean_single_surface()) {
      throw NumericalError("e4: cutting the hole did not leave one clean boundary loop");
    }
  }

  // Landmarks: farthest-point samples on the base away from the hole (3 radii).
  const Vector db = EdgeGraphGeodesics(base).distances_from(tip);
  std::vector<bool> allowed(static_cast<std::size_t>(base.num_vertices()));
  for (Index v = 0; v < base.num_vertices(); ++v) {
    allowed[static_cast<std::size_t>(v)] = db[v] >= 3 * radius;
  }
  const std::vector<Index> sites = farthest_point_sample(base, 53, allowed);
  Points q(static_cast<Index>(sites.size()), 3);
  for (std::size_t k = 0; k < sites.size(); ++k) {
    q.row(static_cast<Index>(k)) = base.vertices().row(sites[k]);
  }
  const std::vector<Index> l1 = nearest_vertices(m1, q), l2 = nearest_vertices(m2, q);
  std::vector<Pair> pairs;
  std::vector<Scalar> hole_distance;  // |m1 landmark - tip| / diagonal
  std::vector<Scalar> space;          // |m1 landmark - m2 landmark| / diagonal of m2 (same frame)
  for (std::size_t k = 0; k < sites.size(); ++k) {
    pairs.push_back({l1[k], l2[k]});
    space.push_back((m1.vertex(l1[k]) - m2.vertex(l2[k])).norm() / m2.bbox_diagonal());
    hole_distance.push_back((m1.vertex(l1[k]) - base.vertex(tip)).norm() / base.bbox_diagonal());
  }

  write_mesh(join(o.out_dir, "m1.ply"), m1, binary_ply());
  write_mesh(join(o.out_dir, "m2.ply"), m2, binary_ply());
  // Ground truth: same frame, so m1's vertex v corresponds to m2's nearest vertex.
  write_dense_map(join(o.out_dir, "ground_truth.txt"), nearest_vertices(m2, m1.vertices()));
  std::ostringstream recipe;
  recipe << "m1: falconstatue.obj (25839 v, closed) refined by matched bisection (faces paired "
            "across edges, longest shared edges first; each matched pair split in 2+2 through "
            "its shared edge's midpoint, unmatched faces split in 3 at the centroid; the surface "
            "does not move); m2: falconstatue.obj Loop-subdivided once, then a small hole cut: "
            "the faces whose three vertices lie within edge-graph distance 0.015*diagonal of the "
            "topmost vertex (base vertex "
         << tip
         << ") removed; landmarks: 53 farthest-point samples (edge-graph distance) on "
            "falconstatue.obj at least 3 hole radii from the hole, each mapped to the nearest "
            "vertex of m1 and of m2";
  write_landmarks(join(o.out_dir, "landmarks.csv"),
                  "lsmap-experiments e4: E4 analogue (thesis: Left Hand 53054 v <-> Right Hand "
                  "112729 v with a small hole at a finger tip, 53 landmarks)\n" +
                      recipe.str() + "\ni,j = vertex of m1.ply <-> vertex of m2.ply, zero-based",
                  pairs);
  const Index removed_faces = loop.num_faces() - m2.num_faces();
  const Json info{{"experiment", "E4"},
                  {"recipe", recipe.str()},
                  {"hole_centre_base_vertex", tip},
                  {"hole_radius", radius},
                  {"removed_faces", removed_faces}};
  write_info(
      o, info, m1, "m1 (closed, matched bisection)", m2, "m2 (Loop, with hole)", pairs.size(), [&] {
        if (o.verbose) {  // the last line of the mesh summary
          std::cout << "  hole: " << removed_faces << " faces removed around base vertex " << tip
                    << "\n";
        }
        Json check = landmark_report("E4", m1, m2, pairs, space, "same_frame_distance", o.verbose);
        Scalar nearest_hole = 1e300;
        for (Scalar x : hole_distance) nearest_hole = std::min(nearest_hole, x);
        check["min_distance_to_hole"] = nearest_hole;
        return check;
      });
}

void generate_million(const GeneratorOptions& o) {
  const Mesh a = read_shared(o, "gt-correspondence/tosca/david0.off");
  const Mesh b = read_shared(o, "gt-correspondence/tosca/david1.off");
  make_dir(o.out_dir);
  const Mesh m1 = geometry_only(loop_subdivide(loop_subdivide(a)), "million/m1");
  const Mesh m2 = geometry_only(loop_subdivide(loop_subdivide(b)), "million/m2");
  // Loop subdivision keeps the old vertices first, in order: base vertex i is vertex i.
  std::vector<Pair> pairs;
  for (Index v : farthest_point_sample(a, 30)) pairs.push_back({v, v});
  write_mesh(join(o.out_dir, "m1.ply"), m1, binary_ply());
  write_mesh(join(o.out_dir, "m2.ply"), m2, binary_ply());
  const std::string recipe =
      "TOSCA david0 and david1 (52565 v each, identity correspondence) Loop-subdivided twice; "
      "landmarks: 30 farthest-point samples (edge-graph distance) on david0, paired with the same "
      "vertex of david1; ground truth: identity";
  write_landmarks(join(o.out_dir, "landmarks.csv"),
                  "lsmap-experiments million: the ~1M-vertex pair of issue 5\n" + recipe +
                      "\ni,j = vertex of m1.ply <-> vertex of m2.ply, zero-based",
                  pairs);
  write_info(o, Json{{"experiment", "million"}, {"recipe", recipe}}, m1, "m1 (david0, Loop x2)", m2,
             "m2 (david1, Loop x2)", pairs.size(), {});
}

}  // namespace lsmap::experiments
