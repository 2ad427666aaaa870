#include "openmp_env.h"

#include <unistd.h>
#include <valgrind/valgrind.h>

#include <cstdlib>

namespace lsmap::cli {

void limit_openmp_threads(char** argv) {
  if (std::getenv("OMP_THREAD_LIMIT") != nullptr || std::getenv("LSMAP_NO_REEXEC") != nullptr) {
    return;
  }
  if (RUNNING_ON_VALGRIND) return;
  setenv("OMP_THREAD_LIMIT", "1", 1);
  setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
  execv("/proc/self/exe", argv);  // returns only on failure: then go on as we are
}

}  // namespace lsmap::cli
