// The map output folder (tools/map_folder.h) and the text tables
// (tools/text_table.h): what MapFolderWriter writes, MapFolder reads back
// exactly, and every malformed file is a MapFolderError naming it.
#include "map_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "generated_meshes.h"
#include "lsmap/io/mesh_io.h"
#include "output_stage.h"
#include "text_table.h"

namespace lsmap::cli {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "lsmap-map-folder-XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  ~TempDir() { fs::remove_all(path); }
};

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

template <class F>
std::string folder_error(F&& f) {
  try {
    f();
  } catch (const MapFolderError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected MapFolderError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected MapFolderError, nothing thrown";
  return {};
}

// A small map between two tori: M1' is M1 moved, the correspondences are a
// vertex pair and a face-point pair, every vertex of M1 maps to a face point of M2.
struct Written {
  TempDir tmp;
  Mesh m1 = test::torus(8, 6);
  Mesh m2 = test::torus(8, 6, 1.0, 0.25);
  std::string dir = (tmp.path / "map").string();
  Landmarks pairs;
  std::vector<MeshPoint> m1_to_m2;
  Written() {
    write_mesh((tmp.path / "m1.off").string(), m1);
    write_mesh((tmp.path / "m2.off").string(), m2);
    pairs.push_back({"", MeshPoint::at_vertex(3), MeshPoint::at_vertex(5)});
    pairs.push_back(
        {"tip", MeshPoint::on_face(m1, 7, Vec3(0.2, 0.3, 0.5)), MeshPoint::at_vertex(11)});
    for (Index v = 0; v < m1.num_vertices(); ++v) {
      const double a = 0.1 + 0.8 * static_cast<double>(v) / m1.num_vertices();
      m1_to_m2.push_back(MeshPoint::on_face(m2, (3 * v) % m2.num_faces(), Vec3(a, 1 - a, 0)));
    }
    OutputStage stage;
    MapFolderWriter w(stage, dir);
    Points moved = m1.vertices();
    moved.col(2).array() += 0.125;
    w.mapped_meshes(m1.with_vertices(moved), m2.with_vertices(m2.vertices()), "obj");
    w.correspondences(pairs);
    w.point_map(MapDirection::m1_to_m2, m1_to_m2);
    // Relative input paths are tried from the folder too.
    w.report({{"inputs", {{"m1", {{"path", "../m1.off"}}}, {"m2", {{"path", "../m2.off"}}}}},
              {"options", {{"laplacian", "cotangent"}, {"alpha", 1e4}}}});
    stage.commit();
  }
};

TEST(MapFolder, ReadsBackWhatTheWriterWrote) {
  const Written w;
  const MapFolder folder(w.dir);
  EXPECT_EQ(fs::path(folder.input_path(1)), fs::path(w.dir) / "../m1.off");
  EXPECT_EQ(folder.laplacian(), "cotangent");
  EXPECT_EQ(folder.alpha(), 1e4);
  const Mesh m1 = read_mesh(folder.input_path(1));
  const Mesh m2 = read_mesh(folder.input_path(2));
  const Mesh mapped = folder.read_mapped(MapDirection::m1_to_m2, m1);
  EXPECT_EQ(mapped.vertices().col(2), (w.m1.vertices().col(2).array() + 0.125).matrix());

  const Landmarks pairs = folder.read_correspondences(m1, m2);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].name, "tip");
  EXPECT_EQ(pairs[1].src.face, 7);
  EXPECT_LT((pairs[1].src.weights - w.pairs[1].src.weights).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(pairs[1].dst.vertices[0], 11);

  // correspondences.csv holds nearest corners, pair by pair in the written order
  // (render takes the first constraints.initial rows as the user's landmarks).
  const auto [c1, c2] = folder.read_correspondence_vertices(m1.num_vertices(), m2.num_vertices());
  EXPECT_EQ(c1, (std::vector<Index>{3, w.pairs[1].src.nearest_vertex()}));
  EXPECT_EQ(c2, (std::vector<Index>{5, 11}));

  const auto points = folder.read_point_map(MapDirection::m1_to_m2, m1.num_vertices(), m2);
  ASSERT_TRUE(points.has_value());
  ASSERT_EQ(points->size(), w.m1_to_m2.size());
  for (size_t v = 0; v < points->size(); ++v) {
    EXPECT_EQ((*points)[v].face, w.m1_to_m2[v].face);
    // Written shortest-round-trip; reading renormalises once more (last bits).
    EXPECT_LT(((*points)[v].weights - w.m1_to_m2[v].weights).cwiseAbs().maxCoeff(), 1e-15);
  }
  EXPECT_FALSE(folder.read_point_map(MapDirection::m2_to_m1, m2.num_vertices(), m1).has_value());
}

TEST(MapFolder, MalformedFilesAreMapFolderErrorsNamingTheFile) {
  const Written w;
  const fs::path dir = w.dir;
  EXPECT_NE(folder_error([&] {
              MapFolder((w.tmp.path / "nowhere").string());
            }).find("nowhere/report.json"),
            std::string::npos);

  const MapFolder folder(w.dir);
  const Mesh m1 = read_mesh(folder.input_path(1));
  const Mesh m2 = read_mesh(folder.input_path(2));
  const Index n1 = m1.num_vertices();
  const auto point_map_error = [&](const std::string& text) {
    write_file(dir / "m1_to_m2.csv", text);
    return folder_error([&] { folder.read_point_map(MapDirection::m1_to_m2, n1, m2); });
  };
  EXPECT_NE(point_map_error("v,f,a,b,c\n").find("m1_to_m2.csv: line 1: expected the header line"),
            std::string::npos);
  EXPECT_NE(point_map_error("vertex,face,w0,w1,w2\n0,1,0.5,0.5\n")
                .find("m1_to_m2.csv: line 2: 4 values; expected 5"),
            std::string::npos);
  EXPECT_NE(point_map_error("vertex,face,w0,w1,w2\n0,999,0.5,0.5,0\n")
                .find("m1_to_m2.csv: line 2: face 999 out of range"),
            std::string::npos);
  EXPECT_NE(point_map_error("vertex,face,w0,w1,w2\n0,1,0.5,0.7,0\n")
                .find("m1_to_m2.csv: line 2: weights must be non-negative and sum to 1"),
            std::string::npos);
  EXPECT_NE(point_map_error("vertex,face,w0,w1,w2\n0,1,1,0,0\n0,2,1,0,0\n")
                .find("m1_to_m2.csv: line 3: vertex 0 repeats"),
            std::string::npos);
  EXPECT_NE(point_map_error("vertex,face,w0,w1,w2\n0,1,1,0,0\n").find("has no row for vertex 1"),
            std::string::npos);

  // Rows come back pair by pair, in the file's order, repeats kept.
  write_file(dir / "correspondences.csv", "# c\n9,2\n3,5\n9,1\n");
  const auto [c1, c2] = folder.read_correspondence_vertices(n1, m2.num_vertices());
  EXPECT_EQ(c1, (std::vector<Index>{9, 3, 9}));
  EXPECT_EQ(c2, (std::vector<Index>{2, 5, 1}));
  write_file(dir / "correspondences.csv", "3,5\n4\n");
  EXPECT_NE(folder_error([&] {
              folder.read_correspondence_vertices(n1, m2.num_vertices());
            }).find("correspondences.csv: line 2: has 1 fields"),
            std::string::npos);
  fs::remove(dir / "m1_as_m2.obj");
  EXPECT_NE(folder_error([&] {
              folder.read_mapped(MapDirection::m1_to_m2, m1);
            }).find("m1_as_m2.obj: not found"),
            std::string::npos);
  // A mapped mesh with other faces than M1 is refused.
  write_mesh((dir / "m1_as_m2.off").string(), test::torus(6, 8));
  EXPECT_NE(folder_error([&] {
              folder.read_mapped(MapDirection::m1_to_m2, m1);
            }).find("does not have the faces of M1"),
            std::string::npos);

  write_file(dir / "report.json", R"({"inputs": {"m1": {"path": "gone.off"}}})");
  const MapFolder broken(w.dir);
  EXPECT_NE(folder_error([&] {
              broken.input_path(1);
            }).find("report.json: inputs.m1.path: 'gone.off' does not exist"),
            std::string::npos);
  EXPECT_NE(folder_error([&] { broken.input_path(2); }).find("inputs.m2.path: missing"),
            std::string::npos);
  write_file(dir / "report.json", "{not json");
  EXPECT_NE(folder_error([&] { MapFolder{w.dir}; }).find("report.json: is not valid JSON"),
            std::string::npos);
}

TEST(TextTable, FieldsCommentsAndErrorsNameTheLine) {
  const TempDir tmp;
  const fs::path csv = tmp.path / "f.csv";
  write_file(csv, "# a field\r\n1, 2.5\r\n\r\n-3,4e2  # note\n");
  const Matrix m = read_matrix_csv(csv.string(), 2, "one per vertex");
  EXPECT_EQ(m, (Matrix(2, 2) << 1, 2.5, -3, 400).finished());
  const auto message = [&](const std::string& text, Index rows) {
    write_file(csv, text);
    try {
      read_matrix_csv(csv.string(), rows, "one per vertex");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("nothing thrown");
  };
  EXPECT_NE(message("1\n2\n", 3).find("f.csv: 2 rows, expected one per vertex (3)"),
            std::string::npos);
  EXPECT_NE(message("1,2\n3\n", 2).find("f.csv: line 2: 1 values, expected 2"), std::string::npos);
  EXPECT_NE(message("1,\n", 1).find("f.csv: line 1: empty value after the last comma"),
            std::string::npos);
  EXPECT_NE(message("1,,2\n", 1).find("f.csv: line 1: '' is not a number"), std::string::npos);
  EXPECT_NE(message("x\n", 1).find("f.csv: line 1: 'x' is not a number"), std::string::npos);
  EXPECT_NE(message("inf\n", 1).find("'inf' is not a finite number"), std::string::npos);

  write_file(csv, "4 5,6\n\t7\n");
  const std::vector<TableRow> rows = read_table(csv.string(), Separators::commas_or_blanks);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"4", "5", "6"}));
  EXPECT_EQ(rows[1].line, 2);
  EXPECT_EQ(parse_vertex(csv.string(), 2, "7", 8, "M1"), 7);
  EXPECT_THROW(parse_vertex(csv.string(), 2, "8", 8, "M1"), InputError);
  EXPECT_THROW(parse_vertex(csv.string(), 2, "7.5", 8, "M1"), InputError);
}

}  // namespace
}  // namespace lsmap::cli
