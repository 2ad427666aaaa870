// lsmap transfer: detail transfer between the meshes of a `lsmap map` result
// (thesis §5.3.3 basis change, or pointwise through M1'/M2').
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "cli_inputs.h"
#include "figure_support.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/metrics/transfer_error.h"
#include "lsmap/render/figures.h"
#include "lsmap/render/png.h"
#include "lsmap/transfer/basis_transfer.h"
#include "lsmap/transfer/point_map_transfer.h"
#include "lsmap/transfer/pointwise_transfer.h"
#include "map_folder.h"
#include "output_stage.h"
#include "text_table.h"

namespace lsmap::cli {
namespace {

struct TransferArgs {
  std::string map_dir, field, out, method = "pointwise", m1, m2, truth, picture, report, unmatched,
                                   memory_cap;
  int from = 1, threads = 0;
  Index block = 64;
  double max_dist = std::numeric_limits<double>::infinity();
  double fill = std::numeric_limits<double>::quiet_NaN();
  bool colors = false, uv = false, normals = false;
  std::vector<std::string> panels;
};

/// What --out receives.
enum class OutKind {
  field_csv,  ///< the field as CSV, one row per target vertex
  field_ply,  ///< the target mesh with the field as PLY vertex properties field_0, field_1, ...
  mesh        ///< the target mesh with the transferred attributes (.obj/.off/.ply)
};

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// The options and the --out extension, before anything is read.
/// @throws UsageError for a missing or doubled choice of what to transfer, or an
///         --out format that cannot hold it.
OutKind check_arguments(const TransferArgs& a) {
  const bool attributes = a.colors || a.uv || a.normals;
  if (attributes == !a.field.empty()) {
    throw UsageError(
        "transfer: give either --field FILE or one or more of --colors, --uv, --normals");
  }
  const std::string ext = extension_of(a.out);
  if (!a.field.empty()) {
    if (ext == ".ply") return OutKind::field_ply;
    if (ext == ".obj" || ext == ".off" || ext == ".stl") {
      throw UsageError("transfer --field: --out " + a.out + ": " + ext.substr(1) +
                       " cannot hold a per-vertex field; expected .csv (one row per target "
                       "vertex) or .ply (the target mesh with the field as vertex properties)");
    }
    return OutKind::field_csv;
  }
  if (ext != ".obj" && ext != ".off" && ext != ".ply") {
    throw UsageError("transfer --colors/--uv/--normals: --out " + a.out +
                     ": expected a mesh file (.obj, .off or .ply) to hold the target with the "
                     "transferred attributes");
  }
  return OutKind::mesh;
}

/// The map's meshes and which one is the source.
struct Inputs {
  MapFolder folder;
  Mesh m1, m2;
  bool forward;                           ///< M1 -> M2
  std::array<ObjMaterials, 2> materials;  ///< of M1, M2 (OBJ inputs; issue 14)
  std::array<std::string, 2> paths;
  const Mesh& source() const { return forward ? m1 : m2; }
  const Mesh& target() const { return forward ? m2 : m1; }
};

Inputs load_inputs(const TransferArgs& a) {
  MapFolder folder(a.map_dir);
  const std::string p1 = a.m1.empty() ? folder.input_path(1) : a.m1;
  const std::string p2 = a.m2.empty() ? folder.input_path(2) : a.m2;
  MeshReadInfo i1, i2;
  Mesh m1 = read_mesh(p1, &i1);
  Mesh m2 = read_mesh(p2, &i2);
  return Inputs{std::move(folder),
                std::move(m1),
                std::move(m2),
                a.from == 1,
                {i1.obj_materials, i2.obj_materials},
                {p1, p2}};
}

/// The materials of a transferred OBJ (issue 14): the target's own (its faces),
/// or with --uv the source's library and material, since the UVs now index the
/// source's texture (its first material on every face, with a note if it had more).
ObjMaterials transferred_materials(const TransferArgs& a, const Inputs& in,
                                   std::vector<std::string>& notes) {
  const int src = in.forward ? 0 : 1, tgt = 1 - src;
  if (!a.uv) return obj_materials_for(in.materials[tgt], in.paths[tgt], a.out);
  ObjMaterials m = obj_materials_for(in.materials[src], in.paths[src], a.out);
  if (m.uses.size() > 1) {
    notes.push_back(in.paths[src] + " uses " + std::to_string(m.uses.size()) +
                    " materials; the transferred UVs are written with the first, '" +
                    m.uses[0].second + "', on every face");
  }
  if (!m.uses.empty()) m.uses.resize(1);
  if (!m.uses.empty()) m.uses[0].first = 0;
  return m;
}

/// What the loaded source can give: refuses, before computing, an attribute the
/// source lacks and UVs that --out cannot keep (per-corner UVs into OFF).
/// @throws InputError for a missing attribute; UsageError for UVs OFF cannot hold.
void check_source_has(const TransferArgs& a, const Mesh& src) {
  if (a.colors && src.attributes().colors.rows() == 0)
    throw_input_error(src.source(), "", "has no vertex colours to transfer");
  if (a.normals && src.attributes().normals.rows() == 0)
    throw_input_error(src.source(), "", "has no vertex normals to transfer");
  if (a.uv && a.method == "pointwise" && !src.corner_uvs().empty() &&
      extension_of(a.out) == ".off") {
    throw UsageError("transfer --uv: --out " + a.out + ": " + src.source() +
                     " has per-corner UVs, which pointwise transfer keeps and OFF cannot hold; "
                     "expected .obj or .ply (or --method basis for per-vertex UVs)");
  }
}

/// The chosen method, set up and ready to apply to fields on the source.
struct Method {
  std::unique_ptr<MapBasisTransfer> basis;
  std::unique_ptr<PointwiseTransfer> pointwise;
  std::function<Matrix(const Matrix&)> apply;
};

Method prepare_basis(const TransferArgs& a, const Inputs& in, std::size_t memory_cap,
                     nlohmann::json& info) {
  const Landmarks pairs = in.folder.read_correspondences(in.m1, in.m2);
  LsMeshOptions system;
  system.laplacian = parse_laplacian_type(in.folder.laplacian());
  system.alpha = in.folder.alpha();
  system.solver.memory_limit_bytes = memory_cap;
  BasisTransferOptions options;
  options.block_columns = a.block;
  options.memory_limit_bytes = memory_cap;
  Method m;
  m.basis = std::make_unique<MapBasisTransfer>(in.m1, in.m2, pairs, system, options);
  MapBasisTransfer* basis = m.basis.get();
  const bool forward = in.forward;
  m.apply = [basis, forward](const Matrix& x) {
    return forward ? basis->transfer_1_to_2(x) : basis->transfer_2_to_1(x);
  };
  info["constraints"] = pairs.size();
  return m;
}

// The folder's own dense map: each target vertex's point on the source
// (m2_to_m1.csv for M1 -> M2), as lsmap map computed it. Nothing is projected.
Method prepare_dense(const Inputs& in) {
  const MapDirection direction = in.forward ? MapDirection::m2_to_m1 : MapDirection::m1_to_m2;
  Method m;
  auto shared = std::make_shared<const std::vector<MeshPoint>>(
      in.folder.required_point_map(direction, in.target().num_vertices(), in.source(),
                                   "--method dense", "use --method pointwise to project instead"));
  const Mesh* source = &in.source();
  m.apply = [shared, source](const Matrix& x) {
    return transfer_through_points(*source, *shared, x);
  };
  return m;
}

Method prepare_pointwise(const TransferArgs& a, const Inputs& in, nlohmann::json& info) {
  const Mesh mapped = in.folder.read_mapped(
      in.forward ? MapDirection::m1_to_m2 : MapDirection::m2_to_m1, in.source());
  PointwiseOptions options;
  options.max_distance_fraction = a.max_dist;
  options.fill = a.fill;
  Method m;
  m.pointwise = std::make_unique<PointwiseTransfer>(in.source().with_vertices(mapped.vertices()),
                                                    in.target(), options);
  PointwiseTransfer* pointwise = m.pointwise.get();
  m.apply = [pointwise](const Matrix& x) { return pointwise->transfer(x); };
  const auto& unmatched = pointwise->match().unmatched;
  info["unmatched"] = unmatched.size();
  if (!unmatched.empty()) {
    std::cerr << "lsmap transfer: note: " << unmatched.size() << " of "
              << in.target().num_vertices() << " target vertices found no source within "
              << a.max_dist << " of the diagonal (rows filled with " << a.fill << ")";
    if (a.unmatched.empty()) std::cerr << "; list them with --unmatched FILE";
    std::cerr << "\n";
  }
  return m;
}

std::string field_csv(const Matrix& g) {
  std::string s;
  s.reserve(static_cast<size_t>(g.size()) * 12);
  char buf[64];
  for (Index i = 0; i < g.rows(); ++i) {
    for (Index j = 0; j < g.cols(); ++j) {
      if (j) s += ',';
      if (std::isnan(g(i, j))) {
        s += "nan";
      } else {
        const auto r = std::to_chars(buf, buf + sizeof buf, g(i, j));
        s.append(buf, r.ptr);
      }
    }
    s += '\n';
  }
  return s;
}

/// g with its non-finite entries (unmatched rows) replaced by zero.
Matrix finite_or_zero(Matrix g) {
  for (Index i = 0; i < g.rows(); ++i)
    for (Index j = 0; j < g.cols(); ++j)
      if (!std::isfinite(g(i, j))) g(i, j) = 0;
  return g;
}

/// --truth: the relative L2 errors of g against the ground-truth field.
void compare_with_truth(const std::string& truth_path, const Matrix& g, const Mesh& tgt,
                        nlohmann::json& info) {
  const Matrix truth =
      read_matrix_csv(truth_path, tgt.num_vertices(), "one per vertex of the target mesh");
  if (truth.cols() != g.cols())
    throw_input_error(
        truth_path, "",
        "has " + std::to_string(truth.cols()) + " columns, expected " + std::to_string(g.cols()));
  const Matrix gg = finite_or_zero(g);  // unmatched rows count as zero
  const TransferError e = transfer_error(gg, truth);
  const TransferError ea = transfer_error(gg, truth, tgt);
  info["error_l2"] = e.overall;
  info["error_l2_area"] = ea.overall;
  std::cout << "lsmap transfer: relative L2 error " << e.overall << " (area-weighted " << ea.overall
            << ")\n";
}

/// --picture: column 0 of f on the source, of g (and of each --panel) on the target.
std::vector<unsigned char> field_picture(const TransferArgs& a, const Inputs& in, const Matrix& f,
                                         const Matrix& g) {
  std::vector<FieldPanel> panels;
  panels.push_back({&in.source(), f.col(0), {}, "f on M" + std::to_string(a.from)});
  panels.push_back({&in.target(),
                    Vector(finite_or_zero(g.col(0))),
                    {},
                    a.method + " on M" + std::to_string(in.forward ? 2 : 1)});
  for (const std::string& extra : a.panels) {
    const Matrix e =
        read_matrix_csv(extra, in.target().num_vertices(), "one per vertex of the target mesh");
    panels.push_back({&in.target(), e.col(0), {}, std::filesystem::path(extra).stem().string()});
  }
  FigureOptions options;
  options.layout.font = load_figure_font();
  options.panel_width = options.panel_height = 360;
  return encode_png(transfer_picture(panels, options));
}

/// Stages --out for a field: CSV, or the target mesh with the field's columns
/// as PLY vertex properties field_0, field_1, ...
void stage_field(const std::string& out, OutKind kind, const Mesh& tgt, const Matrix& g,
                 OutputStage& stage) {
  if (kind == OutKind::field_csv) {
    write_text(stage.path_for(out), field_csv(g));
    return;
  }
  WriteOptions options;
  for (Index j = 0; j < g.cols(); ++j) {
    options.ply_vertex_properties.emplace_back("field_" + std::to_string(j), g.col(j));
  }
  write_ply(stage.path_for(out), tgt, options);
}

/// Per-vertex UVs of a mesh: its own, or the average of its corner UVs (seams lost).
Matrix vertex_uvs(const Mesh& m, const std::string& method, std::vector<std::string>& notes) {
  if (m.attributes().uvs.rows() > 0) return m.attributes().uvs;
  const CornerUVs& cu = m.corner_uvs();
  if (cu.empty()) throw_input_error(m.source(), "", "has no texture coordinates to transfer");
  Matrix uv = Matrix::Zero(m.num_vertices(), 2);
  Vector count = Vector::Zero(m.num_vertices());
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      uv.row(m.faces()(f, c)) += cu.uv.row(cu.faces(f, c));
      count[m.faces()(f, c)] += 1;
    }
  for (Index v = 0; v < uv.rows(); ++v)
    if (count[v] > 0) uv.row(v) /= count[v];
  notes.push_back("per-corner UVs of " + m.source() + " averaged per vertex for the " + method +
                  " method (seams are lost; use "
                  "--method pointwise to keep them)");
  return uv;
}

/// The target mesh with the asked attributes carried over from the source.
Mesh transferred_attributes(const TransferArgs& a, const Inputs& in, const Method& method,
                            std::vector<std::string>& notes) {
  const Mesh& src = in.source();
  const Mesh& tgt = in.target();
  VertexAttributes attr = tgt.attributes();
  CornerUVs corner = tgt.corner_uvs();
  if (a.colors) {
    Matrix g = method.apply(src.attributes().colors);
    for (Index i = 0; i < g.rows(); ++i)
      for (Index j = 0; j < g.cols(); ++j)
        g(i, j) = std::isfinite(g(i, j)) ? std::clamp(g(i, j), 0.0, 1.0) : 0.5;
    attr.colors = g;
  }
  if (a.normals) {
    attr.normals = renormalize(Points(method.apply(src.attributes().normals)), vertex_normals(tgt));
  }
  if (a.uv) {
    if (method.pointwise && !src.corner_uvs().empty()) {
      corner = method.pointwise->transfer_corner_uvs();
      corner.uv = finite_or_zero(corner.uv);
      attr.uvs.resize(0, 2);
    } else {
      attr.uvs = finite_or_zero(method.apply(vertex_uvs(src, a.method, notes)));
      corner = CornerUVs{};
    }
  }
  return Mesh(tgt.vertices(), tgt.faces(), attr, corner, a.out);
}

void stage_bytes(const std::string& path, const std::vector<unsigned char>& bytes,
                 OutputStage& stage) {
  write_file_atomically(stage.path_for(path), [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  });
}

/// --unmatched: the target vertices the pointwise method found no source for.
void stage_unmatched(const std::string& path, const PointwiseTransfer& pointwise,
                     OutputStage& stage) {
  std::string s = "# target vertices without a source (0-based)\n";
  for (Index v : pointwise.match().unmatched) s += std::to_string(v) + "\n";
  write_text(stage.path_for(path), s);
}

int run_transfer(const TransferArgs& a) {
  const ThreadLimit limit(a.threads);
  const OutKind out_kind = check_arguments(a);
  const std::size_t memory_cap = resolve_memory_cap(a.memory_cap);
  Timer total, t;
  const Inputs in = load_inputs(a);
  const Matrix f = a.field.empty() ? Matrix()
                                   : read_matrix_csv(a.field, in.source().num_vertices(),
                                                     "one per vertex of the source mesh");
  if (a.field.empty()) check_source_has(a, in.source());
  const double load_s = t.seconds();

  t = Timer();
  nlohmann::json info = {{"method", a.method}, {"from", a.from}, {"threads", limit.threads()}};
  const Method method = a.method == "basis"   ? prepare_basis(a, in, memory_cap, info)
                        : a.method == "dense" ? prepare_dense(in)
                                              : prepare_pointwise(a, in, info);

  std::vector<std::string> notes;
  std::vector<unsigned char> png;
  OutputStage stage;  // every output appears, or none (docs/robustness.md row 32)
  if (!a.field.empty()) {
    const Matrix g = method.apply(f);
    info["transfer_s"] = t.seconds();
    if (!a.truth.empty()) compare_with_truth(a.truth, g, in.target(), info);
    if (!a.picture.empty()) png = field_picture(a, in, f, g);
    stage_field(a.out, out_kind, in.target(), g, stage);
  } else {
    const Mesh result = transferred_attributes(a, in, method, notes);
    info["transfer_s"] = t.seconds();
    WriteOptions wo;
    wo.obj_materials = transferred_materials(a, in, notes);
    write_mesh(stage.path_for(a.out), result, wo);
  }
  for (const std::string& n : notes) std::cerr << "lsmap transfer: note: " << n << "\n";
  if (method.pointwise && !a.unmatched.empty())
    stage_unmatched(a.unmatched, *method.pointwise, stage);
  if (!png.empty()) stage_bytes(a.picture, png, stage);
  info["load_s"] = load_s;
  info["total_s"] = total.seconds();
  if (!a.report.empty()) write_text(stage.path_for(a.report), info.dump(2) + "\n");
  stage.commit();
  std::cout << "lsmap transfer (" << a.method << ", M" << a.from << " -> M" << (in.forward ? 2 : 1)
            << "): " << in.target().num_vertices() << " rows in " << info["total_s"].get<double>()
            << " s -> " << a.out << "\n";
  return 0;
}

const Register reg{Command{
    "transfer",
    "Carry a per-vertex field, colours, UVs or normals from one mapped mesh to the other "
    "(thesis 5.3.3)",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<TransferArgs>();
      app.add_option("--map", a->map_dir, "Output folder of lsmap map")->required();
      app.add_option("--from", a->from, "Source mesh: 1 (M1 -> M2, default) or 2 (M2 -> M1)")
          ->check(CLI::IsMember({1, 2}));
      app.add_option("--field", a->field,
                     "CSV, one row per source vertex, any number of columns (# lines skipped)");
      app.add_flag("--colors", a->colors, "Transfer the source mesh's vertex colours");
      app.add_flag("--uv", a->uv,
                   "Transfer texture coordinates (pointwise keeps per-corner seams)");
      app.add_flag("--normals", a->normals, "Transfer vertex normals (renormalised)");
      app.add_option("--method", a->method,
                     "pointwise (default: closest point on M1'), dense (the map's own "
                     "m2_to_m1.csv / m1_to_m2.csv, nothing projected again) or basis")
          ->check(CLI::IsMember({"basis", "dense", "pointwise"}));
      app.add_option("--out,-o", a->out,
                     "Output: with --field a CSV (one row per target vertex) or a .ply (the "
                     "target with vertex properties field_0, field_1, ...); else a mesh "
                     "(.obj/.off/.ply, the target with the transferred attributes)")
          ->required();
      app.add_option("--max-dist", a->max_dist,
                     "Pointwise: search radius, fraction of the bounding-box diagonal (default: "
                     "none)")
          ->check(CLI::PositiveNumber);
      app.add_option("--fill", a->fill, "Pointwise: value of rows without a source (default nan)");
      app.add_option("--unmatched", a->unmatched, "Pointwise: write unmatched target vertices");
      app.add_option("--block", a->block, "Basis: hat functions per blocked solve (default 64)")
          ->check(CLI::PositiveNumber);
      app.add_option("--m1", a->m1, "M1 (default: report.json's inputs.m1.path)");
      app.add_option("--m2", a->m2, "M2 (default: report.json's inputs.m2.path)");
      app.add_option("--truth", a->truth,
                     "Ground-truth transfer (CSV, one row per target vertex): print the relative "
                     "L2 error");
      app.add_option("--picture", a->picture, "PNG of column 0: f on the source | g on the target");
      app.add_option("--panel", a->panels,
                     "With --picture: more target fields (CSV) shown beside g, e.g. the other "
                     "method's output");
      app.add_option("--report", a->report, "JSON: method, timings, unmatched count, errors");
      app.add_option("--threads", a->threads, "Threads (default: all cores)");
      add_memory_cap_option(app, a->memory_cap);
      return [a] { return run_transfer(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
