#include "lsmap/core/threads.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

// OpenBLAS exports these at run time; declared weak so that a build against
// another BLAS still links (then only the environment variables apply). The
// only place lsmap names them: the rest asks blas_threads().
extern "C" void openblas_set_num_threads(int) __attribute__((weak));
extern "C" int openblas_get_num_threads(void) __attribute__((weak));

namespace lsmap {

int hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

struct ThreadLimit::Impl {
  explicit Impl(int n)
      : control(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(n)) {}
  tbb::global_control control;
};

ThreadLimit::ThreadLimit(int threads) : threads_(threads <= 0 ? hardware_threads() : threads) {
  impl_ = std::make_unique<Impl>(threads_);
  const std::string n = std::to_string(threads_);
  setenv("OMP_NUM_THREADS", n.c_str(), 1);
  setenv("OPENBLAS_NUM_THREADS", n.c_str(), 1);
  if (openblas_set_num_threads) openblas_set_num_threads(threads_);
}

ThreadLimit::~ThreadLimit() = default;

int blas_threads() {
  return openblas_get_num_threads ? std::max(1, openblas_get_num_threads()) : 1;
}

ScopedBlasThreads::ScopedBlasThreads(int threads) : previous_(blas_threads()) {
  if (openblas_set_num_threads) openblas_set_num_threads(threads < 1 ? 1 : threads);
}

ScopedBlasThreads::~ScopedBlasThreads() {
  if (openblas_set_num_threads) openblas_set_num_threads(previous_);
}

}  // namespace lsmap
