#pragma once
/// @file threads.h
/// One place that decides how many threads lsmap uses, so that TBB, CHOLMOD and
/// the BLAS under it never oversubscribe the machine.

#include <memory>

namespace lsmap {

/// Number of hardware threads (at least 1).
int hardware_threads();

/// Limits TBB to `threads` workers for the lifetime of the object
/// (threads <= 0 means hardware_threads()). Also sets OpenBLAS' and OpenMP's
/// thread counts through their environment/API so BLAS calls under CHOLMOD obey the same limit.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;
  /// The effective thread count.
  int threads() const { return threads_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int threads_;
};

/// Sets the BLAS (OpenBLAS) thread count for its lifetime and restores the
/// previous one after. For code that runs several CHOLMOD calls side by side
/// (fast mode's two meshes): each BLAS call then gets its share of the cores
/// instead of every call spawning a thread per core. No-op without OpenBLAS.
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads);
  ~ScopedBlasThreads();
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int previous_;
};

/// Threads the BLAS may use now (1 without OpenBLAS).
int blas_threads();

}  // namespace lsmap
