// Atomic writes: a failed write leaves neither the target nor a temporary file.
#include "lsmap/io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "test_data.h"

namespace lsmap {
namespace {

std::size_t count_entries(const std::string& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(AtomicFile, WritesAndReplaces) {
  const std::string dir = test::temp_dir();
  const std::string path = dir + "/out.txt";
  write_file_atomically(path, [](std::ostream& os) { os << "first"; });
  EXPECT_EQ(slurp(path), "first");
  write_file_atomically(path, [](std::ostream& os) { os << "second\n"; });
  EXPECT_EQ(slurp(path), "second\n");
  EXPECT_EQ(count_entries(dir), 1u);
}

TEST(AtomicFile, ThrowingWriterLeavesNothing) {
  const std::string dir = test::temp_dir();
  const std::string path = dir + "/out.csv";
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& os) {
                                       os << "half a file";
                                       throw std::runtime_error("writer failed");
                                     }),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(count_entries(dir), 0u);
}

TEST(AtomicFile, ThrowingWriterKeepsThePreviousFile) {
  const std::string dir = test::temp_dir();
  const std::string path = dir + "/out.csv";
  write_file_atomically(path, [](std::ostream& os) { os << "good"; });
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& os) {
                                       os << "bad";
                                       throw std::runtime_error("writer failed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "good");
  EXPECT_EQ(count_entries(dir), 1u);
}

TEST(AtomicFile, UnwritableDirectoryIsInputError) {
  const std::string path = test::temp_dir() + "/no/such/dir/out.obj";
  try {
    write_file_atomically(path, [](std::ostream& os) { os << "x"; });
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out.obj"), std::string::npos);
  }
}

TEST(AtomicFile, MeshWriterLeavesOnlyTheTarget) {
  const std::string dir = test::temp_dir();
  const Mesh m(Points::Identity(3, 3), (Triangles(1, 3) << 0, 1, 2).finished());
  for (const char* name : {"m.obj", "m.off", "m.ply"}) write_mesh(dir + "/" + name, m);
  EXPECT_EQ(count_entries(dir), 3u);
}

}  // namespace
}  // namespace lsmap
