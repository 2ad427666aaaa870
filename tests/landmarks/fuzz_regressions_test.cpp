// Regression tests for inputs found by the libFuzzer harnesses (fuzz/, scripts/fuzz.sh):
// each one crashed or let a non-lsmap exception escape; it must be an InputError
// naming the file. Inputs are minimised and kept inline.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "landmark_test_util.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {
namespace {

/// The message of the InputError that reading `text` as JSON landmarks throws.
std::string json_error(const std::string& text, const std::string& source) {
  return test::input_error([&] {
    std::istringstream in(text);
    read_landmarks_json(in, source);
  });
}

// fuzz_landmarks_json, crash-51d27efc4a197d34d772e2658e4a41d63f63c158 (minimised):
// nlohmann::json throws json::out_of_range (406, "number overflow") for a number
// beyond the range of double, and read_landmarks_json caught only json::parse_error,
// so the exception escaped (lsmap map: exit 1, "internal error", no file name).
TEST(FuzzRegressions, JsonNumberOverflowIsAnInputError) {
  for (const std::string& text :
       {std::string("[1e400]"),
        std::string("{\"format\": \"landmark-pairs\", \"version\": 1, \"pairs\": [{\"src\": "
                    "{\"vertex\": 0}, \"dst\": {\"position\": [1e400, 0, 0]}}]}"),
        std::string("{\"format\":\"landmark-pairs\",\"version\":1,\"pairs\":[{\"src\":"
                    "{\"vertex\":1},\"dst\":-1e400}]}")}) {
    const std::string m = json_error(text, "big.json");
    EXPECT_EQ(m.rfind("big.json", 0), 0u) << text << " -> " << m;
  }
}

}  // namespace
}  // namespace lsmap
