#include "lsmap/pairing/symmetric_sorting.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>

#include "lsmap/core/timer.h"

namespace lsmap {
namespace {

// Candidates of one side that are still free, with their nearest partners.
// Distances are divided by `unit`, the other mesh's bounding-box diagonal, so
// that proposals of the two sides compare whatever the meshes' units (see the
// rounding below for ties).
void propose(const MappingSide& self, const MappingSide& other, int side, Scalar unit,
             std::vector<Index>& remaining, std::vector<Proposal>& out, Index& dropped) {
  auto& constrained = *self.constrained;
  const auto end = std::remove_if(remaining.begin(), remaining.end(), [&](Index v) {
    return constrained[static_cast<size_t>(v)] != 0;
  });
  dropped += static_cast<Index>(remaining.end() - end);
  remaining.erase(end, remaining.end());
  Points queries(static_cast<Index>(remaining.size()), 3);
  for (size_t i = 0; i < remaining.size(); ++i) {
    queries.row(static_cast<Index>(i)) = self.mapped->row(remaining[i]);
  }
  const auto nearest = other.vertices->nearest_all(queries);
  for (size_t i = 0; i < remaining.size(); ++i) {
    // Rounded to 1e-7 diagonals: pairs that are equally close in exact arithmetic
    // (symmetric meshes) then tie exactly and are ordered by side and vertex,
    // instead of by the round-off of the solve, which changes with the units.
    const Scalar d = std::round(nearest[i].distance / unit * 1e7) * 1e-7;
    out.push_back({d, side, remaining[i], nearest[i].index});
  }
}

// Half the mean edge length of `m` over `unit`: the typical distance from a
// point on the surface to its nearest vertex, in the units of the closeness.
Scalar vertex_spacing_floor(const Mesh& m, Scalar unit) {
  Scalar sum = 0;
  const auto& V = m.vertices();
  const auto& F = m.faces();
  for (Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) sum += (V.row(F(f, c)) - V.row(F(f, (c + 1) % 3))).norm();
  }
  if (F.rows() == 0) return 0;
  // Rounded like the closeness, so the limits do not depend on the units' round-off.
  return std::round(0.5 * sum / (3.0 * static_cast<Scalar>(F.rows())) / unit * 1e7) * 1e-7;
}

}  // namespace

SortingStats symmetric_sorting(MappingSide side1, MappingSide side2,
                               const std::vector<Index>& candidates1,
                               const std::vector<Index>& candidates2, Points& targets1,
                               Points& targets2, std::vector<VertexPair>& pairs,
                               const SortingOptions& options) {
  SortingStats stats;
  std::vector<Index> remaining1 = candidates1, remaining2 = candidates2;
  const Index batch = std::max<Index>(1, options.batch);
  const double total = static_cast<double>(candidates1.size() + candidates2.size());
  std::vector<Proposal> proposals;
  const auto unit_of = [](const Mesh& m) { return m.bbox_diagonal() > 0 ? m.bbox_diagonal() : 1; };
  const Scalar unit1 = unit_of(*side1.mesh), unit2 = unit_of(*side2.mesh);
  const bool batched = batch > 1;
  BatchRules rules;
  rules.batch = batch;
  rules.distance_ratio = batched ? options.distance_ratio : 0;
  if (rules.distance_ratio > 0) {
    rules.floor1 = vertex_spacing_floor(*side2.mesh, unit2);  // side 1 is measured on M2
    rules.floor2 = vertex_spacing_floor(*side1.mesh, unit1);
  }
  // Gaps on each mesh in its own constraint spacing h² = area / constraints.
  const Scalar s2 = batched ? options.separation * options.separation : 0;
  const Scalar area1 = s2 > 0 ? side1.mesh->area() : 0, area2 = s2 > 0 ? side2.mesh->area() : 0;
  auto spacing_sq = [](Scalar area, const LeastSquaresMesh& system) {
    return area / static_cast<Scalar>(std::max<Index>(1, system.num_constraints()));
  };
  while (true) {
    rules.min_gap1_sq = s2 * spacing_sq(area1, *side1.system);
    rules.min_gap2_sq = s2 * spacing_sq(area2, *side2.system);
    Timer tq;
    proposals.clear();
    propose(side1, side2, 1, unit2, remaining1, proposals, stats.dropped);
    propose(side2, side1, 2, unit1, remaining2, proposals, stats.dropped);
    if (proposals.empty()) {
      stats.query_seconds += tq.seconds();
      break;
    }
    std::sort(proposals.begin(), proposals.end(), closer);
    BatchSelection selection =
        select_batch(proposals, side1.mesh->vertices(), side2.mesh->vertices(), *side1.constrained,
                     *side2.constrained, rules);
    if (options.guard != nullptr) {
      // A chosen pair is already consumed: a rejected one is simply not added.
      auto& chosen = selection.chosen;
      const auto kept = std::remove_if(chosen.begin(), chosen.end(), [&](const VertexPair& c) {
        return !options.guard->accepts(c.v1, c.v2);
      });
      stats.rejected += static_cast<Index>(chosen.end() - kept);
      chosen.erase(kept, chosen.end());
    }
    stats.dropped += selection.dropped;
    for (const auto& [side, v] : selection.consumed) {
      auto& rem = side == 1 ? remaining1 : remaining2;
      rem.erase(std::remove(rem.begin(), rem.end(), v), rem.end());
    }
    stats.query_seconds += tq.seconds();
    const std::vector<VertexPair>& chosen = selection.chosen;
    if (chosen.empty()) continue;

    Timer ts;
    std::vector<MeshPoint> points1, points2;
    Points new_targets1(static_cast<Index>(chosen.size()), 3),
        new_targets2(static_cast<Index>(chosen.size()), 3);
    for (size_t i = 0; i < chosen.size(); ++i) {
      const VertexPair& c = chosen[i];
      points1.push_back(MeshPoint::at_vertex(c.v1));
      points2.push_back(MeshPoint::at_vertex(c.v2));
      new_targets1.row(static_cast<Index>(i)) = side2.mesh->vertices().row(c.v2);
      new_targets2.row(static_cast<Index>(i)) = side1.mesh->vertices().row(c.v1);
      (*side1.constrained)[static_cast<size_t>(c.v1)] = 1;
      (*side2.constrained)[static_cast<size_t>(c.v2)] = 1;
      pairs.push_back(c);
    }
    auto grow = [](Points& t, const Points& extra) {
      Points g(t.rows() + extra.rows(), 3);
      g << t, extra;
      t.swap(g);
    };
    grow(targets1, new_targets1);
    grow(targets2, new_targets2);
    auto resolve = [&](MappingSide& s, const std::vector<MeshPoint>& pts, const Points& targets) {
      s.system->add_constraints(pts);
      *s.mapped = s.system->solve(targets, options.refine_steps);
    };
    if (options.parallel) {
      tbb::parallel_invoke([&] { resolve(side1, points1, targets1); },
                           [&] { resolve(side2, points2, targets2); });
    } else {
      resolve(side1, points1, targets1);
      resolve(side2, points2, targets2);
    }
    stats.solve_seconds += ts.seconds();
    stats.added += static_cast<Index>(chosen.size());
    ++stats.rounds;
    report_progress(options.progress, "pair",
                    static_cast<double>(stats.added + stats.dropped + stats.rejected), total);
  }
  return stats;
}

}  // namespace lsmap
