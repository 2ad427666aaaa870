// Every writer reads back bit-identical doubles and identical faces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "test_data.h"

namespace lsmap {
namespace {

/// Bitwise equality (so that -0.0 and 0.0 differ and the last ulp counts).
template <class A, class B>
void expect_bits_equal(const A& a, const B& b, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double x = a(i, j), y = b(i, j);
      ASSERT_EQ(std::memcmp(&x, &y, sizeof x), 0)
          << what << " (" << i << "," << j << "): " << x << " vs " << y;
    }
  }
}

/// A random mesh: awkward doubles (tiny, huge, -0.0, many digits), a grid of triangles.
Mesh random_mesh(bool colors, bool normals, bool uvs, bool corner_uvs, int channels = 3) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const int n = 200;
  Points v(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a)
      v(i, a) = d(rng) * std::pow(10.0, static_cast<int>(rng() % 40) - 20);
  }
  v(0, 0) = -0.0;
  v(1, 1) = std::numeric_limits<double>::denorm_min();
  v(2, 2) = std::numeric_limits<double>::max();
  v(3, 0) = 0.1;
  v(4, 1) = 1.0 / 3.0;
  Triangles f(n - 2, 3);
  for (int i = 0; i + 2 < n; ++i) f.row(i) << i, (i % 2 ? i + 2 : i + 1), (i % 2 ? i + 1 : i + 2);
  VertexAttributes attr;
  if (colors) {
    attr.colors.resize(n, channels);
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < channels; ++a)
        attr.colors(i, a) = static_cast<double>(rng() % 256) / 255.0;
    }
    attr.colors(5, 0) = 1.0;
    attr.colors(6, 1) = 0.0;
  }
  if (normals) {
    attr.normals.resize(n, 3);
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) attr.normals(i, a) = d(rng);
    }
  }
  if (uvs) {
    attr.uvs.resize(n, 2);
    for (int i = 0; i < n; ++i) attr.uvs.row(i) << d(rng), d(rng);
  }
  CornerUVs cuv;
  if (corner_uvs) {
    cuv.uv.resize(3 * (n - 2), 2);
    cuv.faces.resize(n - 2, 3);
    for (int t = 0; t < n - 2; ++t) {
      for (int c = 0; c < 3; ++c) {
        cuv.uv.row(3 * t + c) << d(rng), d(rng);
        cuv.faces(t, c) = 3 * t + c;
      }
    }
  }
  return Mesh(v, f, attr, cuv, "random");
}

struct Case {
  const char* name;
  const char* ext;
  bool binary;
  bool colors, normals, uvs, corner_uvs;
};

class RoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(RoundTrip, BitIdenticalDoublesAndFaces) {
  const Case& c = GetParam();
  const Mesh m = random_mesh(c.colors, c.normals, c.uvs, c.corner_uvs);
  const std::string path = test::temp_dir() + "/mesh." + c.ext;
  WriteOptions options;
  options.binary = c.binary;
  options.ply_color = WriteOptions::PlyColor::float64;
  write_mesh(path, m, options);
  MeshReadInfo info;
  const Mesh r = read_mesh(path, &info);
  expect_bits_equal(m.vertices(), r.vertices(), "positions");
  EXPECT_EQ(m.faces(), r.faces());
  EXPECT_EQ(info.fan_triangulated_polygons, 0);
  if (c.colors)
    expect_bits_equal(m.attributes().colors, r.attributes().colors, "colors");
  else
    EXPECT_EQ(r.attributes().colors.size(), 0);
  if (c.normals)
    expect_bits_equal(m.attributes().normals, r.attributes().normals, "normals");
  else
    EXPECT_EQ(r.attributes().normals.size(), 0);
  if (std::string(c.ext) == "obj") {
    // OBJ stores UVs per corner only: compare the UV seen at every corner.
    if (c.uvs || c.corner_uvs) {
      ASSERT_FALSE(r.corner_uvs().empty());
      for (Index f = 0; f < m.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
          const auto expected = c.corner_uvs ? m.corner_uvs().uv.row(m.corner_uvs().faces(f, k))
                                             : m.attributes().uvs.row(m.faces()(f, k));
          const auto got = r.corner_uvs().uv.row(r.corner_uvs().faces(f, k));
          ASSERT_EQ(expected, got) << "face " << f << " corner " << k;
        }
      }
    }
  } else {
    if (c.uvs) expect_bits_equal(m.attributes().uvs, r.attributes().uvs, "uvs");
    if (c.corner_uvs && std::string(c.ext) == "ply") {
      ASSERT_FALSE(r.corner_uvs().empty());
      for (Index f = 0; f < m.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(m.corner_uvs().uv.row(m.corner_uvs().faces(f, k)),
                    r.corner_uvs().uv.row(r.corner_uvs().faces(f, k)));
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Writers, RoundTrip,
    ::testing::Values(Case{"obj_plain", "obj", false, false, false, false, false},
                      Case{"obj_colors", "obj", false, true, false, false, false},
                      Case{"obj_all", "obj", false, true, true, false, true},
                      Case{"obj_vertex_uvs", "obj", false, false, true, true, false},
                      Case{"off_plain", "off", false, false, false, false, false},
                      Case{"off_colors", "off", false, true, false, false, false},
                      Case{"off_all", "off", false, true, true, true, false},
                      Case{"ply_ascii", "ply", false, false, false, false, false},
                      Case{"ply_ascii_colors", "ply", false, true, true, true, true},
                      Case{"ply_binary", "ply", true, false, false, false, false},
                      Case{"ply_binary_colors", "ply", true, true, true, true, true}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(RoundTrip, PlyUcharAndFloatColors) {
  const Mesh m = random_mesh(true, false, false, false, 4);
  for (const bool binary : {false, true}) {
    for (const auto type : {WriteOptions::PlyColor::uchar8, WriteOptions::PlyColor::float32}) {
      const std::string path = test::temp_dir() + "/c.PLY";
      WriteOptions options;
      options.binary = binary;
      options.ply_color = type;
      write_mesh(path, m, options);
      const Mesh r = read_mesh(path);
      expect_bits_equal(m.vertices(), r.vertices(), "positions");
      ASSERT_EQ(r.attributes().colors.cols(), 4);
      for (Index i = 0; i < m.num_vertices(); ++i) {
        for (int a = 0; a < 4; ++a) {
          if (type == WriteOptions::PlyColor::uchar8) {
            ASSERT_EQ(r.attributes().colors(i, a), m.attributes().colors(i, a));  // k/255 exactly
          } else {  // binary: the float itself; ascii: its shortest decimal
            ASSERT_EQ(static_cast<float>(r.attributes().colors(i, a)),
                      static_cast<float>(m.attributes().colors(i, a)));
          }
        }
      }
    }
  }
}

TEST(RoundTrip, RealMeshThroughEveryWriter) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh horse = read_mesh(test::shared_data("paper/horse.ply"));
  const std::string dir = test::temp_dir();
  for (const char* name : {"h.obj", "h.off", "h.ply"}) {
    for (const bool binary : {false, true}) {
      WriteOptions options;
      options.binary = binary;
      write_mesh(dir + "/" + name, horse, options);
      const Mesh r = read_mesh(dir + "/" + name);
      expect_bits_equal(horse.vertices(), r.vertices(), name);
      expect_bits_equal(horse.attributes().normals, r.attributes().normals, name);
      EXPECT_EQ(horse.faces(), r.faces()) << name;
    }
  }
}

TEST(RoundTrip, UnsupportedWriteExtensionIsUsageError) {
  const Mesh m = random_mesh(false, false, false, false);
  EXPECT_THROW(write_mesh(test::temp_dir() + "/m.stl", m), UsageError);
}

}  // namespace
}  // namespace lsmap

namespace lsmap {

// Issue 14: OBJ `mtllib` / `usemtl` are read (by triangle, after fan
// triangulation) and written back, so a textured model stays textured.
TEST(RoundTrip, ObjMaterialsAreReadAndWrittenBack) {
  const std::string dir = test::temp_dir();
  const std::string in = dir + "/mat.obj";
  {
    std::ofstream f(in);
    f << "mtllib a.mtl sub/b.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
         "usemtl red paint  \nf 1/1 2/2 3/3 4/4\n"  // a quad: triangles 0 and 1
         "usemtl mtl\nf 2/2 5/5 3/3\nusemtl unused\n";
  }
  MeshReadInfo info;
  const Mesh m = read_mesh(in, &info);
  ASSERT_EQ(m.num_faces(), 3);
  const ObjMaterials& mat = info.obj_materials;
  EXPECT_EQ(mat.libraries, (std::vector<std::string>{"a.mtl", "sub/b.mtl"}));
  ASSERT_EQ(mat.uses.size(), 3u);
  EXPECT_EQ(mat.uses[0], (std::pair<Index, std::string>{0, "red paint"}));
  EXPECT_EQ(mat.uses[1], (std::pair<Index, std::string>{2, "mtl"}));  // after the quad's 2
  EXPECT_EQ(mat.uses[2], (std::pair<Index, std::string>{3, "unused"}));

  WriteOptions o;
  o.obj_materials = mat;
  const std::string out = dir + "/mat_out.obj";
  write_mesh(out, m, o);
  MeshReadInfo back;
  const Mesh m2 = read_mesh(out, &back);
  EXPECT_EQ(back.obj_materials.libraries, mat.libraries);
  EXPECT_EQ(back.obj_materials.uses, mat.uses);
  EXPECT_EQ(m2.faces(), m.faces());
  EXPECT_EQ(m2.corner_uvs().uv, m.corner_uvs().uv);  // vt kept with the connectivity
  // Other formats report none, and a plain write writes none.
  write_mesh(dir + "/plain.obj", m);
  MeshReadInfo plain;
  read_mesh(dir + "/plain.obj", &plain);
  EXPECT_TRUE(plain.obj_materials.empty());
}

}  // namespace lsmap
