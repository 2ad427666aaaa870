#pragma once
// Small meshes and helpers shared by the landmark tests.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/mesh/mesh.h"
#include "test_data.h"

namespace lsmap::test {

/// The message of the InputError that `f` throws (fails the test if it throws
/// nothing or something else).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return {};
}

/// Opens a file of shared/data for reading (fails the test if it cannot).
inline std::ifstream open_shared(const std::string& relative) {
  std::ifstream in(shared_data(relative), std::ios::binary);
  EXPECT_TRUE(in.good()) << relative;
  return in;
}

}  // namespace lsmap::test
