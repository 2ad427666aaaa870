#pragma once
/// @file progress_bar.h
/// The progress output of the subcommands (--progress auto|bar|jsonl|none):
/// one bar per run, redrawn in place on stderr, that shows the overall share
/// done, the iteration i/N, the phase, the elapsed time and an ETA; and
/// end_progress_line(), which ends that line before any other output.

#include <string>

#include "lsmap/core/progress.h"

namespace lsmap::cli {

// make_progress() (declared in cli_common.h) is defined in progress_bar.cpp:
// --progress auto|bar|jsonl|none gives this bar on stderr when it is a terminal
// (auto; nothing otherwise, and nothing under -q), or JSON lines
// ({"phase", "done", "total"}, one per event) for other programs.

/// Ends the bar's line with a newline if a bar was drawn (idempotent). Called
/// before a summary, a warning or an error is printed.
void end_progress_line();

/// Share of the run done: (iteration + phase_fraction) / iterations, clamped to
/// [0, 1]; 0 before the iterations are known (iterations <= 0).
double overall_fraction(double iteration, double iterations, double phase_fraction);

/// The bar's text (without "\r"): "[#####   ]  40% iteration 2/3 pair      elapsed 3s, ETA 5s".
/// `iteration` is 0-based (shown +1); the ETA appears from 2 % done on and is
/// elapsed × (1 − f) / f.
std::string progress_line(const std::string& phase, double iteration, double iterations,
                          double phase_fraction, double elapsed_s);

}  // namespace lsmap::cli
