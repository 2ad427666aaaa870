#include "lsmap/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <ostream>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {
namespace {

std::string errno_text() { return std::strerror(errno); }

/// Creates a fresh, empty file beside `path` (mode 0666 less the umask) and returns its name.
std::string create_temp_beside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const auto stamp =
      static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count());
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = path + ".tmp-" + std::to_string(::getpid()) + "-" +
                             std::to_string(stamp % 1000000007ULL) + "-" +
                             std::to_string(counter.fetch_add(1));
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return name;
    }
    if (errno != EEXIST) {
      throw_input_error(path, "",
                        "cannot create temporary file " + name + " (" + errno_text() +
                            "); expected a writable directory");
    }
  }
  throw_input_error(path, "", "cannot create a unique temporary file");
}

/// Flushes the file's data to disk (best effort: a failure here is reported).
bool sync_file(const std::string& name) {
  const int fd = ::open(name.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  return (::close(fd) == 0) && ok;
}

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer) {
  const std::string temp = create_temp_beside(path);
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw_input_error(path, "", "cannot open temporary file " + temp + " for writing");
      writer(out);
      out.flush();
      if (!out) throw_input_error(path, "", "write failed (disk full?)");
      out.close();
      if (out.fail()) throw_input_error(path, "", "closing the file failed");
    }
    if (!sync_file(temp))
      throw_input_error(path, "", "syncing the file failed (" + errno_text() + ")");
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
      throw_input_error(path, "", "cannot rename temporary file onto it (" + errno_text() + ")");
    }
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
}

}  // namespace lsmap
