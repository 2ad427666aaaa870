#include "lsmap/io/cleanup_registry.h"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace lsmap {
namespace {

constexpr int kSlots = 64;

/// One registration. `state`: 0 free, 1 being written, 2 registered.
struct Slot {
  std::atomic<int> state{0};
  std::atomic<unsigned long> order{0};
  CleanupKind kind = CleanupKind::file;
  char path[PATH_MAX] = {};
};

Slot g_slots[kSlots];
std::atomic<unsigned long> g_order{0};

/// The layout of one linux_dirent64 record (getdents64(2)).
struct Dirent64 {
  unsigned long long d_ino;
  long long d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[1];
};

void remove_flat_folder(const char* path) noexcept {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW);
  if (fd >= 0) {
    alignas(8) char buffer[4096];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        const auto* d = reinterpret_cast<const Dirent64*>(buffer + off);
        const char* name = d->d_name;
        if (!(name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0')))) {
          ::unlinkat(fd, name, 0);
        }
        off += d->d_reclen;
      }
    }
    ::close(fd);
  }
  ::rmdir(path);
}

}  // namespace

int register_cleanup(const std::string& path, CleanupKind kind) noexcept {
  if (path.empty() || path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].kind = kind;
    g_slots[i].order.store(++g_order);
    g_slots[i].state.store(2);
    return i;
  }
  return -1;
}

void unregister_cleanup(int handle) noexcept {
  if (handle < 0 || handle >= kSlots) return;
  g_slots[handle].state.store(0);
}

void remove_registered_paths() noexcept {
  // Newest first: a staging folder goes before the output folder that holds it.
  unsigned long below = ~0UL;
  for (;;) {
    int best = -1;
    unsigned long best_order = 0;
    for (int i = 0; i < kSlots; ++i) {
      if (g_slots[i].state.load() != 2) continue;
      const unsigned long o = g_slots[i].order.load();
      if (o < below && o > best_order) {
        best = i;
        best_order = o;
      }
    }
    if (best < 0) return;
    below = best_order;
    const Slot& s = g_slots[best];
    switch (s.kind) {
      case CleanupKind::file:
        ::unlink(s.path);
        break;
      case CleanupKind::flat_folder:
        remove_flat_folder(s.path);
        break;
      case CleanupKind::empty_folder:
        ::rmdir(s.path);
        break;
    }
  }
}

bool owner_process_is_gone(const std::string& pid_and_rest) {
  long pid = 0;
  std::size_t i = 0;
  for (; i < pid_and_rest.size() && i < 12 && pid_and_rest[i] >= '0' && pid_and_rest[i] <= '9';
       ++i) {
    pid = pid * 10 + (pid_and_rest[i] - '0');
  }
  if (i == 0 || pid <= 0 || i >= pid_and_rest.size() || pid_and_rest[i] != '-') return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace lsmap
