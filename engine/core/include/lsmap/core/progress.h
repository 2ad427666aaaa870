#pragma once
/// @file progress.h
/// Progress reporting from long computations to whoever drives them (the
/// command line draws a bar or writes JSON lines; a library user may ignore it).

#include <functional>
#include <string>

namespace lsmap {

/// One progress event: a phase name, and work done out of total (total 0 = unknown).
struct ProgressEvent {
  std::string phase;
  double done = 0;
  double total = 0;
};

/// Called from the thread that runs the computation; must be cheap and must not throw.
using ProgressCallback = std::function<void(const ProgressEvent&)>;

/// Calls `callback` if it is set.
void report_progress(const ProgressCallback& callback, const std::string& phase, double done,
                     double total);

}  // namespace lsmap
