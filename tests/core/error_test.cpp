#include "lsmap/core/error.h"

#include <gtest/gtest.h>

namespace lsmap {

TEST(Error, MessageNamesSourceAndElement) {
  EXPECT_EQ(error_message("a.off", "line 3", "expected 3 numbers"),
            "a.off: line 3: expected 3 numbers");
  EXPECT_EQ(error_message("", "face 2", "bad"), "face 2: bad");
  EXPECT_EQ(error_message("a.off", "", "bad"), "a.off: bad");
}

TEST(Error, ExitCodesFollowTheDesign) {
  EXPECT_EQ(static_cast<int>(UsageError("x").exit_code()), 2);
  EXPECT_EQ(static_cast<int>(InputError("x").exit_code()), 3);
  EXPECT_EQ(static_cast<int>(NumericalError("x").exit_code()), 4);
  try {
    throw_input_error("m.ply", "vertex 7", "not finite");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), ExitCode::bad_input);
    EXPECT_STREQ(e.what(), "m.ply: vertex 7: not finite");
  }
}

}  // namespace lsmap
