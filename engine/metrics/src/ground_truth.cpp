#include "lsmap/metrics/ground_truth.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "lsmap/core/error.h"
#include "lsmap/mesh/geodesic.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

namespace {

constexpr Scalar kInfinity = std::numeric_limits<Scalar>::infinity();
constexpr int kCurveSteps = 50;  // 0 .. 0.25 in steps of 0.005

std::string range_message(Index value, Index count, const char* what) {
  return "vertex " + std::to_string(value) + " is out of range (the " + what + " mesh has " +
         std::to_string(count) + " vertices)";
}

// The M2 point of a closest-point answer, with weights made non-negative and summing to 1.
MeshPoint to_mesh_point(const Mesh& mesh, const SurfacePoint& p) {
  MeshPoint m;
  m.face = p.face;
  for (int c = 0; c < 3; ++c) {
    m.vertices[static_cast<std::size_t>(c)] = mesh.faces()(p.face, c);
  }
  Vec3 w = p.weights.cwiseMax(0);
  const Scalar sum = w.sum();
  m.weights = sum > 0 && std::isfinite(sum) ? Vec3(w / sum) : Vec3(1, 0, 0);
  return m;
}

}  // namespace

GroundTruth GroundTruth::identity() { return GroundTruth(); }

GroundTruth GroundTruth::dense(std::vector<Index> target_of) {
  GroundTruth g;
  g.kind_ = Kind::dense;
  g.dense_ = std::move(target_of);
  return g;
}

GroundTruth GroundTruth::sparse(std::vector<std::pair<Index, Index>> pairs) {
  GroundTruth g;
  g.kind_ = Kind::sparse;
  g.sparse_ = std::move(pairs);
  return g;
}

std::vector<std::pair<Index, Index>> GroundTruth::pairs(Index source_vertices,
                                                        Index target_vertices) const {
  const std::string who = "ground truth";
  std::vector<std::pair<Index, Index>> result;
  switch (kind_) {
    case Kind::identity:
      if (source_vertices != target_vertices) {
        throw_input_error(who, "",
                          "an identity correspondence needs equal vertex counts, got " +
                              std::to_string(source_vertices) + " and " +
                              std::to_string(target_vertices));
      }
      result.reserve(static_cast<std::size_t>(source_vertices));
      for (Index v = 0; v < source_vertices; ++v) {
        result.emplace_back(v, v);
      }
      break;
    case Kind::dense:
      if (dense_.size() != static_cast<std::size_t>(source_vertices)) {
        throw_input_error(who, "",
                          "a dense map needs one entry per source vertex (" +
                              std::to_string(source_vertices) + "), got " +
                              std::to_string(dense_.size()));
      }
      for (Index v = 0; v < source_vertices; ++v) {
        const Index t = dense_[static_cast<std::size_t>(v)];
        if (t == -1) {
          continue;
        }
        if (t < 0 || t >= target_vertices) {
          throw_input_error(who, "entry " + std::to_string(v),
                            range_message(t, target_vertices, "target"));
        }
        result.emplace_back(v, t);
      }
      break;
    case Kind::sparse:
      for (std::size_t k = 0; k < sparse_.size(); ++k) {
        const auto [s, t] = sparse_[k];
        if (s < 0 || s >= source_vertices) {
          throw_input_error(who, "pair " + std::to_string(k),
                            range_message(s, source_vertices, "source"));
        }
        if (t < 0 || t >= target_vertices) {
          throw_input_error(who, "pair " + std::to_string(k),
                            range_message(t, target_vertices, "target"));
        }
      }
      result = sparse_;
      break;
  }
  return result;
}

const std::vector<Scalar>& curve_thresholds() {
  static const std::vector<Scalar> thresholds = [] {
    std::vector<Scalar> t(kCurveSteps + 1);
    for (int k = 0; k <= kCurveSteps; ++k) {
      t[static_cast<std::size_t>(k)] = static_cast<Scalar>(k) / 200;
    }
    return t;
  }();
  return thresholds;
}

std::vector<Scalar> cumulative_curve(const std::vector<Scalar>& errors) {
  const std::vector<Scalar>& thresholds = curve_thresholds();
  std::vector<Scalar> curve(thresholds.size(), 0);
  if (errors.empty()) {
    return curve;
  }
  std::vector<Scalar> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const Scalar n = static_cast<Scalar>(sorted.size());
  for (std::size_t k = 0; k < thresholds.size(); ++k) {
    // NaN never compares <= t, so it counts as above every threshold.
    const auto end = std::upper_bound(sorted.begin(), sorted.end(), thresholds[k]);
    curve[k] = static_cast<Scalar>(end - sorted.begin()) / n;
  }
  return curve;
}

namespace {

// The target's checks and the evaluated pairs (GroundTruth::pairs, subsampled to
// options.max_evaluated), shared by both entry points.
std::vector<std::pair<Index, Index>> evaluated_pairs(Index sources, const Mesh& target,
                                                     const GroundTruth& truth,
                                                     const MapErrorOptions& options, Scalar& area) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "map error: the target mesh has no faces");
  }
  area = target.area();
  if (!(area > 0) || !std::isfinite(area)) {
    throw_input_error(target.source(), "", "map error: the target mesh has zero area");
  }
  std::vector<std::pair<Index, Index>> pairs = truth.pairs(sources, target.num_vertices());
  if (options.max_evaluated > 0 && pairs.size() > static_cast<std::size_t>(options.max_evaluated)) {
    const std::size_t n = pairs.size(), m = static_cast<std::size_t>(options.max_evaluated);
    std::vector<std::pair<Index, Index>> subsample(m);
    for (std::size_t k = 0; k < m; ++k) {
      subsample[k] = pairs[k * n / m];
    }
    pairs = std::move(subsample);
  }
  return pairs;
}

// The errors of the evaluated pairs given each pair's image on the target
// (point_of(k): the image of pair k's source vertex, or nullptr if it has none).
template <class PointOf>
MapError errors_at(const Mesh& target, Scalar area,
                   const std::vector<std::pair<Index, Index>>& pairs, PointOf point_of) {
  MapError result;
  result.normalizer = std::sqrt(area);
  const std::size_t count = pairs.size();
  result.evaluated = static_cast<Index>(count);
  result.source_vertices.resize(count);
  result.target_vertices.resize(count);
  result.errors.assign(count, kInfinity);
  for (std::size_t k = 0; k < count; ++k) {
    result.source_vertices[k] = pairs[k].first;
    result.target_vertices[k] = pairs[k].second;
  }
  if (count == 0) {
    result.curve = cumulative_curve(result.errors);
    return result;
  }

  const EdgeGraphGeodesics geodesics(target);
  tbb::enumerable_thread_specific<EdgeGraphGeodesics::Workspace> workspaces;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, count), [&](const tbb::blocked_range<std::size_t>& range) {
        EdgeGraphGeodesics::Workspace& ws = workspaces.local();
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const MeshPoint* p = point_of(k);
          if (p == nullptr) {
            continue;  // stays +infinity
          }
          const Scalar d = geodesics.distance(*p, MeshPoint::at_vertex(pairs[k].second), ws);
          result.errors[k] = d / result.normalizer;
        }
      });

  Scalar sum = 0;
  Index reachable = 0;
  for (const Scalar e : result.errors) {
    if (std::isfinite(e)) {
      sum += e;
      ++reachable;
    }
  }
  result.unreachable = static_cast<Index>(count) - reachable;
  result.mean = reachable > 0 ? sum / reachable : Scalar(0);
  std::vector<Scalar> sorted = result.errors;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t mid = count / 2;
  result.median = count % 2 == 1 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
  result.curve = cumulative_curve(result.errors);
  return result;
}

}  // namespace

MapError ground_truth_map_error(const Mesh& mapped, const Mesh& target, const GroundTruth& truth,
                                const MapErrorOptions& options) {
  Scalar area = 0;
  const std::vector<std::pair<Index, Index>> pairs =
      evaluated_pairs(mapped.num_vertices(), target, truth, options, area);
  Points queries(static_cast<Eigen::Index>(pairs.size()), 3);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    queries.row(static_cast<Eigen::Index>(k)) = mapped.vertices().row(pairs[k].first);
  }
  std::vector<MeshPoint> images(pairs.size());
  std::vector<char> found(pairs.size(), 0);
  if (!pairs.empty()) {
    const SurfaceIndex index(target);
    const std::vector<SurfacePoint> phi = index.closest_points(queries);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (!phi[k].found()) continue;
      images[k] = to_mesh_point(target, phi[k]);
      found[k] = 1;
    }
  }
  return errors_at(target, area, pairs,
                   [&](std::size_t k) { return found[k] ? &images[k] : nullptr; });
}

MapError ground_truth_map_error(const std::vector<MeshPoint>& m1_on_m2, const Mesh& target,
                                const GroundTruth& truth, const MapErrorOptions& options) {
  Scalar area = 0;
  const std::vector<std::pair<Index, Index>> pairs =
      evaluated_pairs(static_cast<Index>(m1_on_m2.size()), target, truth, options, area);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!indexes_into(target, m1_on_m2[static_cast<std::size_t>(pairs[k].first)])) {
      throw_input_error(target.source(), "point of vertex " + std::to_string(pairs[k].first),
                        "out of range on the target (" + std::to_string(target.num_vertices()) +
                            " vertices, " + std::to_string(target.num_faces()) + " faces)");
    }
  }
  return errors_at(target, area, pairs, [&](std::size_t k) {
    return &m1_on_m2[static_cast<std::size_t>(pairs[k].first)];
  });
}

std::vector<Index> read_dense_map(std::istream& in, const std::string& source,
                                  const DenseMapFormat& format) {
  if (format.index_base != 0 && format.index_base != 1) {
    throw UsageError(error_message(
        source, "",
        "the index base of a dense map must be 0 or 1, got " + std::to_string(format.index_base)));
  }
  std::vector<Index> values;
  std::string line;
  long long line_number = 0;
  long long first_blank = 0;  // line number of the first blank line (0: none yet)
  const long long base = format.index_base;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string element = "line " + std::to_string(line_number);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) {
      if (first_blank == 0) {
        first_blank = line_number;
      }
      continue;
    }
    if (first_blank != 0) {
      throw_input_error(source, "line " + std::to_string(first_blank),
                        "blank line inside the data (expected one integer per line)");
    }
    const auto last = line.find_last_not_of(" \t\r");
    const char* begin = line.data() + first;
    const char* end = line.data() + last + 1;
    long long value = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr != end) {
      throw_input_error(source, element,
                        "expected one integer, got '" + std::string(begin, end) + "'");
    }
    if (value < base || (format.target_vertices >= 0 &&
                         value >= static_cast<long long>(format.target_vertices) + base)) {
      std::string expected = "expected a vertex index >= " + std::to_string(base);
      if (format.target_vertices >= 0) {
        expected += " and <= " + std::to_string(format.target_vertices - 1 + base) + " (" +
                    std::to_string(base) + "-based, target mesh with " +
                    std::to_string(format.target_vertices) + " vertices)";
      }
      throw_input_error(source, element, expected + ", got " + std::to_string(value));
    }
    if (value - base > std::numeric_limits<Index>::max()) {
      throw_input_error(source, element, "vertex index " + std::to_string(value) + " is too large");
    }
    if (format.expected_rows >= 0 &&
        values.size() >= static_cast<std::size_t>(format.expected_rows)) {
      throw_input_error(source, element,
                        "expected " + std::to_string(format.expected_rows) +
                            " rows (one per source vertex), found more");
    }
    values.push_back(static_cast<Index>(value - base));
  }
  if (in.bad()) {
    throw_input_error(source, "line " + std::to_string(line_number + 1), "read error");
  }
  if (format.expected_rows >= 0 &&
      values.size() != static_cast<std::size_t>(format.expected_rows)) {
    throw_input_error(source, "line " + std::to_string(values.size() + 1),
                      "expected " + std::to_string(format.expected_rows) +
                          " rows (one per source vertex), the data ends after " +
                          std::to_string(values.size()));
  }
  return values;
}

}  // namespace lsmap
