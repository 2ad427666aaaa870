#include "lsmap/pairing/symmetric_sorting.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "lsmap/core/timer.h"

namespace lsmap {
namespace {

struct Proposal {
  Scalar distance;
  int side;       // 1: candidate on M1, partner on M2; 2: the reverse
  Index vertex;   // the candidate
  Index partner;  // nearest vertex on the other mesh
};

bool closer(const Proposal& a, const Proposal& b) {
  return std::tie(a.distance, a.side, a.vertex) < std::tie(b.distance, b.side, b.vertex);
}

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
  const Scalar area2 = batch > 1 && options.separation > 0 ? side2.mesh->area() : 0;
  const auto unit_of = [](const Mesh& m) { return m.bbox_diagonal() > 0 ? m.bbox_diagonal() : 1; };
  const Scalar unit1 = unit_of(*side1.mesh), unit2 = unit_of(*side2.mesh);
  while (true) {
    const Scalar spacing =
        area2 > 0 ? std::sqrt(area2 / std::max<Index>(1, side2.system->num_constraints())) : 0;
    const Scalar min_gap2 = std::pow(options.separation * spacing, 2);
    Timer tq;
    proposals.clear();
    propose(side1, side2, 1, unit2, remaining1, proposals, stats.dropped);
    propose(side2, side1, 2, unit1, remaining2, proposals, stats.dropped);
    if (proposals.empty()) {
      stats.query_seconds += tq.seconds();
      break;
    }
    std::sort(proposals.begin(), proposals.end(), closer);

    // Take up to `batch` closest proposals that touch distinct, free vertices.
    // A partner that was already constrained drops its candidate; a partner or
    // candidate claimed earlier in this batch defers it to the next round. With
    // a separation, a proposal is also deferred when it lies within the gap of
    // any closer proposal of this round, taken or deferred: paper mode would
    // have added that closer one first and re-solved, which moves this one.
    // So a batch holds only proposals that one-at-a-time sorting would take
    // in the same state, and larger gaps stay closer to paper mode.
    std::vector<VertexPair> chosen;
    std::vector<Index> examined;              // M2 vertices of this round's proposals so far
    std::vector<std::pair<int, Index>> done;  // (side, candidate) consumed this round
    for (const Proposal& p : proposals) {
      if (static_cast<Index>(chosen.size()) >= batch) break;
      const Index v1 = p.side == 1 ? p.vertex : p.partner;
      const Index v2 = p.side == 1 ? p.partner : p.vertex;
      const bool partner_taken = p.side == 1 ? (*side2.constrained)[static_cast<size_t>(v2)] != 0
                                             : (*side1.constrained)[static_cast<size_t>(v1)] != 0;
      if (v1 < 0 || v2 < 0 || partner_taken) {
        done.emplace_back(p.side, p.vertex);
        ++stats.dropped;
        continue;
      }
      const auto& V2 = side2.mesh->vertices();
      const bool clash =
          std::any_of(chosen.begin(), chosen.end(),
                      [&](const VertexPair& c) { return c.v1 == v1 || c.v2 == v2; }) ||
          (min_gap2 > 0 && std::any_of(examined.begin(), examined.end(), [&](Index u) {
             return (V2.row(u) - V2.row(v2)).squaredNorm() < min_gap2;
           }));
      examined.push_back(v2);
      if (clash) continue;
      chosen.push_back({v1, v2});
      done.emplace_back(p.side, p.vertex);
    }
    for (const auto& [side, v] : done) {
      auto& rem = side == 1 ? remaining1 : remaining2;
      rem.erase(std::remove(rem.begin(), rem.end(), v), rem.end());
    }
    stats.query_seconds += tq.seconds();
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
    report_progress(options.progress, "pair", static_cast<double>(stats.added + stats.dropped),
                    total);
  }
  return stats;
}

}  // namespace lsmap
