#include "lsmap/core/error.h"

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

void throw_input_error(const std::string& source, const std::string& element,
                       const std::string& message) {
  throw InputError(error_message(source, element, message));
}

}  // namespace lsmap
