// The cleanup registry that SIGINT/SIGTERM use (docs/robustness.md row 38):
// registered temporary files and folders are removed from a signal handler, and
// temporary files of killed runs are removed by the next write.
#include "lsmap/io/cleanup_registry.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "test_data.h"

namespace lsmap {
namespace {

namespace fs = std::filesystem;

extern "C" void remove_and_exit(int sig) {
  remove_registered_paths();
  ::_exit(128 + sig);
}

/// A pid that no process has (the pid of a child that has been reaped).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST(CleanupRegistry, SignalHandlerRemovesRegisteredFilesAndFolders) {
  const std::string dir = test::temp_dir();
  const std::string out = dir + "/out", staging = out + "/.lsmap-staging-x";
  const std::string temp = dir + "/result.obj.tmp-1-2-3", kept = dir + "/kept.txt";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGTERM, remove_and_exit);
    fs::create_directories(staging);
    const int h_out = register_cleanup(out, CleanupKind::empty_folder);
    const int h_staging = register_cleanup(staging, CleanupKind::flat_folder);
    for (const char* name : {"/a.obj", "/b.json", "/.backup-0"})
      std::ofstream(staging + name) << "x";
    std::ofstream(temp) << "partial";
    register_cleanup(temp, CleanupKind::file);
    std::ofstream(kept) << "mine";
    const int h_kept = register_cleanup(kept, CleanupKind::file);
    unregister_cleanup(h_kept);  // moved into place: no longer a temporary
    if (h_out < 0 || h_staging < 0) ::_exit(1);
    ::raise(SIGTERM);
    ::_exit(2);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(out));  // emptied by the staging's removal, then removed
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_TRUE(fs::exists(kept));
}

TEST(CleanupRegistry, AnEmptyFolderEntryLeavesAFolderThatIsNotEmpty) {
  const std::string dir = test::temp_dir();
  const std::string out = dir + "/out";
  fs::create_directories(out);
  std::ofstream(out + "/someone_elses.txt") << "x";
  const int h = register_cleanup(out, CleanupKind::empty_folder);
  remove_registered_paths();
  unregister_cleanup(h);
  EXPECT_TRUE(fs::exists(out + "/someone_elses.txt"));
}

TEST(CleanupRegistry, OwnerProcessIsGoneOnlyForDeadPids) {
  EXPECT_FALSE(owner_process_is_gone(std::to_string(::getpid()) + "-123"));
  EXPECT_TRUE(owner_process_is_gone(std::to_string(dead_pid()) + "-123"));
  EXPECT_FALSE(owner_process_is_gone("abc-123"));
  EXPECT_FALSE(owner_process_is_gone("123"));
  EXPECT_FALSE(owner_process_is_gone(""));
}

TEST(CleanupRegistry, WriteRemovesTemporariesOfKilledRunsOnly) {
  const std::string dir = test::temp_dir();
  const std::string path = dir + "/report.json";
  const std::string stale = path + atomic_temp_marker + std::to_string(dead_pid()) + "-5-0";
  const std::string live = path + atomic_temp_marker + std::to_string(::getpid()) + "-5-0";
  const std::string other =
      dir + "/other.json" + atomic_temp_marker + std::to_string(dead_pid()) + "-5-0";
  for (const std::string& f : {stale, live, other}) std::ofstream(f) << "partial";
  write_file_atomically(path, [](std::ostream& os) { os << "{}"; });
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));  // another output's: its own next write removes it
  EXPECT_TRUE(fs::exists(path));
}

TEST(CleanupRegistry, IfExistsFailNeverReplaces) {
  const std::string dir = test::temp_dir();
  const std::string path = dir + "/k.json";
  std::ofstream(path) << "mine";
  EXPECT_THROW(write_file_atomically(
                   path, [](std::ostream& os) { os << "new"; }, IfExists::fail),
               InputError);
  std::ifstream in(path);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "mine");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);  // no temporary file left
  write_file_atomically(
      dir + "/new.json", [](std::ostream& os) { os << "new"; }, IfExists::fail);
  EXPECT_TRUE(fs::exists(dir + "/new.json"));
}

}  // namespace
}  // namespace lsmap
