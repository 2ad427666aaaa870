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

// Adversarial run (issue 15, class 1): 100k nested '[' in "pairs" crashed lsmap map
// and the picker with SIGSEGV: the message was built with json::dump(), which
// recurses once per level. Nesting beyond max_json_depth is now refused by the
// parse itself, in every position, with a message naming the limit.
TEST(FuzzRegressions, DeepNestingIsAnInputErrorWithoutRecursion) {
  const std::string head = "{\"format\": \"landmark-pairs\", \"version\": 1, \"pairs\": ";
  for (const std::size_t depth : {std::size_t{65}, std::size_t{1000}, std::size_t{200000}}) {
    const std::string open(depth, '['), object_open = [&] {
      std::string s;
      for (std::size_t i = 0; i < depth; ++i) s += "{\"a\":";
      return s;
    }();
    for (const std::string& text :
         {head + open + "}", open, head + "[{\"src\": {\"vertex\": 0}, \"dst\": " + open,
          head + "[{\"name\": " + object_open + "1}]}",
          head + open + std::string(depth, ']') + "}"}) {
      const std::string m = json_error(text, "deep.json");
      EXPECT_EQ(m.rfind("deep.json: ", 0), 0u) << m.substr(0, 200);
      EXPECT_NE(m.find("nested deeper than 64 levels"), std::string::npos) << m.substr(0, 200);
      EXPECT_LT(m.size(), 300u);
    }
  }
  // 64 levels are still parsed (and then rejected for what they hold, with a short message).
  const std::string at_limit = head +
                               "[{\"src\": {\"vertex\": 0}, \"dst\": " + std::string(61, '[') +
                               std::string(61, ']') + "}]}";
  const std::string m = json_error(at_limit, "deep.json");
  EXPECT_EQ(m.find("nested deeper"), std::string::npos) << m;
  EXPECT_NE(m.find("pair 0"), std::string::npos) << m;
}

// A wide value in a message is described, not dumped.
TEST(FuzzRegressions, WideValuesAreNotDumpedIntoMessages) {
  std::string wide = "[";
  for (int i = 0; i < 100000; ++i) wide += (i ? ",1" : "1");
  wide += "]";
  const std::string m = json_error(
      "{\"format\": \"landmark-pairs\", \"version\": 1, \"pairs\": "
      "[{\"src\": {\"vertex\": 0}, \"dst\": " +
          wide + "}]}",
      "wide.json");
  EXPECT_NE(m.find("an array of 100000 values"), std::string::npos) << m.substr(0, 300);
  EXPECT_LT(m.size(), 400u);
}

// Issue 15, class 6: an index written as -0 is 0, not "negative".
TEST(FuzzRegressions, MinusZeroIndexIsZero) {
  std::istringstream in(
      "{\"format\": \"landmark-pairs\", \"version\": 1, \"pairs\": "
      "[{\"src\": {\"vertex\": -0}, \"dst\": {\"face\": -0, \"w\": [1, 0, 0]}}]}");
  const RawLandmarks raw = read_landmarks_json(in, "zero.json");
  ASSERT_EQ(raw.size(), 1u);
  EXPECT_EQ(raw[0].src.vertex, 0);
  EXPECT_EQ(raw[0].dst.face, 0);
  std::istringstream one(
      "{\"format\": \"landmark-pairs\", \"version\": 1, \"index_base\": 1, "
      "\"pairs\": [{\"src\": {\"vertex\": -0}, \"dst\": {\"vertex\": 1}}]}");
  const std::string m = test::input_error([&] { read_landmarks_json(one, "zero1.json"); });
  EXPECT_NE(m.find("below the index base 1"), std::string::npos) << m;
}

}  // namespace
}  // namespace lsmap
