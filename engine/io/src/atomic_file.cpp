#include "lsmap/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/io/cleanup_registry.h"
#include "lsmap/io/input_file.h"

namespace lsmap {
namespace {

std::string errno_text() { return std::strerror(errno); }

/// Removes `<name>.tmp-<pid>-...` files beside `path` whose process is gone (a run
/// killed with SIGKILL, which no handler sees). Files of live processes are left alone.
void remove_stale_temps_beside(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string prefix = p.filename().string() + atomic_temp_marker;
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    if (owner_process_is_gone(name.substr(prefix.size()))) fs::remove(it->path(), ec);
  }
}

/// Creates a fresh, empty file beside `path` (mode 0666 less the umask) and returns its name.
std::string create_temp_beside(const std::string& path, int& handle) {
  static std::atomic<unsigned> counter{0};
  const auto stamp =
      static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count());
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = path + ".tmp-" + std::to_string(::getpid()) + "-" +
                             std::to_string(stamp % 1000000007ULL) + "-" +
                             std::to_string(counter.fetch_add(1));
    unregister_cleanup(handle);
    handle = register_cleanup(name, CleanupKind::file);
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return name;
    }
    if (errno == EEXIST) continue;
    if (errno == ENAMETOOLONG) {
      throw_input_error(shown_output_path(path), "",
                        "the file name is too long; expected a shorter output name");
    }
    throw_input_error(shown_output_path(path), "",
                      std::string("cannot create a file in its folder (") + errno_text() +
                          "); expected a writable folder");
  }
  throw_input_error(shown_output_path(path), "", "cannot create a unique temporary file");
}

/// Flushes the file's data to disk (best effort: a failure here is reported).
bool sync_file(const std::string& name) {
  const int fd = ::open(name.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  return (::close(fd) == 0) && ok;
}

}  // namespace

std::string shown_output_path(const std::string& path) {
  const std::string marker = "/.lsmap-staging-";
  const std::size_t at = path.rfind(marker);
  if (at == std::string::npos) {
    if (path.rfind(marker.substr(1), 0) != 0) return path;
    const std::size_t slash = path.find('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
  }
  const std::size_t slash = path.find('/', at + 1);
  if (slash == std::string::npos) return path;
  return path.substr(0, at) + path.substr(slash);
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer, IfExists if_exists) {
  refuse_output_over_input(path);
  remove_stale_temps_beside(path);
  // Registered before it exists, so that a signal between its creation and the
  // rename cannot leave it behind (cleanup_registry.h).
  std::string temp;
  int handle = -1;
  struct Unregister {
    int& h;
    ~Unregister() { unregister_cleanup(h); }
  } unregister{handle};
  temp = create_temp_beside(path, handle);
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw_input_error(shown_output_path(path), "",
                          "cannot open a temporary file beside it for writing");
      writer(out);
      out.flush();
      if (!out) throw_input_error(shown_output_path(path), "", "write failed (disk full?)");
      out.close();
      if (out.fail()) throw_input_error(shown_output_path(path), "", "closing the file failed");
    }
    if (!sync_file(temp))
      throw_input_error(shown_output_path(path), "",
                        "syncing the file failed (" + errno_text() + ")");
    if (if_exists == IfExists::fail) {
      if (::link(temp.c_str(), path.c_str()) != 0) {
        if (errno == EEXIST) {
          throw_input_error(shown_output_path(path), "",
                            "already exists; expected a new file name (it was not replaced)");
        }
        throw_input_error(shown_output_path(path), "",
                          "cannot create the file (" + errno_text() + ")");
      }
      std::remove(temp.c_str());
    } else if (std::rename(temp.c_str(), path.c_str()) != 0) {
      throw_input_error(shown_output_path(path), "",
                        "cannot move the written file into place (" + errno_text() + ")");
    }
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
}

}  // namespace lsmap
