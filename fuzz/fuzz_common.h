#pragma once
/// @file fuzz_common.h
/// Shared pieces of the libFuzzer harnesses (fuzz/*.cpp).
///
/// The mesh readers take a path, so each input is written to an in-memory file
/// (memfd) and read through /proc/self/fd/N: no disk traffic, nothing left behind.
///
/// Contract checked by every harness: an input either parses, giving a result
/// that satisfies the documented invariants, or throws lsmap::Error (normally
/// InputError). Anything else -- another exception type escaping, a crash, a
/// sanitizer report, an invariant violation (reported with abort()) -- is a finding.

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/topology.h"

namespace lsmap_fuzz {

/// Prints `what` and aborts, so that libFuzzer records the input as a crash.
[[noreturn]] inline void violation(const std::string& what) {
  std::fprintf(stderr, "FUZZ INVARIANT VIOLATED: %s\n", what.c_str());
  std::abort();
}

/// A reusable in-memory file holding the current input.
class MemFile {
 public:
  MemFile() {
    fd_ = ::memfd_create("lsmap-fuzz", MFD_CLOEXEC);
    if (fd_ < 0) violation("memfd_create failed");
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  /// Replaces the file's content with `data` and returns its path.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    if (::ftruncate(fd_, 0) != 0) violation("ftruncate failed");
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) violation("pwrite failed");
      done += static_cast<std::size_t>(n);
    }
    return path_;
  }

 private:
  int fd_ = -1;
  std::string path_;
};

/// The input's bytes as a string.
inline std::string as_string(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Invariants of a mesh a reader returned: face indices in range, finite coordinates.
inline void check_mesh(const lsmap::Mesh& mesh) {
  const auto nv = mesh.num_vertices();
  const auto& f = mesh.faces();
  for (Eigen::Index r = 0; r < f.rows(); ++r) {
    for (Eigen::Index c = 0; c < f.cols(); ++c) {
      if (f(r, c) < 0 || f(r, c) >= nv) {
        violation("face " + std::to_string(r) + " refers to vertex " + std::to_string(f(r, c)) +
                  " of " + std::to_string(nv));
      }
    }
  }
  if (!mesh.vertices().allFinite()) violation("mesh has non-finite vertex coordinates");
  // What `lsmap check` computes: must work on any mesh a reader accepts
  // (non-manifold, degenerate, duplicate faces, isolated vertices, ...).
  const lsmap::MeshCheck c = lsmap::check_mesh(mesh);
  if (c.vertices != nv || c.faces != mesh.num_faces()) violation("check_mesh miscounts");
  if (c.unreferenced_vertices.size() > static_cast<std::size_t>(nv))
    violation("check_mesh: more unreferenced vertices than vertices");
}

/// Runs `body`; lsmap::Error whose message starts with `source` (DESIGN §5: every
/// error names the file) is an accepted outcome, everything else escapes.
template <class F>
void expect_parse_or_input_error(const std::string& source, F&& body) {
  try {
    body();
  } catch (const lsmap::Error& e) {
    const std::string what = e.what();
    if (what.compare(0, source.size(), source) != 0) {
      violation("error message does not start with the source name '" + source + "': " + what);
    }
  }
}

}  // namespace lsmap_fuzz
