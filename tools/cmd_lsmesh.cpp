// lsmap lsmesh: least-squares mesh of one mesh from a set of its own vertices
// (thesis §5.1, Fig. 5.1), with a JSON report of errors and timings.
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "cli_inputs.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/lsmesh/least_squares_mesh.h"
#include "lsmap/lsmesh/sampling.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/mesh/unit_frame.h"
#include "lsmap/spatial/surface_index.h"
#include "output_stage.h"
#include "text_table.h"

namespace lsmap::cli {
namespace {

struct LsmeshArgs {
  std::string mesh, constraints, out, laplacian = "combinatorial", sampling = "fps", report,
                                      progress = "auto", memory_cap;
  double alpha = kDefaultAlpha;
  std::uint64_t seed = 1;
  int threads = 0;
};

// "--constraints": a count, a comma-separated list of counts, or a file of vertex indices.
bool parse_counts(const std::string& text, std::vector<Index>& counts) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos) return false;
    // Counts beyond Index would wrap (4294967297 -> 1) or throw out_of_range.
    long long k = 0;
    const auto r = std::from_chars(item.data(), item.data() + item.size(), k);
    if (r.ec != std::errc() || k > std::numeric_limits<Index>::max()) {
      throw UsageError("--constraints: " + item.substr(0, 30) + (item.size() > 30 ? "..." : "") +
                       " is too large; expected a count of at most " +
                       std::to_string(std::numeric_limits<Index>::max()) +
                       " (and at most the mesh's vertex count)");
    }
    counts.push_back(static_cast<Index>(k));
  }
  return !counts.empty();
}

std::vector<Index> read_index_file(const std::string& path, Index n) {
  std::vector<Index> ids;
  for (const TableRow& row : read_table(path, Separators::commas_or_blanks)) {
    for (const std::string& field : row.fields) {
      ids.push_back(parse_vertex(path, row.line, field, n, "the mesh"));
    }
  }
  if (ids.empty()) throw_input_error(path, "", "no vertex indices; expected at least one");
  return ids;
}

std::string out_path(const std::string& out, Index k, bool several) {
  if (!several) return out;
  const std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + "_k" + std::to_string(k) + p.extension().string()))
      .string();
}

int run_lsmesh(const LsmeshArgs& a) {
  const ThreadLimit limit(a.threads);
  const ProgressCallback progress = make_progress(a.progress);
  LsMeshOptions opt;
  opt.laplacian = parse_laplacian_type(a.laplacian);
  opt.alpha = a.alpha;
  opt.solver.memory_limit_bytes = resolve_memory_cap(a.memory_cap);
  Timer total;
  Timer t;
  const Mesh input = read_mesh(a.mesh);
  const double load_s = t.seconds();
  // Computed in the mesh's unit frame (any finite scale, issue 15), written
  // back in its units; errors are relative to the diagonal either way.
  const UnitFrame frame = unit_frame(input);
  const Mesh mesh = input.with_vertices(frame.to_unit(input.vertices()));
  const std::vector<Index> isolated = unreferenced_vertices(mesh);

  std::vector<Index> counts;
  std::vector<std::vector<Index>> sets;
  if (parse_counts(a.constraints, counts)) {
    for (Index k : counts) {
      if (k < 1) throw UsageError("--constraints: expected at least 1");
      sets.push_back(a.sampling == "fps" ? farthest_point_sampling(mesh, k)
                                         : random_sampling(mesh, k, a.seed));
    }
  } else {
    sets.push_back(read_index_file(a.constraints, mesh.num_vertices()));
  }

  const double diag = mesh.bbox_diagonal();
  // Every output goes through one stage: all of them appear, or none (row 32).
  OutputStage stage;
  for (const std::string& file : {a.out, a.report}) {
    const auto parent = std::filesystem::path(file).parent_path();
    if (!file.empty() && !parent.empty()) stage.create_folder(parent.string());
  }
  t.reset();
  LeastSquaresMesh system(mesh, opt);
  const SurfaceIndex surface(mesh);
  nlohmann::json runs = nlohmann::json::array();
  for (size_t s = 0; s < sets.size(); ++s) {
    report_progress(progress, "lsmesh", static_cast<double>(s), static_cast<double>(sets.size()));
    std::vector<MeshPoint> points;
    for (Index v : sets[s]) points.push_back(MeshPoint::at_vertex(v));
    // Isolated vertices have no Laplacian row: pin them where they are.
    for (Index v : isolated) points.push_back(MeshPoint::at_vertex(v));
    Points targets(static_cast<Index>(points.size()), 3);
    for (size_t j = 0; j < points.size(); ++j) {
      targets.row(static_cast<Index>(j)) = mesh.vertices().row(points[j].vertices[0]);
    }
    Timer ts;
    system.set_constraints(points);
    const double factor_s = ts.seconds();
    ts.reset();
    const Points x = system.solve(targets);
    const double solve_s = ts.seconds();

    const Vector vertex_err = (x - mesh.vertices()).rowwise().norm() / diag;
    const auto hits = surface.closest_points(x);
    Vector surf_err(static_cast<Index>(hits.size()));
    for (size_t i = 0; i < hits.size(); ++i)
      surf_err[static_cast<Index>(i)] = hits[i].distance / diag;
    double constrained_max = 0;
    for (Index v : sets[s]) constrained_max = std::max(constrained_max, vertex_err[v]);

    const std::string path = out_path(a.out, static_cast<Index>(sets[s].size()), sets.size() > 1);
    const Points in_units = frame.from_unit(x);
    if (!in_units.allFinite()) {
      throw_input_error(a.mesh, "",
                        "the least-squares mesh has coordinates beyond the largest double in this "
                        "mesh's units; expected a mesh that leaves room around its bounding box");
    }
    write_mesh(stage.path_for(path), input.with_vertices(in_units));
    const SolverInfo info = system.solver().info();
    runs.push_back({{"constraints", sets[s].size()},
                    {"pinned_isolated_vertices", isolated.size()},
                    {"output", path},
                    {"vertex_error",
                     {{"mean", vertex_err.mean()},
                      {"rms", std::sqrt(vertex_err.squaredNorm() / vertex_err.size())},
                      {"max", vertex_err.maxCoeff()}}},
                    {"surface_error",
                     {{"mean", surf_err.mean()},
                      {"rms", std::sqrt(surf_err.squaredNorm() / surf_err.size())},
                      {"max", surf_err.maxCoeff()}}},
                    {"constrained_max_error", constrained_max},
                    {"factor_nnz", info.factor_nnz},
                    {"timings_s",
                     {{"analyze", info.analyze_seconds},
                      {"factorize", info.factorize_seconds},
                      {"analyze_factorize", factor_s},
                      {"solve_xyz", solve_s}}}});
    std::cout << "lsmesh: " << sets[s].size() << " constraints: mean vertex error "
              << vertex_err.mean() * 100 << "% of diagonal, max " << vertex_err.maxCoeff() * 100
              << "%, constrained max " << constrained_max << " -> " << path << "\n";
  }
  report_progress(progress, "lsmesh", static_cast<double>(sets.size()),
                  static_cast<double>(sets.size()));
  nlohmann::json report = {{"command", "lsmesh"},
                           {"threads", limit.threads()},
                           {"mesh",
                            {{"path", a.mesh},
                             {"vertices", mesh.num_vertices()},
                             {"faces", mesh.num_faces()},
                             {"bbox_diagonal", diag}}},
                           {"laplacian", to_string(opt.laplacian)},
                           {"alpha", opt.alpha},
                           {"sampling", counts.empty() ? "file" : a.sampling},
                           {"errors_are", "fractions of the bounding-box diagonal"},
                           {"runs", runs},
                           {"timings_s",
                            {{"load", load_s},
                             {"setup_laplacian", system.setup_seconds()},
                             {"total", total.seconds()}}}};
  if (!a.report.empty()) {
    write_file_atomically(stage.path_for(a.report),
                          [&](std::ostream& os) { os << report.dump(2) << "\n"; });
  }
  stage.commit();
  return 0;
}

const Register reg{Command{
    "lsmesh", "Least-squares mesh (thesis 5.1): rebuild MESH from a subset of its own vertices",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<LsmeshArgs>();
      app.add_option("mesh", a->mesh, "Input mesh (OBJ, OFF, PLY, STL)")->required();
      app.add_option("--constraints,-c", a->constraints,
                     "Number of constrained vertices (or a comma list such as 10,100,1000), or a "
                     "file of vertex indices (0-based, whitespace separated, # comments)")
          ->required();
      app.add_option("--out,-o", a->out,
                     "Output mesh (.obj/.off/.ply); with several counts, _k<N> is added before "
                     "the extension")
          ->required();
      app.add_option("--laplacian", a->laplacian,
                     "combinatorial (default), cotangent, normalized-cotangent, "
                     "symmetrized-cotangent, dec");
      app.add_option("--sampling", a->sampling, "fps (farthest point, default) or random")
          ->check(CLI::IsMember({"fps", "random"}));
      app.add_option("--seed", a->seed, "Seed of --sampling random");
      app.add_option("--alpha", a->alpha, "Constraint weight")->capture_default_str();
      app.add_option("--report", a->report, "Write a JSON report here");
      app.add_option("--threads", a->threads, "Threads (default: all cores)");
      add_progress_option(app, a->progress);
      add_memory_cap_option(app, a->memory_cap);
      return [a] { return run_lsmesh(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
