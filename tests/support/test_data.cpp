#include "test_data.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace lsmap::test {
namespace {

std::string checked(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "test data missing: " << path << " (run scripts/setup.sh)";
  }
  return path;
}

}  // namespace

std::string corpus_dir() {
  const char* env = std::getenv("LSMAP_TEST_DATA");
  return env && *env ? std::string(env) : std::string(LSMAP_SHARED_DATA_DIR);
}

bool corpus_available() { return std::filesystem::is_directory(corpus_dir()); }

std::string corpus_skip_reason() {
  return "corpus not found at " + corpus_dir() +
         ": set LSMAP_TEST_DATA to the corpus folder (data/MANIFEST.md, scripts/fetch_corpus.sh)";
}

std::string shared_data(const std::string& relative) {
  const std::string path = corpus_dir() + "/" + relative;
  const char* not_corpus = std::getenv("LSMAP_TEST_NOT_CORPUS");
  if (not_corpus && std::string(not_corpus) == "1") {
    ADD_FAILURE() << "this test reads the corpus (" << relative
                  << ") but is not labelled `corpus`: add it to its module's CORPUS filter in "
                     "tests/CMakeLists.txt";
  }
  if (!corpus_available()) {
    ADD_FAILURE() << "this test reads the corpus (" << relative
                  << ") but does not start with LSMAP_REQUIRE_CORPUS(); " << corpus_skip_reason();
    return path;
  }
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "corpus file missing: " << path
                  << " (LSMAP_TEST_DATA names an incomplete corpus; see data/MANIFEST.md)";
  }
  return path;
}

std::string cgal_mesh(const std::string& name) {
  const char* env = std::getenv("LSMAP_CGAL_DATA");
  return checked(std::string(env ? env : LSMAP_CGAL_DATA_DIR) + "/" + name);
}

std::string source_file(const std::string& relative) {
  return checked(std::string(LSMAP_SOURCE_DIR) + "/" + relative);
}

std::string temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "lsmap-test";
  if (info) name += std::string("-") + info->test_suite_name() + "-" + info->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace lsmap::test
