// Hostile input (issue 15, docs/robustness.md rows 37, 39-42): files that would
// hang, non-finite attributes, byte order marks, NUL bytes in numbers, records
// beyond the header's counts, and outputs that would replace an input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io_test_util.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/input_file.h"
#include "lsmap/io/mesh_io.h"
#include "test_data.h"

namespace lsmap {
namespace {

using test::expect_input_error;
using test::write_bytes;

const std::string kBom = "\xEF\xBB\xBF";

TEST(HostileInput, NonRegularFilesAreRefusedBeforeOpening) {
  const std::string dir = test::temp_dir();
  const std::string fifo = dir + "/pipe.off";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // open() of a FIFO without a writer would block this test forever.
  expect_input_error([&] { read_mesh(fifo); },
                     {"pipe.off", "is a FIFO (named pipe), not a regular file", "a mesh file"});
  const std::string zero = dir + "/zero.obj";
  std::filesystem::create_symlink("/dev/zero", zero);
  expect_input_error([&] { read_mesh(zero); }, {"zero.obj", "is a character device"});
  expect_input_error([&] { require_regular_file("/dev/null", "a landmark file"); },
                     {"/dev/null", "character device", "expected a landmark file"});
  const std::string ok = write_bytes(dir, "ok.txt", "12345");
  EXPECT_EQ(require_regular_file(ok, "a text"), 5u);
}

TEST(HostileInput, NonFiniteAttributesAreRejectedNamingTheElement) {
  const std::string dir = test::temp_dir();
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_input_error(
      [&] {
        read_mesh(
            write_bytes(dir, "c.obj", "v 0 0 0 1 nan 0\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n"));
      },
      {"c.obj", "line 1", "vertex colour", "'nan' is not finite"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "n.obj", tri + "vn 0 inf 1\nf 1//1 2//1 3//1\n")); },
      {"n.obj", "line 4", "normal", "not finite"});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "t.obj", tri + "vt -inf 0\nf 1/1 2/1 3/1\n")); },
      {"t.obj", "line 4", "texture coordinate", "not finite"});
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "n.ply",
                              head + "property float nx\nproperty float ny\nproperty float nz\n" +
                                  faces + "0 0 0 0 0 1\n1 0 0 nan 0 1\n0 1 0 0 0 1\n3 0 1 2\n"));
      },
      {"n.ply", "vertex 1", "normal component 'nx' is not finite"});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "uv.ply",
                              head + "property float s\nproperty float t\n" + faces +
                                  "0 0 0 0 0\n1 0 0 1 inf\n0 1 0 0 1\n3 0 1 2\n"));
      },
      {"uv.ply", "vertex 1", "texture coordinate", "not finite"});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "c.off",
                              "COFF\n3 1 0\n0 0 0 1 1 nan\n1 0 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n"));
      },
      {"c.off", "vertex 0", "colour", "not finite"});
}

TEST(HostileInput, ByteOrderMarkIsSkippedInTextFormats) {
  const std::string dir = test::temp_dir();
  // Before: the OBJ reader took "\xEF\xBB\xBFv" for an unknown keyword and
  // dropped the first vertex, shifting every face.
  const Mesh obj =
      read_mesh(write_bytes(dir, "b.obj", kBom + "v 5 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  ASSERT_EQ(obj.num_vertices(), 3);
  EXPECT_EQ(obj.vertices()(0, 0), 5.0);
  const Mesh off =
      read_mesh(write_bytes(dir, "b.off", kBom + "OFF\n3 1 0\n5 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(off.vertices()(0, 0), 5.0);
  const Mesh ply = read_mesh(write_bytes(
      dir, "b.ply",
      kBom + "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
             "end_header\n5 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(ply.vertices()(0, 0), 5.0);
  const Mesh stl = read_mesh(write_bytes(
      dir, "b.stl",
      kBom + "solid t\nfacet normal 0 0 1\nouter loop\nvertex 5 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
             "endloop\nendfacet\nendsolid t\n"));
  EXPECT_EQ(stl.num_faces(), 1);
  EXPECT_EQ(stl.vertices()(0, 0), 5.0);
}

TEST(HostileInput, NulInsideANumberIsAnError) {
  const std::string dir = test::temp_dir();
  // Before: '\0' split tokens, so "1.5\0" "7" read as the number 1.5 (and a 7 that OBJ ignores).
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "z.obj",
                              std::string("v 0 0 1.5") + '\0' + "7\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
      },
      {"z.obj", "line 1", "a NUL byte", "expected OBJ text"});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(
            dir, "z.off", std::string("OFF\n3 1 0\n0 0 1") + '\0' + "2\n1 0 0\n0 1 0\n3 0 1 2\n"));
      },
      {"z.off", "line 3", "a NUL byte"});
  // Ascii PLY: the token with the NUL is not a number.
  expect_input_error(
      [&] {
        read_mesh(write_bytes(
            dir, "z.ply",
            std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                        "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                        "vertex_indices\nend_header\n0 0 1") +
                '\0' + "2\n1 0 0\n0 1 0\n3 0 1 2\n"));
      },
      {"z.ply", "line 10", "vertex 0", "is not a number"});
}

TEST(HostileInput, RecordsBeyondTheDeclaredCountsAreAnError) {
  const std::string dir = test::temp_dir();
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "x.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"));
      },
      {"x.off", "line 7", "data after the 3 vertices and 1 faces the header declares"});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(
            dir, "x.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n3 0 2 1\n"));
      },
      {"x.ply", "line 15", "data after the last element (the header declares 3 vertex, 1 face)"});
  // Trailing blank lines and comments are fine.
  EXPECT_EQ(
      read_mesh(write_bytes(dir, "ok.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n# end\n"))
          .num_faces(),
      1);
}

TEST(HostileInput, AnOutputThatIsAnInputIsRefused) {
  set_input_tracking(true);  // what the lsmap command does
  struct Off {
    ~Off() { set_input_tracking(false); }
  } off;
  const std::string dir = test::temp_dir();
  const std::string in = write_bytes(dir, "in.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::string before = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const Mesh m = read_mesh(in);
  ASSERT_EQ(::link(in.c_str(), (dir + "/hard.off").c_str()), 0);
  std::filesystem::create_symlink(in, dir + "/soft.off");
  for (const std::string& out : {in, dir + "/./in.off", dir + "/hard.off", dir + "/soft.off"}) {
    try {
      write_mesh(out, m);
      ADD_FAILURE() << out << ": expected UsageError";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("is also an input of this run"), std::string::npos)
          << e.what();
    }
  }
  std::ifstream f(in, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), {}), before);
  write_mesh(dir + "/out.off", m);  // another path is fine
  EXPECT_TRUE(std::filesystem::exists(dir + "/out.off"));
}

// Issue 15, class 6: messages about an output name where it will appear, not the
// staging folder it is written in first.
TEST(HostileInput, MessagesNameTheDestinationNotTheStagingFolder) {
  EXPECT_EQ(shown_output_path("out/.lsmap-staging-123-abcdef/m1_as_m2.obj"), "out/m1_as_m2.obj");
  EXPECT_EQ(shown_output_path("/a/b/.lsmap-staging-9-x/r.json"), "/a/b/r.json");
  EXPECT_EQ(shown_output_path(".lsmap-staging-9-x/r.json"), "r.json");
  EXPECT_EQ(shown_output_path("out/m.obj"), "out/m.obj");
  const std::string dir = test::temp_dir();
  const std::string staging = dir + "/.lsmap-staging-1-abc";
  std::filesystem::create_directories(staging);
  try {
    write_mesh(staging + "/m.xyz", Mesh());
    ADD_FAILURE() << "expected UsageError";
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("staging"), std::string::npos) << m;
    EXPECT_NE(m.find(dir + "/m.xyz"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace lsmap

namespace lsmap {

// Issue 15: a number beyond the double range (1e400, 309+ integer digits) says
// so, naming file, line and element, in every text format; one below the
// smallest subnormal reads as zero, and subnormals are kept.
TEST(HostileInput, NumbersBeyondDoubleSayTheyAreOutOfRange) {
  using test::expect_input_error;
  using test::write_bytes;
  const std::string dir = test::temp_dir();
  const std::string digits(320, '9');
  const char* range = "is beyond the range of double (largest magnitude about 1.8e308)";
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "b.off", "OFF\n3 1 0\n0 0 0\n1e400 0 0\n0 1 0\n3 0 1 2\n"));
      },
      {"b.off", "line 4", "vertex 1", "'1e400' ", range});
  expect_input_error(
      [&] {
        read_mesh(
            write_bytes(dir, "d.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -" + digits + " 0\n3 0 1 2\n"));
      },
      {"d.off", "line 5", "vertex 2", "(321 characters)", range});
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "b.obj", "v 0 0 0\nv 1 +1e400 0\nv 0 1 0\nf 1 2 3\n")); },
      {"b.obj", "line 2", "vertex coordinate", "'+1e400'", range});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "t.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt " + digits + ".5 0\nf 1/1 2/1 3/1\n"));
      },
      {"t.obj", "line 4", "texture coordinate", range});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(
            dir, "b.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
            "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 " +
                digits + " 0\n3 0 1 2\n"));
      },
      {"b.ply", "line 12", "vertex 2", "(320 characters)", range});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "b.stl",
                              "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e400 "
                              "0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n"));
      },
      {"b.stl", "line 5", "facet 0", "vertex x", range});
  // Underflow rounds to (signed) zero; subnormals and the largest double are kept.
  const Mesh m = read_mesh(write_bytes(
      dir, "u.off",
      "OFF\n3 1 0\n1e-400 -1e-400 0\n1e-310 0 0\n1.7976931348623157e308 1 0\n3 0 1 2\n"));
  EXPECT_EQ(m.vertices()(0, 0), 0.0);
  EXPECT_TRUE(std::signbit(m.vertices()(0, 1)));
  EXPECT_EQ(m.vertices()(1, 0), 1e-310);
  EXPECT_EQ(m.vertices()(2, 0), 1.7976931348623157e308);
  // Still "not a number" for text that is none.
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "x.off", "OFF\n3 1 0\n0 0 0\n1e4x 0 0\n0 1 0\n3 0 1 2\n"));
      },
      {"x.off", "line 4", "'1e4x' is not a number"});
}

}  // namespace lsmap
