#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>

#include "cli_common.h"
#include "verbosity.h"

namespace lsmap::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The one bar of this process (a run draws a single bar that moves through
// the phases; end_progress_line() finishes it before any other output).
struct BarState {
  std::mutex mutex;
  bool drawn = false;  // a partial line is on stderr
  Clock::time_point start = Clock::now();
  double iteration = 0, iterations = 0;  // from the "enrich" events
  std::string phase;
  double done = 0, total = 0;
};

BarState& bar() {
  static BarState state;
  return state;
}

std::string duration_text(double seconds) {
  char text[32];
  if (seconds < 60) {
    std::snprintf(text, sizeof text, "%.0fs", seconds);
  } else if (seconds < 3600) {
    std::snprintf(text, sizeof text, "%dm%02ds", static_cast<int>(seconds / 60),
                  static_cast<int>(std::fmod(seconds, 60)));
  } else {
    std::snprintf(text, sizeof text, "%dh%02dm", static_cast<int>(seconds / 3600),
                  static_cast<int>(std::fmod(seconds, 3600) / 60));
  }
  return text;
}

}  // namespace

double overall_fraction(double iteration, double iterations, double phase_fraction) {
  if (iterations <= 0) return 0;
  return std::clamp((iteration + std::clamp(phase_fraction, 0.0, 1.0)) / iterations, 0.0, 1.0);
}

std::string progress_line(const std::string& phase, double iteration, double iterations,
                          double phase_fraction, double elapsed_s) {
  constexpr int width = 24;
  const double f = overall_fraction(iteration, iterations, phase_fraction);
  const int filled = static_cast<int>(f * width);
  std::string line = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(width - filled), ' ') + "] ";
  char text[96];
  std::snprintf(text, sizeof text, "%3.0f%% ", 100 * f);
  line += text;
  if (iterations > 0) {
    std::snprintf(text, sizeof text, "iteration %d/%d ",
                  static_cast<int>(std::min(iteration + 1, iterations)),
                  static_cast<int>(iterations));
    line += text;
  }
  std::snprintf(text, sizeof text, "%-9s ", phase.c_str());
  line += text;
  line += "elapsed " + duration_text(elapsed_s);
  // The ETA assumes the rest goes at the pace so far; it needs some progress first.
  if (f >= 0.02 && f < 1) line += ", ETA " + duration_text(elapsed_s * (1 - f) / f);
  return line;
}

ProgressCallback make_progress(const std::string& mode) {
  std::string m = verbosity() == Verbosity::quiet ? "none" : mode;
  if (m == "auto") m = isatty(fileno(stderr)) ? "bar" : "none";
  if (m == "none") return {};
  if (m == "jsonl") {
    return [](const ProgressEvent& e) {
      std::fprintf(stderr, "{\"phase\":\"%s\",\"done\":%g,\"total\":%g}\n", e.phase.c_str(), e.done,
                   e.total);
    };
  }
  bar().start = Clock::now();
  return [](const ProgressEvent& e) {
    BarState& b = bar();
    const std::lock_guard<std::mutex> lock(b.mutex);
    if (e.phase == "enrich") {
      b.iteration = e.done;
      b.iterations = e.total;
    }
    b.phase = e.phase;
    b.done = e.done;
    b.total = e.total;
    const double phase_fraction = e.phase == "pair" && e.total > 0 ? e.done / e.total : 0;
    const double elapsed = std::chrono::duration<double>(Clock::now() - b.start).count();
    // \r and "erase to end of line": the line is redrawn in place, never repeated.
    std::fprintf(
        stderr, "\r%s\033[K",
        progress_line(e.phase, b.iteration, b.iterations, phase_fraction, elapsed).c_str());
    std::fflush(stderr);
    b.drawn = true;
  };
}

void end_progress_line() {
  BarState& b = bar();
  const std::lock_guard<std::mutex> lock(b.mutex);
  if (!b.drawn) return;
  std::fputc('\n', stderr);
  std::fflush(stderr);
  b.drawn = false;
}

}  // namespace lsmap::cli
