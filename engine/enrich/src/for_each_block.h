#pragma once
// Internal: runs the field-solve blocks of a Voronoi diagram in parallel (TBB,
// one block per task) or in order.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "lsmap/core/types.h"

namespace lsmap::detail {

template <class Fn>
void for_each_block(Index blocks, bool parallel, const Fn& run_block) {
  if (!parallel) {
    for (Index b = 0; b < blocks; ++b) run_block(b);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<Index>(0, blocks, 1),
                    [&](const tbb::blocked_range<Index>& r) {
                      for (Index b = r.begin(); b < r.end(); ++b) run_block(b);
                    });
}

}  // namespace lsmap::detail
