#include "lsmap/pairing/batch_selection.h"

#include <algorithm>
#include <tuple>

namespace lsmap {

bool closer(const Proposal& a, const Proposal& b) {
  return std::tie(a.closeness, a.side, a.vertex) < std::tie(b.closeness, b.side, b.vertex);
}

BatchSelection select_batch(const std::vector<Proposal>& sorted, const Points& V1, const Points& V2,
                            const std::vector<char>& constrained1,
                            const std::vector<char>& constrained2, const BatchRules& rules) {
  BatchSelection out;
  const Index batch = std::max<Index>(1, rules.batch);
  const bool ratio_rule = batch > 1 && rules.distance_ratio > 0;
  const bool gaps = batch > 1 && (rules.min_gap1_sq > 0 || rules.min_gap2_sq > 0);
  Scalar limit1 = 0, limit2 = 0;     // the ratio's limits, set by the first chosen pair
  std::vector<VertexPair> examined;  // this round's proposals so far, taken or deferred
  for (const Proposal& p : sorted) {
    if (static_cast<Index>(out.chosen.size()) >= batch) break;
    const Index v1 = p.v1(), v2 = p.v2();
    const bool partner_taken = v1 < 0 || v2 < 0 ||
                               (p.side == 1 ? constrained2[static_cast<size_t>(v2)] != 0
                                            : constrained1[static_cast<size_t>(v1)] != 0);
    if (partner_taken) {
      out.consumed.emplace_back(p.side, p.vertex);
      ++out.dropped;
      continue;
    }
    if (ratio_rule && !out.chosen.empty()) {
      // Sorted by closeness: past both sides' limits nothing else can join.
      if (p.closeness > std::max(limit1, limit2)) break;
      if (p.closeness > (p.side == 1 ? limit1 : limit2)) {
        examined.push_back({v1, v2});
        continue;
      }
    }
    const bool claimed = std::any_of(out.chosen.begin(), out.chosen.end(),
                                     [&](const VertexPair& c) { return c.v1 == v1 || c.v2 == v2; });
    const bool near =
        gaps && std::any_of(examined.begin(), examined.end(), [&](const VertexPair& e) {
          return (V1.row(e.v1) - V1.row(v1)).squaredNorm() < rules.min_gap1_sq ||
                 (V2.row(e.v2) - V2.row(v2)).squaredNorm() < rules.min_gap2_sq;
        });
    examined.push_back({v1, v2});
    if (claimed || near) continue;
    if (out.chosen.empty()) {
      limit1 = rules.distance_ratio * std::max(p.closeness, rules.floor1);
      limit2 = rules.distance_ratio * std::max(p.closeness, rules.floor2);
    }
    out.chosen.push_back({v1, v2});
    out.consumed.emplace_back(p.side, p.vertex);
  }
  return out;
}

}  // namespace lsmap
