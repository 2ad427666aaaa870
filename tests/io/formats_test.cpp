// Format details: PLY endianness and unknown content, polygons, STL welding, OFF variants.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "io_test_util.h"
#include "lsmap/io/mesh_io.h"
#include "test_data.h"

namespace lsmap {
namespace {

using test::expect_input_error;
using test::write_bytes;

/// Appends the big-endian bytes of `value`, built byte by byte.
template <class T>
void put_be(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out += static_cast<char>(first == 1 ? bytes[sizeof(T) - 1 - i] : bytes[i]);
  }
}

template <class T>
void put_le(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) out += static_cast<char>(bytes[i]);
}

/// A big-endian PLY quad (two triangles) with every scalar type, an unknown scalar,
/// an unknown list property on vertices and faces, and an unknown element.
std::string big_endian_ply() {
  std::string s =
      "ply\nformat binary_big_endian 1.0\ncomment test\n"
      "element vertex 4\n"
      "property double x\nproperty float y\nproperty int16 z\n"
      "property list uchar int neighbours\n"
      "property uint8 red\nproperty uchar green\nproperty uchar blue\n"
      "property uint quality\nproperty float u\nproperty float v\n"
      "element face 1\n"
      "property uchar flags\nproperty list uint8 uint32 vertex_indices\n"
      "property list ushort double weights\n"
      "element material 2\nproperty char a\nproperty list int short b\n"
      "end_header\n";
  const double xs[4] = {0.1, 1.25, 1e-300, -7.0};
  for (int i = 0; i < 4; ++i) {
    put_be<double>(s, xs[i]);
    put_be<float>(s, static_cast<float>(i) * 0.5f);
    put_be<std::int16_t>(s, static_cast<std::int16_t>(-i));
    put_be<std::uint8_t>(s, 2);
    put_be<std::int32_t>(s, i);
    put_be<std::int32_t>(s, 100000 + i);
    put_be<std::uint8_t>(s, static_cast<std::uint8_t>(i * 85));
    put_be<std::uint8_t>(s, 0);
    put_be<std::uint8_t>(s, 255);
    put_be<std::uint32_t>(s, 4000000000U);
    put_be<float>(s, 0.25f * static_cast<float>(i));
    put_be<float>(s, 1.0f);
  }
  put_be<std::uint8_t>(s, 7);
  put_be<std::uint8_t>(s, 4);
  for (std::uint32_t i : {0U, 1U, 2U, 3U}) put_be<std::uint32_t>(s, i);
  put_be<std::uint16_t>(s, 3);
  for (int i = 0; i < 3; ++i) put_be<double>(s, 0.5);
  for (int m = 0; m < 2; ++m) {
    put_be<std::int8_t>(s, -1);
    put_be<std::int32_t>(s, 2);
    put_be<std::int16_t>(s, 9);
    put_be<std::int16_t>(s, 9);
  }
  return s;
}

TEST(Ply, BigEndianWithUnknownPropertiesListsAndElements) {
  const std::string path = write_bytes(test::temp_dir(), "be.ply", big_endian_ply());
  MeshReadInfo info;
  const Mesh m = read_mesh(path, &info);
  EXPECT_EQ(info.format, "ply-binary-be");
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.vertices()(0, 0), 0.1);
  EXPECT_EQ(m.vertices()(2, 0), 1e-300);
  EXPECT_EQ(m.vertices()(3, 1), 1.5);
  EXPECT_EQ(m.vertices()(3, 2), -3.0);
  ASSERT_EQ(m.num_faces(), 2);  // the quad, fan-triangulated from vertex 0
  EXPECT_EQ(m.faces().row(0), (Eigen::Matrix<Index, 1, 3>(0, 1, 2)));
  EXPECT_EQ(m.faces().row(1), (Eigen::Matrix<Index, 1, 3>(0, 2, 3)));
  EXPECT_EQ(info.fan_triangulated_polygons, 1);
  EXPECT_EQ(info.file_faces, 1);
  ASSERT_EQ(m.attributes().colors.rows(), 4);
  EXPECT_DOUBLE_EQ(m.attributes().colors(1, 0), 85.0 / 255.0);
  EXPECT_EQ(m.attributes().colors(1, 2), 1.0);
  ASSERT_EQ(m.attributes().uvs.rows(), 4);
  EXPECT_EQ(m.attributes().uvs(2, 0), 0.5);
  bool noted_material = false, noted_quality = false;
  for (const std::string& n : info.notes) {
    noted_material |= n.find("element 'material'") != std::string::npos;
    noted_quality |= n.find("'quality'") != std::string::npos;
  }
  EXPECT_TRUE(noted_material);
  EXPECT_TRUE(noted_quality);
}

TEST(Ply, AsciiAliasesAndVertexIndexName) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float32 x\r\nproperty float32 y\r\n"
      "property float32 z\r\nproperty float r\r\nproperty float g\r\nproperty float b\r\n"
      "property float s\r\nproperty float t\r\nelement face 1\r\n"
      "property list int32 int32 vertex_index\r\nend_header\r\n"
      "0 0 0 1 0.5 0 0.1 0.2\r\n1 0 0 0 1 0 0.3 0.4\r\n0 1 0 0 0 1 0.5 0.6\r\n3 2 1 0\r\n";
  const Mesh m = read_mesh(write_bytes(test::temp_dir(), "a.Ply", text));
  ASSERT_EQ(m.num_faces(), 1);
  EXPECT_EQ(m.faces().row(0), (Eigen::Matrix<Index, 1, 3>(2, 1, 0)));
  EXPECT_EQ(m.attributes().colors(0, 1), 0.5);
  EXPECT_EQ(m.attributes().uvs(1, 1), 0.4);  // ascii keeps the text's precision
}

TEST(Ply, TextureUVNames) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nproperty double texture_u\nproperty double texture_v\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0.25 0.75\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n";
  const Mesh m = read_mesh(write_bytes(test::temp_dir(), "t.ply", text));
  ASSERT_EQ(m.attributes().uvs.rows(), 3);
  EXPECT_EQ(m.attributes().uvs(0, 1), 0.75);
}

TEST(Polygons, QuadsAndPentagonsFanTriangulatedInEveryFormat) {
  const std::string dir = test::temp_dir();
  const Triangles expected =
      (Triangles(5, 3) << 0, 1, 2, 0, 2, 3, 4, 0, 3, 4, 3, 5, 4, 5, 1).finished();
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nv 2 2 2\nf 1 2 3 4\nf -2 1 4 -1 2\n";
  const std::string off =
      "OFF\n6 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n2 2 2\n"
      "4 0 1 2 3\n5 4 0 3 5 1\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n2 2 2\n4 0 1 2 3\n5 4 0 3 5 1\n";
  for (const auto& [name, text] :
       {std::pair<const char*, std::string>{"p.obj", obj}, {"p.off", off}, {"p.ply", ply}}) {
    MeshReadInfo info;
    const Mesh m = read_mesh(write_bytes(dir, name, text), &info);
    EXPECT_EQ(m.faces(), expected) << name;
    EXPECT_EQ(info.fan_triangulated_polygons, 2) << name;
    EXPECT_EQ(info.file_faces, 2) << name;
  }
}

TEST(Polygons, TwoVertexFacesRejected) {
  const std::string dir = test::temp_dir();
  expect_input_error(
      [&] { read_mesh(write_bytes(dir, "f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n")); },
      {"f.obj", "line 5", "face 1", "expected at least 3"});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "f.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n"));
      },
      {"f.off", "line 7", "face 1", "expected at least 3"});
  expect_input_error(
      [&] {
        read_mesh(write_bytes(dir, "f.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 2\n"
                              "property list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n"));
      },
      {"f.ply", "face 1", "expected at least 3"});
}

std::string ascii_stl() {
  return "solid cube corner\n"
         "  facet normal 0 0 -1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
         "      vertex 0 1 0\n    endloop\n  endfacet\n"
         "  facet normal 0 -1 0\n    outer loop\n      vertex 0 0 0\n      vertex 0 0 1\n"
         "      vertex 1 0 0\n    endloop\n  endfacet\n"
         "  facet normal -1 0 0\n    outer loop\n      vertex -0 0 0\n      vertex 0 1 0\n"
         "      vertex 0 0 1.5e0\n    endloop\n  endfacet\n"
         "endsolid cube corner\n";
}

std::string binary_stl(bool solid_header) {
  std::string s(80, ' ');
  if (solid_header) s.replace(0, 11, "solid hello");
  put_le<std::uint32_t>(s, 3);
  const float tris[3][9] = {
      {0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 1, 1, 0, 0}, {0, 0, 0, 0, 1, 0, 0, 0, 1.5f}};
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) put_le<float>(s, 0.0f);  // normal
    for (const float x : t) put_le<float>(s, x);
    put_le<std::uint16_t>(s, 0);
  }
  return s;
}

void expect_welded_corner(const Mesh& m, const MeshReadInfo& info) {
  ASSERT_EQ(m.num_vertices(), 5);  // 9 corners, 4 repeats
  EXPECT_EQ(info.welded_vertices, 4);
  const Triangles expected = (Triangles(3, 3) << 0, 1, 2, 0, 3, 1, 0, 2, 4).finished();
  EXPECT_EQ(m.faces(), expected);
  EXPECT_EQ(m.vertices().row(4), (Eigen::RowVector3d(0, 0, 1.5)));
}

TEST(Stl, AsciiWeldsInFirstOccurrenceOrder) {
  MeshReadInfo info;
  const Mesh m = read_mesh(write_bytes(test::temp_dir(), "a.STL", ascii_stl()), &info);
  EXPECT_EQ(info.format, "stl-ascii");
  expect_welded_corner(m, info);
}

TEST(Stl, BinaryDetectedByContentEvenWithSolidHeader) {
  for (const bool solid : {false, true}) {
    MeshReadInfo info;
    const Mesh m = read_mesh(write_bytes(test::temp_dir(), "b.stl", binary_stl(solid)), &info);
    EXPECT_EQ(info.format, "stl-binary") << solid;
    expect_welded_corner(m, info);
  }
}

TEST(Off, HeaderVariants) {
  const std::string dir = test::temp_dir();
  // Counts on the header line, comments, CRLF, integer colours (0-255) with alpha.
  const Mesh a = read_mesh(write_bytes(
      dir, "a.off",
      "COFF 3 1 0 # counts here\r\n# comment\r\n0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\r\n"
      "0 1 0 0 0 51 255\r\n3 0 1 2\r\n"));
  ASSERT_EQ(a.attributes().colors.cols(), 4);
  EXPECT_EQ(a.attributes().colors(2, 2), 0.2);
  // NOFF: normals after positions.
  const Mesh b = read_mesh(
      write_bytes(dir, "b.off", "NOFF\n3 1\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 -1\n3 0 1 2\n"));
  ASSERT_EQ(b.attributes().normals.rows(), 3);
  EXPECT_EQ(b.attributes().normals(2, 2), -1.0);
  // STCNOFF: positions, normals, colours (floats), texture coordinates.
  const Mesh c = read_mesh(
      write_bytes(dir, "c.off",
                  "STCNOFF\n3 1 3\n0 0 0 0 0 1 1 0.5 0 0.1 0.2\n1 0 0 0 0 1 1 0 0 0.3 0.4\n"
                  "0 1 0 0 0 1 1 0 0 0.5 0.6\n3 0 1 2\n"));
  EXPECT_EQ(c.attributes().colors(0, 1), 0.5);
  EXPECT_EQ(c.attributes().uvs(2, 1), 0.6);
}

TEST(Obj, VertexColoursAndRelativeIndices) {
  MeshReadInfo info;
  const Mesh m = read_mesh(write_bytes(test::temp_dir(), "c.obj",
                                       "# comment\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\n"
                                       "v 0 1 0 0 0 0.5\ng group\ns off\nf -3 -2 -1\n"),
                           &info);
  ASSERT_EQ(m.attributes().colors.rows(), 3);
  EXPECT_EQ(m.attributes().colors(2, 2), 0.5);
  EXPECT_EQ(m.faces().row(0), (Eigen::Matrix<Index, 1, 3>(0, 1, 2)));
}

}  // namespace
}  // namespace lsmap
