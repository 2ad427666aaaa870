#include "lsmap/pairing/symmetric_sorting.h"

#include <algorithm>
#include <cmath>

#include "lsmap/core/parallel.h"
#include "lsmap/core/timer.h"

namespace lsmap {
namespace {

// Candidates of side `s` that are still free, with their nearest partners on
// the other side's mesh. Distances are divided by `unit`, the other mesh's
// bounding-box diagonal, so that proposals of the two sides compare whatever
// the meshes' units (see the rounding below for ties).
void propose(const MappingSides& sides, Side s, Scalar unit, std::vector<Index>& remaining,
             std::vector<Proposal>& out, Index& dropped) {
  const MappingSide& self = sides[s];
  const MappingSide& there = sides[other(s)];
  const auto end = std::remove_if(remaining.begin(), remaining.end(), [&](Index v) {
    return self.constrained[static_cast<size_t>(v)] != 0;
  });
  dropped += static_cast<Index>(remaining.end() - end);
  remaining.erase(end, remaining.end());
  Points queries(static_cast<Index>(remaining.size()), 3);
  for (size_t i = 0; i < remaining.size(); ++i) {
    queries.row(static_cast<Index>(i)) = self.mapped.row(remaining[i]);
  }
  const auto nearest = there.vertices->nearest_all(queries);
  for (size_t i = 0; i < remaining.size(); ++i) {
    // Rounded to 1e-7 diagonals: pairs that are equally close in exact arithmetic
    // (symmetric meshes) then tie exactly and are ordered by side and vertex,
    // instead of by the round-off of the solve, which changes with the units.
    const Scalar d = std::round(nearest[i].distance / unit * 1e7) * 1e-7;
    out.push_back({d, s, remaining[i], nearest[i].index});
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

// Appends `extra` below the rows of `t`.
void append_rows(Points& t, const Points& extra) {
  Points g(t.rows() + extra.rows(), 3);
  g << t, extra;
  t.swap(g);
}

}  // namespace

SortingStats symmetric_sorting(MappingSides& sides, const Sides<std::vector<Index>>& candidates,
                               std::vector<VertexPair>& pairs, const SortingOptions& options) {
  SortingStats stats;
  Sides<std::vector<Index>> remaining = candidates;
  const Index batch = std::max<Index>(1, options.batch);
  const double total =
      static_cast<double>(candidates[Side::m1].size() + candidates[Side::m2].size());
  std::vector<Proposal> proposals;
  const auto unit_of = [](const Mesh& m) { return m.bbox_diagonal() > 0 ? m.bbox_diagonal() : 1; };
  Sides<Scalar> unit;  // each mesh's own diagonal
  for (Side s : kSides) unit[s] = unit_of(*sides[s].mesh);
  const bool batched = batch > 1;
  BatchRules rules;
  rules.batch = batch;
  rules.distance_ratio = batched ? options.distance_ratio : 0;
  if (rules.distance_ratio > 0) {
    // A side's proposals are measured on the other mesh.
    for (Side s : kSides)
      rules.floor[s] = vertex_spacing_floor(*sides[other(s)].mesh, unit[other(s)]);
  }
  // Gaps on each mesh in its own constraint spacing h² = area / constraints.
  const Scalar s2 = batched ? options.separation * options.separation : 0;
  Sides<Scalar> area{{0, 0}};
  if (s2 > 0) {
    for (Side s : kSides) area[s] = sides[s].mesh->area();
  }
  auto spacing_sq = [](Scalar area, const LeastSquaresMesh& system) {
    return area / static_cast<Scalar>(std::max<Index>(1, system.num_constraints()));
  };
  const Sides<BatchSide> batch_sides{
      {BatchSide{&sides[Side::m1].mesh->vertices(), &sides[Side::m1].constrained},
       BatchSide{&sides[Side::m2].mesh->vertices(), &sides[Side::m2].constrained}}};
  while (true) {
    for (Side s : kSides) rules.min_gap_sq[s] = s2 * spacing_sq(area[s], *sides[s].system);
    Timer tq;
    proposals.clear();
    for (Side s : kSides) propose(sides, s, unit[other(s)], remaining[s], proposals, stats.dropped);
    if (proposals.empty()) {
      stats.query_seconds += tq.seconds();
      break;
    }
    std::sort(proposals.begin(), proposals.end(), closer);
    BatchSelection selection = select_batch(proposals, batch_sides, rules);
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
      auto& rem = remaining[side];
      rem.erase(std::remove(rem.begin(), rem.end(), v), rem.end());
    }
    stats.query_seconds += tq.seconds();
    const std::vector<VertexPair>& chosen = selection.chosen;
    if (chosen.empty()) continue;

    Timer ts;
    // Per side: the new constraint points (its own vertex of each pair) and
    // their targets (the partner vertex's position on the other mesh).
    Sides<std::vector<MeshPoint>> points;
    Sides<Points> new_targets;
    for (Side s : kSides) new_targets[s].resize(static_cast<Index>(chosen.size()), 3);
    for (size_t i = 0; i < chosen.size(); ++i) {
      const VertexPair& c = chosen[i];
      const Sides<Index> v{{c.v1, c.v2}};
      for (Side s : kSides) {
        points[s].push_back(MeshPoint::at_vertex(v[s]));
        new_targets[s].row(static_cast<Index>(i)) =
            sides[other(s)].mesh->vertices().row(v[other(s)]);
        sides[s].constrained[static_cast<size_t>(v[s])] = 1;
      }
      pairs.push_back(c);
    }
    for (Side s : kSides) append_rows(sides[s].targets, new_targets[s]);
    for_both_sides(options.parallel, [&](Side s) {
      Timer t;
      MappingSide& x = sides[s];
      x.system->add_constraints(points[s]);
      x.mapped = x.system->solve(x.targets, options.refine_steps);
      stats.side_solve_seconds[side_index(s)] += t.seconds();
    });
    stats.solve_seconds += ts.seconds();
    stats.added += static_cast<Index>(chosen.size());
    ++stats.rounds;
    report_progress(options.progress, "pair",
                    static_cast<double>(stats.added + stats.dropped + stats.rejected), total);
  }
  return stats;
}

}  // namespace lsmap
