#include "lsmap/core/progress.h"

namespace lsmap {

void report_progress(const ProgressCallback& callback, const std::string& phase, double done,
                     double total) {
  if (callback) callback(ProgressEvent{phase, done, total});
}

}  // namespace lsmap
