#pragma once
// Helpers shared by the io tests: write small files, check InputError messages.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap::test {

/// Writes `bytes` to `dir/name` verbatim and returns the path.
inline std::string write_bytes(const std::string& dir, const std::string& name,
                               const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

/// Runs `f`, expects an InputError whose message contains every string in `parts`.
inline void expect_input_error(const std::function<void()>& f,
                               std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected InputError, nothing thrown";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& part : parts) {
      EXPECT_NE(what.find(part), std::string::npos)
          << "message '" << what << "' lacks '" << part << "'";
    }
    EXPECT_EQ(e.exit_code(), ExitCode::bad_input);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got " << e.what();
  }
}

}  // namespace lsmap::test
