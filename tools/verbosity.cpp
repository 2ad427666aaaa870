#include "verbosity.h"

#include <iostream>

#include "progress_bar.h"

namespace lsmap::cli {
namespace {
Verbosity& stored_verbosity() {
  static Verbosity v = Verbosity::normal;
  return v;
}
}  // namespace

void set_verbosity(Verbosity v) { stored_verbosity() = v; }
Verbosity verbosity() { return stored_verbosity(); }

void print_note(const std::string& command, const std::string& text) {
  if (verbosity() == Verbosity::quiet) return;
  end_progress_line();
  std::cerr << "lsmap " << command << ": note: " << text << "\n";
}

void print_warning(const std::string& command, const std::string& text) {
  end_progress_line();
  std::cerr << "lsmap " << command << ": warning: " << text << "\n";
}

std::ostream& summary_stream() {
  end_progress_line();
  if (verbosity() != Verbosity::quiet) return std::cout;
  static std::ostream discard(nullptr);  // no buffer: every write is dropped
  return discard;
}

}  // namespace lsmap::cli
