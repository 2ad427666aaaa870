#include "test_data.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace lsmap::test {
namespace {

std::string checked(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "test data missing: " << path
                  << " (run scripts/setup.sh; shared/data must sit beside the checkout)";
  }
  return path;
}

}  // namespace

std::string shared_data(const std::string& relative) {
  const char* env = std::getenv("LSMAP_SHARED_DATA");
  return checked(std::string(env ? env : LSMAP_SHARED_DATA_DIR) + "/" + relative);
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
