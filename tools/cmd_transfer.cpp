// lsmap transfer: detail transfer between the meshes of a `lsmap map` result
// (thesis §5.3.3 basis change, or pointwise through M1'/M2').
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "cli_inputs.h"
#include "figure_support.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/lsmesh/least_squares_mesh.h"
#include "lsmap/metrics/transfer_error.h"
#include "lsmap/render/figures.h"
#include "lsmap/render/png.h"
#include "lsmap/transfer/basis_transfer.h"
#include "lsmap/transfer/pointwise_transfer.h"
#include "output_stage.h"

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

/// Reads a field CSV: one row per vertex, the same number of comma-separated
/// numbers on every row; `#` lines and blank lines are skipped.
Matrix read_field_csv(const std::string& path, Index expected_rows) {
  std::ifstream in = open_text_input(path, "a field file");
  std::vector<std::vector<Scalar>> rows;
  std::string line;
  Index line_no = 0;
  size_t cols = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<Scalar> row;
    std::stringstream ss(line);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      const size_t b = tok.find_first_not_of(" \t"), e = tok.find_last_not_of(" \t");
      const std::string t = b == std::string::npos ? "" : tok.substr(b, e - b + 1);
      char* end = nullptr;
      const Scalar v = t.empty() ? 0 : std::strtod(t.c_str(), &end);
      const std::string where = "line " + std::to_string(line_no);
      if (t.empty() || end != t.c_str() + t.size()) {
        throw_input_error(path, where, "'" + t + "' is not a number");
      }
      if (!std::isfinite(v)) throw_input_error(path, where, "'" + t + "' is not a finite number");
      row.push_back(v);
    }
    if (!line.empty() && line.back() == ',') {
      throw_input_error(path, "line " + std::to_string(line_no),
                        "empty value after the last comma");
    }
    if (rows.empty()) cols = row.size();
    if (row.size() != cols) {
      throw_input_error(path, "line " + std::to_string(line_no),
                        std::to_string(row.size()) + " values, expected " + std::to_string(cols) +
                            " as on the first row");
    }
    rows.push_back(std::move(row));
  }
  if (static_cast<Index>(rows.size()) != expected_rows) {
    throw_input_error(path, "",
                      std::to_string(rows.size()) + " rows, expected one per vertex of " +
                          "the source mesh (" + std::to_string(expected_rows) + ")");
  }
  Matrix f(expected_rows, static_cast<Index>(cols));
  for (Index i = 0; i < expected_rows; ++i)
    for (Index j = 0; j < static_cast<Index>(cols); ++j)
      f(i, j) = rows[static_cast<size_t>(i)][static_cast<size_t>(j)];
  return f;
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

/// The mapped mesh `stem`.{obj,off,ply} of a map folder.
std::string mapped_path(const std::string& dir, const std::string& stem) {
  for (const char* ext : {".obj", ".off", ".ply"}) {
    const std::string p = dir + "/" + stem + ext;
    if (std::filesystem::exists(p)) return p;
  }
  throw_input_error(dir, "", "holds no " + stem + ".obj/.off/.ply (an lsmap map output folder?)");
}

std::string input_path(const std::string& given, const std::string& dir) {
  if (std::filesystem::exists(given)) return given;
  const std::string alt = dir + "/" + given;
  if (std::filesystem::exists(alt)) return alt;
  return given;  // read_mesh names it in its error
}

/// Per-vertex UVs of a mesh: its own, or the average of its corner UVs (seams lost).
Matrix vertex_uvs(const Mesh& m, std::vector<std::string>& notes) {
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
  notes.push_back("per-corner UVs of " + m.source() +
                  " averaged per vertex for the basis method (seams are lost; use "
                  "--method pointwise to keep them)");
  return uv;
}

int run_transfer(const TransferArgs& a) {
  const ThreadLimit limit(a.threads);
  const bool attributes = a.colors || a.uv || a.normals;
  if (attributes == !a.field.empty()) {
    throw UsageError(
        "transfer: give either --field FILE or one or more of --colors, --uv, --normals");
  }
  const std::size_t memory_cap = resolve_memory_cap(a.memory_cap);
  Timer total, t;
  // The map: its inputs, options and final correspondences.
  const std::string dir = a.map_dir;
  const std::string report_path = dir + "/report.json";
  std::ifstream rin = open_text_input(report_path, "the report.json of an lsmap map output folder");
  nlohmann::json report;
  try {
    report = nlohmann::json::parse(rin);
  } catch (const nlohmann::json::exception& e) {
    throw_input_error(report_path, "", std::string("invalid JSON: ") + e.what());
  }
  std::string p1 = a.m1, p2 = a.m2, lap = "combinatorial";
  double alpha = kDefaultAlpha;
  try {
    if (p1.empty())
      p1 = input_path(report.at("inputs").at("m1").at("path").get<std::string>(), dir);
    if (p2.empty())
      p2 = input_path(report.at("inputs").at("m2").at("path").get<std::string>(), dir);
    if (report.contains("options")) {
      lap = report["options"].value("laplacian", lap);
      alpha = report["options"].value("alpha", alpha);
    }
  } catch (const nlohmann::json::exception& e) {
    throw_input_error(report_path, "", std::string("lacks the inputs' paths: ") + e.what());
  }
  const Mesh m1 = read_mesh(p1);
  const Mesh m2 = read_mesh(p2);
  const bool forward = a.from == 1;
  const Mesh& src = forward ? m1 : m2;
  const Mesh& tgt = forward ? m2 : m1;
  const double load_s = t.seconds();

  std::vector<std::string> notes;
  Matrix f;
  if (!a.field.empty()) {
    f = read_field_csv(a.field, src.num_vertices());
  } else {
    // Attribute columns: colours, then UVs (per vertex), then normals.
    if (a.colors) {
      if (src.attributes().colors.rows() == 0)
        throw_input_error(src.source(), "", "has no vertex colours to transfer");
    }
    if (a.normals && src.attributes().normals.rows() == 0)
      throw_input_error(src.source(), "", "has no vertex normals to transfer");
  }

  t = Timer();
  nlohmann::json info = {{"method", a.method}, {"from", a.from}, {"threads", limit.threads()}};
  std::function<Matrix(const Matrix&)> apply;
  std::unique_ptr<LeastSquaresMesh> sys1, sys2;
  std::unique_ptr<BasisTransfer> basis;
  std::unique_ptr<PointwiseTransfer> pointwise;
  if (a.method == "basis") {
    const std::string cpath = dir + "/correspondences.json";
    std::ifstream cin = open_text_input(cpath, "the correspondences of an lsmap map output folder");
    const Landmarks pairs = resolve_landmarks(read_landmarks_json(cin, cpath), m1, m2, cpath);
    LsMeshOptions lo;
    lo.laplacian = parse_laplacian_type(lap);
    lo.alpha = alpha;
    lo.solver.memory_limit_bytes = memory_cap;
    std::vector<MeshPoint> c1, c2;
    for (const LandmarkPair& p : pairs) {
      c1.push_back(p.src);
      c2.push_back(p.dst);
    }
    sys1 = std::make_unique<LeastSquaresMesh>(m1, lo);
    sys2 = std::make_unique<LeastSquaresMesh>(m2, lo);
    sys1->set_constraints(c1);
    sys2->set_constraints(c2);
    BasisTransferOptions bo;
    bo.block_columns = a.block;
    bo.memory_limit_bytes = memory_cap;
    basis = std::make_unique<BasisTransfer>(*sys1, *sys2, bo);
    info["constraints"] = pairs.size();
    apply = [&](const Matrix& x) {
      return forward ? basis->transfer_1_to_2(x) : basis->transfer_2_to_1(x);
    };
  } else {
    const Mesh mapped = read_mesh(mapped_path(dir, forward ? "m1_as_m2" : "m2_as_m1"));
    if (mapped.num_vertices() != src.num_vertices() || mapped.faces() != src.faces()) {
      throw_input_error(mapped.source(), "", "does not have the connectivity of " + src.source());
    }
    PointwiseOptions po;
    po.max_distance_fraction = a.max_dist;
    po.fill = a.fill;
    pointwise = std::make_unique<PointwiseTransfer>(src.with_vertices(mapped.vertices()), tgt, po);
    apply = [&](const Matrix& x) { return pointwise->transfer(x); };
    const auto& un = pointwise->match().unmatched;
    info["unmatched"] = un.size();
    if (!un.empty()) {
      std::cerr << "lsmap transfer: note: " << un.size() << " of " << tgt.num_vertices()
                << " target vertices found no source within " << a.max_dist
                << " of the diagonal (rows filled with " << a.fill << ")";
      if (a.unmatched.empty()) std::cerr << "; list them with --unmatched FILE";
      std::cerr << "\n";
    }
  }

  std::vector<unsigned char> png;
  OutputStage stage;  // every output appears, or none (docs/robustness.md row 32)
  if (!a.field.empty()) {
    const Matrix g = apply(f);
    info["transfer_s"] = t.seconds();
    if (!a.truth.empty()) {
      const Matrix truth = read_field_csv(a.truth, tgt.num_vertices());
      if (truth.cols() != g.cols())
        throw_input_error(a.truth, "",
                          "has " + std::to_string(truth.cols()) + " columns, expected " +
                              std::to_string(g.cols()));
      Matrix gg = g;
      for (Index i = 0; i < gg.rows(); ++i)  // unmatched rows count as zero
        for (Index j = 0; j < gg.cols(); ++j)
          if (!std::isfinite(gg(i, j))) gg(i, j) = 0;
      const TransferError e = transfer_error(gg, truth);
      const TransferError ea = transfer_error(gg, truth, tgt);
      info["error_l2"] = e.overall;
      info["error_l2_area"] = ea.overall;
      std::cout << "lsmap transfer: relative L2 error " << e.overall << " (area-weighted "
                << ea.overall << ")\n";
    }
    if (!a.picture.empty()) {
      Vector fg = g.col(0);
      for (Index i = 0; i < fg.size(); ++i)
        if (!std::isfinite(fg[i])) fg[i] = 0;
      std::vector<FieldPanel> panels;
      panels.push_back({&src, f.col(0), {}, "f on M" + std::to_string(a.from)});
      panels.push_back({&tgt, fg, {}, a.method + " on M" + std::to_string(forward ? 2 : 1)});
      for (const std::string& extra : a.panels) {
        const Matrix e = read_field_csv(extra, tgt.num_vertices());
        panels.push_back({&tgt, e.col(0), {}, std::filesystem::path(extra).stem().string()});
      }
      FigureOptions fo;
      fo.layout.font = load_figure_font();
      fo.panel_width = fo.panel_height = 360;
      png = encode_png(transfer_picture(panels, fo));
    }
    write_text(stage.path_for(a.out), field_csv(g));
  } else {
    VertexAttributes attr = tgt.attributes();
    CornerUVs corner = tgt.corner_uvs();
    if (a.colors) {
      Matrix g = apply(src.attributes().colors);
      for (Index i = 0; i < g.rows(); ++i)
        for (Index j = 0; j < g.cols(); ++j)
          g(i, j) = std::isfinite(g(i, j)) ? std::clamp(g(i, j), 0.0, 1.0) : 0.5;
      attr.colors = g;
    }
    if (a.normals) {
      const Points own = vertex_normals(tgt);
      const Matrix g = apply(src.attributes().normals);
      attr.normals = renormalize(Points(g), own);
    }
    if (a.uv) {
      if (pointwise && !src.corner_uvs().empty()) {
        corner = pointwise->transfer_corner_uvs();
        for (Index i = 0; i < corner.uv.rows(); ++i)
          for (int j = 0; j < 2; ++j)
            if (!std::isfinite(corner.uv(i, j))) corner.uv(i, j) = 0;
        attr.uvs.resize(0, 2);
      } else {
        Matrix g = apply(vertex_uvs(src, notes));
        for (Index i = 0; i < g.rows(); ++i)
          for (Index j = 0; j < 2; ++j)
            if (!std::isfinite(g(i, j))) g(i, j) = 0;
        attr.uvs = g;
        corner = CornerUVs{};
      }
    }
    info["transfer_s"] = t.seconds();
    write_mesh(stage.path_for(a.out), Mesh(tgt.vertices(), tgt.faces(), attr, corner, a.out));
  }
  for (const std::string& n : notes) std::cerr << "lsmap transfer: note: " << n << "\n";
  if (pointwise && !a.unmatched.empty()) {
    std::string s = "# target vertices without a source (0-based)\n";
    for (Index v : pointwise->match().unmatched) s += std::to_string(v) + "\n";
    write_text(stage.path_for(a.unmatched), s);
  }
  if (!png.empty()) {
    write_file_atomically(stage.path_for(a.picture), [&](std::ostream& os) {
      os.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    });
  }
  info["load_s"] = load_s;
  info["total_s"] = total.seconds();
  if (!a.report.empty()) write_text(stage.path_for(a.report), info.dump(2) + "\n");
  stage.commit();
  std::cout << "lsmap transfer (" << a.method << ", M" << a.from << " -> M" << (forward ? 2 : 1)
            << "): " << tgt.num_vertices() << " rows in " << info["total_s"].get<double>()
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
      app.add_option("--method", a->method, "pointwise (default: closest point on M1') or basis")
          ->check(CLI::IsMember({"basis", "pointwise"}));
      app.add_option("--out,-o", a->out,
                     "Output: a CSV (with --field, one row per target vertex) or a mesh "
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
