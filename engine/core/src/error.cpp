#include "lsmap/core/error.h"

#include <cstdio>

namespace lsmap {

std::string error_message(const std::string& source, const std::string& element,
                          const std::string& message) {
  std::string out;
  for (const std::string* part : {&source, &element}) {
    if (!part->empty()) {
      out += *part;
      out += ": ";
    }
  }
  out += message;
  return out;
}

std::string format_bytes(double bytes) {
  static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 5) {
    bytes /= 1024.0;
    ++u;
  }
  char text[32];
  if (u == 0) {
    std::snprintf(text, sizeof text, "%.0f B", bytes);
  } else {
    std::snprintf(text, sizeof text, "%.3g %s", bytes, units[u]);
  }
  return text;
}

bool names_source(const std::string& message, const std::string& source) {
  const std::string prefix = source + ": ";
  return message.compare(0, prefix.size(), prefix) == 0 ||
         message.find(": " + prefix) != std::string::npos;
}

void throw_input_error(const std::string& source, const std::string& element,
                       const std::string& message) {
  throw InputError(error_message(source, element, message));
}

}  // namespace lsmap
