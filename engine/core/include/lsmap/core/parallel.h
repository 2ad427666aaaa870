#pragma once
/// @file parallel.h
/// Running the same work on both sides of a mapping, side by side or in turn.

#include <tbb/parallel_invoke.h>

#include "lsmap/core/side.h"

namespace lsmap {

/// Calls work(Side::m1) and work(Side::m2): in parallel (TBB) when `parallel`
/// (fast mode), else in sequence, m1 first (paper mode, and bit-reproducible
/// runs). `work` must be safe to run concurrently on the two sides; an
/// exception thrown by either call is rethrown here.
template <class F>
void for_both_sides(bool parallel, F&& work) {
  if (parallel) {
    tbb::parallel_invoke([&] { work(Side::m1); }, [&] { work(Side::m2); });
  } else {
    work(Side::m1);
    work(Side::m2);
  }
}

}  // namespace lsmap
