#include "lsmap/pairing/batch_selection.h"

#include <algorithm>
#include <tuple>

namespace lsmap {

bool closer(const Proposal& a, const Proposal& b) {
  return std::tie(a.closeness, a.side, a.vertex) < std::tie(b.closeness, b.side, b.vertex);
}

BatchSelection select_batch(const std::vector<Proposal>& sorted, const Sides<BatchSide>& sides,
                            const BatchRules& rules) {
  const Points& V1 = *sides[Side::m1].positions;
  const Points& V2 = *sides[Side::m2].positions;
  BatchSelection out;
  const Index batch = std::max<Index>(1, rules.batch);
  const bool ratio_rule = batch > 1 && rules.distance_ratio > 0;
  const bool gaps = batch > 1 && (rules.min_gap_sq[Side::m1] > 0 || rules.min_gap_sq[Side::m2] > 0);
  Sides<Scalar> limit{{0, 0}};       // the ratio's limits, set by the first chosen pair
  std::vector<VertexPair> examined;  // this round's proposals so far, taken or deferred
  for (const Proposal& p : sorted) {
    if (static_cast<Index>(out.chosen.size()) >= batch) break;
    const Index v1 = p.v1(), v2 = p.v2();
    const bool partner_taken =
        v1 < 0 || v2 < 0 ||
        (*sides[other(p.side)].constrained)[static_cast<size_t>(p.partner)] != 0;
    if (partner_taken) {
      out.consumed.emplace_back(p.side, p.vertex);
      ++out.dropped;
      continue;
    }
    if (ratio_rule && !out.chosen.empty()) {
      // Sorted by closeness: past both sides' limits nothing else can join.
      if (p.closeness > std::max(limit[Side::m1], limit[Side::m2])) break;
      if (p.closeness > limit[p.side]) {
        examined.push_back({v1, v2});
        continue;
      }
    }
    const bool claimed = std::any_of(out.chosen.begin(), out.chosen.end(),
                                     [&](const VertexPair& c) { return c.v1 == v1 || c.v2 == v2; });
    const bool near =
        gaps && std::any_of(examined.begin(), examined.end(), [&](const VertexPair& e) {
          return (V1.row(e.v1) - V1.row(v1)).squaredNorm() < rules.min_gap_sq[Side::m1] ||
                 (V2.row(e.v2) - V2.row(v2)).squaredNorm() < rules.min_gap_sq[Side::m2];
        });
    examined.push_back({v1, v2});
    if (claimed || near) continue;
    if (out.chosen.empty()) {
      for (Side s : kSides) limit[s] = rules.distance_ratio * std::max(p.closeness, rules.floor[s]);
    }
    out.chosen.push_back({v1, v2});
    out.consumed.emplace_back(p.side, p.vertex);
  }
  return out;
}

}  // namespace lsmap
