#pragma once
/// @file test_data.h
/// Paths to the real meshes tests read (never copied into the repository).
///
/// The external corpus (the real meshes of data/MANIFEST.md, fetched by
/// scripts/fetch_corpus.sh) lives in the folder named by the environment
/// variable LSMAP_TEST_DATA, by default the configure-time LSMAP_SHARED_DATA_DIR
/// (../shared/data beside the checkout). A test that reads it:
///  - starts with LSMAP_REQUIRE_CORPUS(), which skips it with one line naming
///    LSMAP_TEST_DATA when the corpus is absent, and
///  - is listed in the CORPUS filter of its module in tests/CMakeLists.txt, which
///    gives it the CTest label `corpus`. shared_data() fails a test that is not
///    so labelled (the other tests run with LSMAP_TEST_NOT_CORPUS=1), so the
///    labels cannot drift from what the tests read.

#include <gtest/gtest.h>

#include <string>

namespace lsmap::test {

/// The corpus folder: $LSMAP_TEST_DATA, else the configure-time default.
std::string corpus_dir();
/// True if corpus_dir() is an existing directory.
bool corpus_available();
/// The one line a corpus test prints when it skips (names LSMAP_TEST_DATA).
std::string corpus_skip_reason();

/// Path of a file of the corpus (e.g. "paper/horse.ply"). Fails the current
/// test (and returns the path anyway) if the file does not exist, if the corpus
/// is absent (the test lacks LSMAP_REQUIRE_CORPUS()) or if the test is not
/// labelled `corpus`.
std::string shared_data(const std::string& relative);
/// Path of a CGAL demo mesh (e.g. "armadillo.off"), unpacked by scripts/setup.sh.
std::string cgal_mesh(const std::string& name);
/// Path of a file in the repository (e.g. "data/torus.off").
std::string source_file(const std::string& relative);
/// A fresh empty temporary directory for this test (removed by the OS, not the test).
std::string temp_dir();

}  // namespace lsmap::test

/// First statement of a test that reads the corpus: skips it when the corpus is absent.
#define LSMAP_REQUIRE_CORPUS()                             \
  do {                                                     \
    if (!::lsmap::test::corpus_available()) {              \
      GTEST_SKIP() << ::lsmap::test::corpus_skip_reason(); \
    }                                                      \
  } while (false)
