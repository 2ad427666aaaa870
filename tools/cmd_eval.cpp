// lsmap eval: ground-truth map error of a mapping (DESIGN §4): for each vertex
// v of M1, phi(v) = closest point on M2 to v's position in M1'; the error is
// the geodesic distance on M2 from phi(v) to v's true image over sqrt(area(M2)).
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.h"
#include "cli_inputs.h"
#include "figure_support.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/metrics/ground_truth.h"
#include "lsmap/render/plot.h"
#include "lsmap/render/png.h"
#include "map_folder.h"

namespace lsmap::cli {
namespace {

struct EvalArgs {
  std::string mapped, target, map_dir, gt = "identity", gt_format = "dense", out, plot, label;
  double plot_max = 0.25;
  int gt_base = 0, threads = 0;
  Index max_vertices = 0;
};

// JSON has no infinity: unreachable errors are written as null.
nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// The cumulative error curve of `e` as PNG bytes.
std::vector<unsigned char> error_plot(const MapError& e, const EvalArgs& a) {
  PlotOptions po;
  po.layout.font = load_figure_font();
  po.x_max = a.plot_max;
  po.title = "mean " + format_value(e.mean) + ", median " + format_value(e.median) + " (" +
             std::to_string(e.evaluated) + " vertices" +
             (e.unreachable > 0 ? ", " + std::to_string(e.unreachable) + " unreachable" : "") + ")";
  CurveSeries s;
  s.label = a.label;
  s.errors = e.errors;
  return encode_png(cumulative_error_plot({s}, po));
}

int run_eval(const EvalArgs& a) {
  if (!(a.plot_max > 0)) throw UsageError("--plot-max: expected a positive error");
  const ThreadLimit limit(a.threads);
  if (!a.plot.empty()) load_figure_font();  // a missing font fails before the work
  if (a.map_dir.empty() ? (a.mapped.empty() || a.target.empty())
                        : (!a.mapped.empty() || !a.target.empty())) {
    throw UsageError(
        "eval: give either MAPPED TARGET (M1' and M2) or --map DIR (a folder of lsmap map)");
  }
  // --map: M1 and M2 from the folder's report, the images of M1's vertices from
  // its dense map m1_to_m2.csv (the very map lsmap map wrote; nothing projected).
  std::optional<MapFolder> folder;
  if (!a.map_dir.empty()) folder.emplace(a.map_dir);
  const Mesh mapped = folder ? read_mesh(folder->input_path(1)) : read_mesh(a.mapped);
  const Mesh target = folder ? read_mesh(folder->input_path(2)) : read_mesh(a.target);
  std::optional<std::vector<MeshPoint>> images;
  if (folder) {
    images = folder->required_point_map(MapDirection::m1_to_m2, mapped.num_vertices(), target,
                                        "eval --map",
                                        "give MAPPED TARGET instead to project M1' onto M2");
  }
  GroundTruth truth = GroundTruth::identity();
  if (a.gt != "identity") {
    std::ifstream in = open_text_input(a.gt, "a ground-truth file");
    if (a.gt_format == "dense") {
      DenseMapFormat f;
      f.index_base = a.gt_base;
      f.expected_rows = mapped.num_vertices();
      f.target_vertices = target.num_vertices();
      truth = GroundTruth::dense(read_dense_map(in, a.gt, f));
    } else {
      std::vector<std::pair<Index, Index>> pairs;
      for (const RawLandmark& r : read_landmarks_csv(in, a.gt, a.gt_base)) {
        if (r.src.kind != RawPoint::Kind::vertex || r.dst.kind != RawPoint::Kind::vertex) {
          throw_input_error(a.gt, r.element, "expected a vertex pair");
        }
        pairs.emplace_back(r.src.vertex, r.dst.vertex);
      }
      truth = GroundTruth::sparse(std::move(pairs));
    }
  }
  MapErrorOptions opt;
  opt.max_evaluated = a.max_vertices;
  const MapError e = images ? ground_truth_map_error(*images, target, truth, opt)
                            : ground_truth_map_error(mapped, target, truth, opt);
  nlohmann::json curve = nlohmann::json::array();
  for (size_t i = 0; i < e.curve.size(); ++i) {
    curve.push_back({curve_thresholds()[i], e.curve[i]});
  }
  nlohmann::json report = {{"mapped", a.mapped},
                           {"target", a.target},
                           {"ground_truth", a.gt},
                           {"evaluated", e.evaluated},
                           {"unreachable", e.unreachable},
                           {"normalizer_sqrt_area", e.normalizer},
                           {"mean", finite_or_null(e.mean)},
                           {"median", finite_or_null(e.median)},
                           {"curve", curve},
                           {"threads", limit.threads()}};
  if (folder) {
    report["map"] = a.map_dir;
    report["mapped"] = folder->point_map_path(MapDirection::m1_to_m2);
    report["target"] = folder->input_path(2);
  }
  if (!a.plot.empty()) {
    const std::vector<unsigned char> png = error_plot(e, a);
    write_file_atomically(a.plot, [&](std::ostream& os) {
      os.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    });
  }
  if (!a.out.empty()) write_text(a.out, report.dump(2) + "\n");
  std::cout << report.dump(2) << "\n";
  return 0;
}

const Register reg{Command{
    "eval", "Ground-truth map error of a mapping (geodesic on M2 / sqrt(area), DESIGN 4)",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<EvalArgs>();
      app.add_option("mapped", a->mapped,
                     "M1' (M1's connectivity mapped onto M2: m1_as_m2.*); or give --map");
      app.add_option("target", a->target, "M2");
      app.add_option("--map", a->map_dir,
                     "Output folder of lsmap map instead of MAPPED TARGET: M1 and M2 from its "
                     "report.json, M1's images on M2 from its m1_to_m2.csv (nothing projected "
                     "again)");
      app.add_option("--gt", a->gt,
                     "Ground truth: 'identity' (same vertex order, default) or a file (see "
                     "--gt-format)");
      app.add_option("--gt-format", a->gt_format,
                     "dense: one M2 index per M1 vertex per line (SHREC'19 gt/, pyFM lion2cat); "
                     "pairs: CSV 'i,j' marker pairs")
          ->check(CLI::IsMember({"dense", "pairs"}));
      app.add_option("--gt-base", a->gt_base, "Index base of the ground-truth file (0 or 1)")
          ->check(CLI::IsMember({0, 1}));
      app.add_option("--max-vertices", a->max_vertices,
                     "Evaluate at most this many vertices (deterministic subsample; 0 = all)");
      app.add_option("--out,-o", a->out, "Also write the JSON here");
      app.add_option("--threads", a->threads, "Threads (default: all cores)");
      app.add_option(
          "--plot", a->plot,
          "Also write the cumulative error curve as a PNG: x = error / sqrt(area of M2), "
          "y = share of evaluated vertices with at most that error");
      app.add_option("--plot-max", a->plot_max, "Right end of the curve's x axis (default 0.25)");
      app.add_option("--label", a->label, "Legend entry of the curve (default: none)");
      app.footer(
          "Examples:\n"
          "  lsmap eval out/m1_as_m2.obj wolf1.off --gt identity --plot curve.png\n"
          "  lsmap eval --map out --gt identity\n"
          "  lsmap eval out/m1_as_m2.obj B.off --gt gt/A_B.txt --gt-base 1 --out eval.json");
      return [a] { return run_eval(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
