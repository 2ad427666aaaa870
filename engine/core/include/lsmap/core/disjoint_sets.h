#pragma once
/// @file disjoint_sets.h
/// Union-find over the indices 0..n-1 (path halving, union by size): the one
/// used for mesh components, vertex fans and the least-squares system's graph.

#include <numeric>
#include <utility>
#include <vector>

#include "lsmap/core/types.h"

namespace lsmap {

/// Disjoint sets of the indices 0..n-1, each index starting in a set of its own.
/// Indices are not range-checked (callers pass indices they own); nothing throws
/// except std::bad_alloc from the constructor.
class DisjointSets {
 public:
  /// n singleton sets.
  explicit DisjointSets(Index n)
      : parent_(static_cast<size_t>(n)), size_(static_cast<size_t>(n), 1) {
    std::iota(parent_.begin(), parent_.end(), Index{0});
  }
  /// The representative of x's set (the same for every member until the next unite()).
  Index find(Index x) {
    while (parent_[static_cast<size_t>(x)] != x) {
      parent_[static_cast<size_t>(x)] =
          parent_[static_cast<size_t>(parent_[static_cast<size_t>(x)])];
      x = parent_[static_cast<size_t>(x)];
    }
    return x;
  }
  /// Merges the sets of a and b (no effect when they are already one).
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[static_cast<size_t>(a)] < size_[static_cast<size_t>(b)]) std::swap(a, b);
    parent_[static_cast<size_t>(b)] = a;
    size_[static_cast<size_t>(a)] += size_[static_cast<size_t>(b)];
  }
  /// The number of indices in x's set.
  Index size_of(Index x) { return size_[static_cast<size_t>(find(x))]; }
  /// Re-initialises the first n sets (n <= the constructor's n) for reuse.
  void reset(Index n) {
    for (Index i = 0; i < n; ++i) {
      parent_[static_cast<size_t>(i)] = i;
      size_[static_cast<size_t>(i)] = 1;
    }
  }

 private:
  std::vector<Index> parent_;
  std::vector<Index> size_;
};

}  // namespace lsmap
