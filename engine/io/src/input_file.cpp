#include "lsmap/io/input_file.h"

#include <cerrno>
#include <cstring>

#include "lsmap/core/error.h"

namespace lsmap {

std::ifstream open_text_input(const std::string& path, const std::string& expected,
                              std::uintmax_t max_bytes) {
  const std::uintmax_t size = require_regular_file(path, expected);
  if (size > max_bytes) {
    throw_input_error(path, "",
                      "the file has " + format_bytes(static_cast<double>(size)) + "; expected " +
                          expected + " of at most " + format_bytes(static_cast<double>(max_bytes)));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw_input_error(path, "", std::string("cannot open file (") + std::strerror(errno) + ")");
  }
  return in;
}

}  // namespace lsmap
