#pragma once
/// @file cleanup_registry.h
/// Temporary files and folders that must not outlive a stopped process
/// (docs/robustness.md, signals row).
///
/// write_file_atomically() registers its temporary file and the tools' output
/// staging registers its staging folders while they exist. A SIGINT/SIGTERM
/// handler (tools/output_stage.cpp, install_cleanup_on_signals()) calls
/// remove_registered_paths() and exits, so an interrupted run leaves nothing
/// behind. The registry is a fixed table of slots claimed with atomics, so that
/// the handler can read it at any moment without a lock.

#include <string>

namespace lsmap {

/// How a registered path is removed.
enum class CleanupKind {
  file,          ///< unlink(2)
  flat_folder,   ///< the files directly inside, then the folder (no subfolders expected)
  empty_folder,  ///< rmdir(2) only: left alone if something else was put there
};

/// Registers `path` for removal; returns a handle for unregister_cleanup(), or -1
/// when the table (64 slots) is full or the path is longer than PATH_MAX (then it
/// is simply not cleaned up on a signal). Thread-safe; never throws.
int register_cleanup(const std::string& path, CleanupKind kind) noexcept;

/// Forgets a registration (the path was renamed into place or removed). -1 is ignored.
void unregister_cleanup(int handle) noexcept;

/// Removes every registered path, the most recently registered first.
/// Async-signal-safe: it uses only open, getdents64, unlinkat, rmdir and close.
void remove_registered_paths() noexcept;

/// True if `pid_and_rest` starts with "<pid>-" and no process has that pid
/// (kill(pid, 0) fails with ESRCH): the temporary file or staging folder named
/// so was left by a run that was killed (SIGKILL) and may be removed. False for
/// a live process and for text that holds no pid.
bool owner_process_is_gone(const std::string& pid_and_rest);

}  // namespace lsmap
