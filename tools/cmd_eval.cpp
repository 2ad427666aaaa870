// lsmap eval: ground-truth map error of a mapping (DESIGN §4): for each vertex
// v of M1, phi(v) = closest point on M2 to v's position in M1'; the error is
// the geodesic distance on M2 from phi(v) to v's true image over sqrt(area(M2)).
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "cli_inputs.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/metrics/ground_truth.h"

namespace lsmap::cli {
namespace {

struct EvalArgs {
  std::string mapped, target, gt = "identity", gt_format = "dense", out;
  int gt_base = 0, threads = 0;
  Index max_vertices = 0;
};

// JSON has no infinity: unreachable errors are written as null.
nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

int run_eval(const EvalArgs& a) {
  const ThreadLimit limit(a.threads);
  const Mesh mapped = read_mesh(a.mapped);
  const Mesh target = read_mesh(a.target);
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
  const MapError e = ground_truth_map_error(mapped, target, truth, opt);
  nlohmann::json curve = nlohmann::json::array();
  for (size_t i = 0; i < e.curve.size(); ++i) {
    curve.push_back({curve_thresholds()[i], e.curve[i]});
  }
  const nlohmann::json report = {{"mapped", a.mapped},
                                 {"target", a.target},
                                 {"ground_truth", a.gt},
                                 {"evaluated", e.evaluated},
                                 {"unreachable", e.unreachable},
                                 {"normalizer_sqrt_area", e.normalizer},
                                 {"mean", finite_or_null(e.mean)},
                                 {"median", finite_or_null(e.median)},
                                 {"curve", curve},
                                 {"threads", limit.threads()}};
  if (!a.out.empty()) write_text(a.out, report.dump(2) + "\n");
  std::cout << report.dump(2) << "\n";
  return 0;
}

const Register reg{Command{
    "eval", "Ground-truth map error of a mapping (geodesic on M2 / sqrt(area), DESIGN 4)",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<EvalArgs>();
      app.add_option("mapped", a->mapped, "M1' (M1's connectivity mapped onto M2: m1_as_m2.*)")
          ->required();
      app.add_option("target", a->target, "M2")->required();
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
      return [a] { return run_eval(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
