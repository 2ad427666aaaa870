// Malformed input: every error is an InputError naming the file and the element.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

#include "io_test_util.h"
#include "lsmap/io/mesh_io.h"
#include "test_data.h"

namespace lsmap {
namespace {

using test::expect_input_error;
using test::write_bytes;

const char* kTriangleOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TEST(Malformed, MissingFile) {
  const std::string path = test::temp_dir() + "/does-not-exist.obj";
  expect_input_error([&] { read_mesh(path); }, {"does-not-exist.obj", "cannot open"});
}

TEST(Malformed, DirectoryInsteadOfFile) {
  const std::string dir = test::temp_dir() + "/folder.ply";
  std::filesystem::create_directories(dir);
  expect_input_error([&] { read_mesh(dir); }, {"folder.ply", "directory"});
}

TEST(Malformed, EmptyFileInEveryFormat) {
  const std::string dir = test::temp_dir();
  for (const char* name : {"e.obj", "e.off", "e.ply", "e.stl"}) {
    const std::string path = write_bytes(dir, name, "");
    expect_input_error([&] { read_mesh(path); }, {name, "empty"});
  }
}

TEST(Malformed, UnknownExtension) {
  const std::string path = write_bytes(test::temp_dir(), "m.xyz", kTriangleOff);
  expect_input_error([&] { read_mesh(path); }, {"m.xyz", "extension"});
}

TEST(Malformed, WrongMagic) {
  const std::string dir = test::temp_dir();
  expect_input_error([&] { read_mesh(write_bytes(dir, "m.ply", "PLX\nformat ascii 1.0\n")); },
                     {"m.ply", "line 1", "expected 'ply'"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "m.off", "PLY\n3 1 0\n")); },
                     {"m.off", "line 1", "OFF"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "m.stl", "hello, not a mesh")); },
                     {"m.stl", "header", "expected"});
}

std::string ascii_ply(const std::string& body) {
  return "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n" +
         body;
}

TEST(Malformed, TruncatedAsciiPly) {
  const std::string path = write_bytes(test::temp_dir(), "t.ply", ascii_ply("0 0 0\n1 0 0\n0 1"));
  expect_input_error([&] { read_mesh(path); },
                     {"t.ply", "line 12", "vertex 2", "end of file", "'z'"});
  const std::string faces =
      write_bytes(test::temp_dir(), "f.ply", ascii_ply("0 0 0\n1 0 0\n0 1 0\n3 0 1\n"));
  expect_input_error([&] { read_mesh(faces); }, {"f.ply", "face 0", "end of file"});
}

TEST(Malformed, TruncatedBinaryPly) {
  LSMAP_REQUIRE_CORPUS();
  // Write a real binary file, then cut it in the middle of the face list.
  const Mesh m = read_mesh(test::shared_data("paper/horse.ply"));
  const std::string dir = test::temp_dir();
  WriteOptions options;
  options.binary = true;
  write_mesh(dir + "/full.ply", m, options);
  std::string bytes;
  {
    std::ifstream in(dir + "/full.ply", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // Header, then 48485 vertices of 6 doubles (x y z nx ny nz); each face is 13 bytes.
  // Cut inside face 1000.
  const std::size_t header = bytes.find("end_header\n") + 11;
  const std::size_t cut = header + 48485 * 48 + 1000 * 13 + 5;
  const std::string path = write_bytes(dir, "cut.ply", bytes.substr(0, cut));
  expect_input_error([&] { read_mesh(path); }, {"cut.ply", "face 1000", "end of file"});
  // Cut inside the vertices: caught by the size guard or the reader, naming the element.
  const std::string early = write_bytes(dir, "early.ply", bytes.substr(0, header + 48 * 10 + 3));
  expect_input_error([&] { read_mesh(early); }, {"early.ply", "vertex 10", "'x'", "end of file"});
}

TEST(Malformed, HugeCountsDoNotAllocate) {
  const std::string dir = test::temp_dir();
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n0000";
  expect_input_error([&] { read_mesh(write_bytes(dir, "h.ply", ply)); },
                     {"h.ply", "vertex 0", "end of file", "2000000000"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "h.off", "OFF\n1000000000 1 0\n0 0 0\n")); },
                     {"h.off", "vertex 1", "end of file", "1000000000"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "n.off", "OFF\n-3 1 0\n0 0 0\n")); },
                     {"n.off", "line 2", "non-negative"});
  const std::string neg =
      "ply\nformat ascii 1.0\nelement vertex -1\nproperty float x\nend_header\n";
  expect_input_error([&] { read_mesh(write_bytes(dir, "n.ply", neg)); }, {"n.ply", "line 3"});
  // A list length far beyond the file.
  std::string list =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\n"
      "end_header\n";
  list += std::string(36, '\0');
  list += std::string("\xff\xff\xff\x7f", 4);
  list += std::string(12, '\0');
  expect_input_error([&] { read_mesh(write_bytes(dir, "l.ply", list)); },
                     {"l.ply", "face 0", "list 'vertex_indices'"});
}

TEST(Malformed, TruncatedBinaryStl) {
  std::string s(80, ' ');
  const std::uint32_t count = 10;
  s.append(reinterpret_cast<const char*>(&count), 4);  // little-endian host
  s.append(50 * 4 + 20, '\0');                         // 4 whole triangles and part of one
  const std::string path = write_bytes(test::temp_dir(), "cut.stl", s);
  expect_input_error([&] { read_mesh(path); }, {"cut.stl", "triangle 4", "end of file"});
}

TEST(Malformed, NanCoordinates) {
  const std::string dir = test::temp_dir();
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "n.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")); },
      {"n.obj", "line 2", "not finite"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "n.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n")); },
      {"n.off", "line 4", "vertex 1", "not finite"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "n.ply", ascii_ply("0 0 0\n1 0 0\n0 NaN 0\n3 0 1 2\n"))); },
      {"n.ply", "line 12", "vertex 2", "not finite"});
  // Binary PLY with a NaN float.
  std::string b =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  const float v[3] = {0.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f};
  b.append(reinterpret_cast<const char*>(v), sizeof v);
  expect_input_error([&] { read_mesh(write_bytes(dir, "b.ply", b)); },
                     {"b.ply", "vertex 0", "not finite"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "x.obj", "v 0 zero 0\n")); },
                     {"x.obj", "line 1", "not a number"});
}

TEST(Malformed, FaceIndexOutOfRangeOrNegative) {
  const std::string dir = test::temp_dir();
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_input_error([&] { read_mesh(write_bytes(dir, "r.obj", v3 + "f 1 2 3\nf 1 2 4\n")); },
                     {"r.obj", "line 5", "face 1", "index 4", "out of range"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "z.obj", v3 + "f 0 1 2\n")); },
                     {"z.obj", "line 4", "index 0"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "m.obj", v3 + "f -4 1 2\n")); },
                     {"m.obj", "line 4", "-4"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "t.obj", v3 + "vt 0 0\nf 1/1 2/2 3/1\n")); },
                     {"t.obj", "line 5", "texture coordinate index 2"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")); },
      {"r.off", "line 6", "face 0", "index 3", "out of range"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "n.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n")); },
      {"n.off", "line 6", "face 0", "index -1"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "r.ply", ascii_ply("0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"))); },
      {"r.ply", "line 13", "face 0", "index 7"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "n.ply", ascii_ply("0 0 0\n1 0 0\n0 1 0\n3 0 -2 1\n"))); },
      {"n.ply", "face 0", "index -2"});
}

TEST(Malformed, OtherSyntaxErrors) {
  const std::string dir = test::temp_dir();
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "a.ply",
                              "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"));
      },
      {"a.ply", "end_header"});
  expect_input_error(
      [&] {
        read_mesh(
            write_bytes(dir, "b.ply",
                        "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"));
      },
      {"b.ply", "line 4"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n")); },
                     {"c.off", "vertex 2", "end of file"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "d.off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n")); },
      {"d.off", "line 3", "vertex 0"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "e.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n")); },
      {"e.off", "line 6", "face 0", "expected 4"});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(
            dir, "f.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n"));
      },
      {"f.stl", "facet 0", "expected a finite number"});
  expect_input_error([&] { read_mesh(write_bytes(dir, "g.obj", "# only a comment\n")); },
                     {"g.obj", "no vertices"});
}

/// Random garbage and random corruption of valid files: never a crash or a hang,
/// only a successful read or an InputError.
TEST(Malformed, FuzzedInputsNeverCrash) {
  const std::string dir = test::temp_dir();
  std::mt19937 rng(7);
  const std::string seeds[] = {
      kTriangleOff, ascii_ply("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n",
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid s\n"};
  const char* names[] = {"z.off", "z.ply", "z.obj", "z.stl"};
  int ok = 0, rejected = 0;
  for (int round = 0; round < 400; ++round) {
    const int k = round % 4;
    std::string bytes = seeds[k];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % bytes.size();
      switch (rng() % 3) {
        case 0:
          bytes[at] = static_cast<char>(rng() % 256);
          break;
        case 1:
          bytes.erase(at, 1 + rng() % 8);
          break;
        default:
          bytes.insert(at, 1, "0123456789-. \n/e"[rng() % 16]);
          break;
      }
      if (bytes.empty()) bytes = "x";
    }
    const std::string path = write_bytes(dir, names[k], bytes);
    try {
      read_mesh(path);
      ++ok;
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(ok + rejected, 400);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace lsmap
