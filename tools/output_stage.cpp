#include "output_stage.h"

#include <pthread.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <ucontext.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <thread>

#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/cleanup_registry.h"
#include "lsmap/io/input_file.h"

namespace lsmap::cli {
namespace {

namespace fs = std::filesystem;

/// Set while commit() renames; a stop signal then waits until it is done.
std::mutex g_commit_mutex;

[[noreturn]] void clean_up_and_exit(int sig) noexcept {
  remove_registered_paths();
  ::_exit(128 + sig);
}

pthread_t g_watcher{};

extern "C" void forward_to_watcher(int sig) { pthread_kill(g_watcher, sig); }

/// Run in a thread that a library started before main() (OpenBLAS' pool): blocks
/// SIGINT/SIGTERM there too, by editing the signal mask the thread returns to.
extern "C" void block_stop_signals_here(int, siginfo_t*, void* context) {
  auto* uc = static_cast<ucontext_t*>(context);
  sigaddset(&uc->uc_sigmask, SIGINT);
  sigaddset(&uc->uc_sigmask, SIGTERM);
}

/// Makes every thread that exists now block SIGINT/SIGTERM, so that only the
/// watcher takes them. Needed because METIS (through CHOLMOD's analysis) traps
/// SIGTERM with a longjmp handler and, when two analyses run at once, can leave
/// it installed with a stale jump buffer: a SIGTERM delivered to any thread that
/// does not block it then crashes the process (SIGSEGV; seen with or without
/// this file's handlers).
void block_stop_signals_in_all_threads() {
  const int sig = SIGRTMIN + 3;
  struct sigaction sa {};
  sa.sa_sigaction = block_stop_signals_here;
  sa.sa_flags = SA_SIGINFO | SA_RESTART;
  sigemptyset(&sa.sa_mask);
  if (sigaction(sig, &sa, nullptr) != 0) return;
  const pid_t self = static_cast<pid_t>(::syscall(SYS_gettid));
  std::error_code ec;
  for (fs::directory_iterator it("/proc/self/task", ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t tid = static_cast<pid_t>(std::atol(it->path().filename().c_str()));
    if (tid <= 0 || tid == self) continue;
    ::syscall(SYS_tgkill, ::getpid(), tid, sig);
  }
  // The handler stays installed: a thread may take the signal later (restoring
  // the default would let that signal end the process).
}

/// The stop-signal thread: SIGINT and SIGTERM are blocked in every other thread,
/// so no computation is ever interrupted (no EINTR, nothing async-signal-unsafe
/// runs in a handler); this thread takes them with sigwait, waits for a commit in
/// progress, removes what is registered and exits.
void wait_for_stop_signal(sigset_t signals) {
  int sig = 0;
  while (sigwait(&signals, &sig) != 0) {
  }
  const std::lock_guard<std::mutex> lock(g_commit_mutex);  // held until _exit
  clean_up_and_exit(sig);
}

/// Removes staging folders and temporary files (`NAME.tmp-PID-...`) in `folder`
/// left by runs that were killed (SIGKILL): those whose process is gone.
void remove_stale_staging(const std::string& folder) {
  std::error_code ec;
  const std::string prefix = staging_prefix;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::string owner;
    if (name.compare(0, prefix.size(), prefix) == 0) {
      owner = name.substr(prefix.size());
    } else if (const auto tmp = name.rfind(atomic_temp_marker); tmp != std::string::npos) {
      owner = name.substr(tmp + std::strlen(atomic_temp_marker));
    } else {
      continue;
    }
    if (owner_process_is_gone(owner)) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

std::string errno_text(int err) { return std::strerror(err); }

/// The folder a destination file lies in ("." for a bare file name).
std::string folder_of(const std::string& destination) {
  const fs::path parent = fs::path(destination).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

/// A key that is the same for two spellings of one path.
std::string path_key(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  return (ec ? fs::path(path) : abs).lexically_normal().string();
}

// Blocks SIGINT and SIGTERM in this thread (before any other thread exists:
// TBB, OpenMP and BLAS threads inherit the mask) and in the threads libraries
// started before main(); returns the set.
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  block_stop_signals_in_all_threads();
  return signals;
}

}  // namespace

void install_cleanup_on_signals() {
  const sigset_t signals = block_stop_signals();
  std::thread watcher(wait_for_stop_signal, signals);
  g_watcher = watcher.native_handle();
  watcher.detach();
  // Threads that libraries started before main() (OpenBLAS' pool) do not block
  // the signals; one delivered to them is passed on to the watcher.
  struct sigaction sa {};
  sa.sa_handler = forward_to_watcher;
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void prepare_run(int argc, char** argv) {
  // pick takes SIGINT/SIGTERM itself (sigtimedwait) and stops with exit 0; it
  // too needs them blocked in the threads libraries started (see above).
  if (argc > 1 && std::string(argv[1]) == "pick") {
    block_stop_signals();
  } else {
    install_cleanup_on_signals();
  }
  set_input_tracking(true);
}

OutputStage::~OutputStage() { clean_up(); }

void OutputStage::clean_up() noexcept {
  for (const int h : cleanup_handles_) unregister_cleanup(h);
  cleanup_handles_.clear();
  std::error_code ec;
  for (const auto& [folder, staging] : staging_) fs::remove_all(staging, ec);
  staging_.clear();
  if (!committed_) {
    // Innermost first; remove() leaves a folder that is not empty alone.
    for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) {
      fs::remove(*it, ec);
    }
  }
  created_folders_.clear();
  entries_.clear();
}

void OutputStage::create_folder(const std::string& folder) {
  // Remember which of the folder and its parents do not exist yet.
  std::vector<std::string> missing;
  std::error_code ec;
  for (fs::path p = fs::path(folder); !p.empty(); p = p.parent_path()) {
    if (fs::exists(fs::symlink_status(p, ec))) break;
    missing.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  // Registered before they are made: a signal between mkdir and the
  // registration left an empty --out behind (cli.robustness signal_TERM failed
  // so once in 7 runs here); an rmdir of a folder not made yet fails harmlessly.
  std::vector<int> handles;
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    handles.push_back(register_cleanup(*it, CleanupKind::empty_folder));
  }
  fs::create_directories(folder, ec);
  for (std::size_t k = 0; k < handles.size(); ++k) {
    const std::string& made = missing[missing.size() - 1 - k];
    if (fs::is_directory(made)) {
      created_folders_.push_back(made);
      cleanup_handles_.push_back(handles[k]);
    } else {
      unregister_cleanup(handles[k]);
    }
  }
  if (ec || !fs::is_directory(folder)) {
    throw_input_error(folder, "",
                      "cannot create the output folder (" +
                          (ec ? ec.message() : std::string("not a folder")) + ")");
  }
}

std::string OutputStage::path_for(const std::string& destination) {
  if (committed_) throw UsageError("OutputStage::path_for: the stage was committed already");
  refuse_output_over_input(destination);
  const std::string key = path_key(destination);
  for (const Entry& e : entries_) {
    if (path_key(e.destination) == key) {
      throw UsageError(destination + ": two outputs of this run would be written to this path");
    }
  }
  const std::string folder = folder_of(destination);
  auto it = staging_.find(folder);
  if (it == staging_.end()) {
    remove_stale_staging(folder);
    // The pid lets a later run tell a killed run's folder from a live one's.
    std::string name = folder + "/" + staging_prefix + std::to_string(::getpid()) + "-XXXXXX";
    std::vector<char> buffer(name.begin(), name.end());
    buffer.push_back('\0');
    // Registered under its final name right after mkdtemp; a signal in between
    // would leave an empty folder, which the next run removes.
    if (::mkdtemp(buffer.data()) == nullptr) {
      const int err = errno;
      throw_input_error(folder, "",
                        "cannot write into the output folder (" + errno_text(err) +
                            "); expected a writable folder");
    }
    cleanup_handles_.push_back(register_cleanup(buffer.data(), CleanupKind::flat_folder));
    it = staging_.emplace(folder, std::string(buffer.data())).first;
  }
  Entry e;
  e.destination = destination;
  e.staged = it->second + "/" + fs::path(destination).filename().string();
  entries_.push_back(e);
  destinations_.push_back(destination);
  return e.staged;
}

void OutputStage::commit() {
  if (committed_) return;
  // 1. Check every destination before anything is moved.
  for (const Entry& e : entries_) {
    struct stat st {};
    if (::lstat(e.staged.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
      throw_input_error(e.destination, "",
                        "the output was not written (internal error); no output was written");
    }
    if (::stat(e.destination.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      throw_input_error(e.destination, "",
                        "is a directory; expected a file name for the output (no output was "
                        "written)");
    }
    const std::string folder = folder_of(e.destination);
    if (::access(folder.c_str(), W_OK | X_OK) != 0) {
      const int err = errno;
      throw_input_error(
          e.destination, "",
          "cannot write into its folder (" + errno_text(err) + "); no output was written");
    }
  }
  // 2. Keep a hard link to every file about to be replaced, so that a failed
  // rename can put the earlier ones back.
  for (size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    struct stat st {};
    if (::lstat(e.destination.c_str(), &st) != 0) continue;
    e.existed = true;
    const std::string backup = staging_[folder_of(e.destination)] + "/.backup-" + std::to_string(i);
    if (::link(e.destination.c_str(), backup.c_str()) == 0) e.backup = backup;
  }
  // 3. Move everything into place; a stop signal waits until this is done.
  const std::lock_guard<std::mutex> committing(g_commit_mutex);
  for (Entry& e : entries_) {
    if (std::rename(e.staged.c_str(), e.destination.c_str()) != 0) {
      const int err = errno;
      for (Entry& m : entries_) {
        if (!m.moved) continue;
        if (!m.backup.empty()) {
          std::rename(m.backup.c_str(), m.destination.c_str());
        } else if (!m.existed) {
          std::remove(m.destination.c_str());
        }  // else: the earlier file could not be linked; the new one stays
      }
      throw_input_error(e.destination, "",
                        "cannot move the output into place (" + errno_text(err) +
                            "); the outputs of this run were taken back");
    }
    e.moved = true;
  }
  committed_ = true;
  clean_up();
}

}  // namespace lsmap::cli
