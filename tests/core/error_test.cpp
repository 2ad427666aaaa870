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

namespace lsmap {

TEST(Error, NumericalErrorsGetTheSourceOnce) {
  EXPECT_TRUE(names_source("a.off: face 2: bad", "a.off"));
  EXPECT_TRUE(names_source("basis transfer: a.off: bad", "a.off"));
  EXPECT_FALSE(names_source("CholeskySolver::solve: bad", "a.off"));
  EXPECT_FALSE(names_source("a.offset: bad", "a.off"));
  try {
    naming_numerical_errors("a.off", []() -> int {
      throw NumericalError("CholeskySolver::factorize: matrix not positive definite");
    });
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_STREQ(e.what(), "a.off: CholeskySolver::factorize: matrix not positive definite");
  }
  try {  // already named: unchanged
    naming_numerical_errors("a.off", [] { throw NumericalError("a.off: face 3: bad"); });
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_STREQ(e.what(), "a.off: face 3: bad");
  }
  // Other errors pass untouched; results come back.
  EXPECT_THROW(naming_numerical_errors("a.off", [] { throw UsageError("x"); }), UsageError);
  EXPECT_EQ(naming_numerical_errors("a.off", [] { return 7; }), 7);
}

}  // namespace lsmap
