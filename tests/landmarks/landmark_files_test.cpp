// read_landmark_files() / read_landmarks(): the engine's reader of landmark
// files from paths (CSV, JSON, a .pp pair), and its errors.

#include "lsmap/landmarks/landmark_files.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "landmark_test_util.h"
#include "lsmap/io/mesh_io.h"

namespace lsmap {
namespace {

using test::input_error;

TEST(LandmarkFiles, CsvJsonAndPickedPointsFromPaths) {
  const std::string csv = test::source_file("data/e2/landmarks.csv");
  std::string source;
  const RawLandmarks raw = read_landmark_files({csv}, 0, &source);
  ASSERT_EQ(raw.size(), 16u);
  EXPECT_EQ(source, csv);
  EXPECT_EQ(raw[0].element.rfind("line ", 0), 0u) << raw[0].element;

  // The same pairs through JSON and through two .pp files give the same landmarks.
  const Mesh m1 = read_mesh(test::source_file("data/e2/m1.off"));
  const Mesh m2 = read_mesh(test::source_file("data/e2/m2.off"));
  const Landmarks from_csv = read_landmarks({csv}, m1, m2);
  ASSERT_EQ(from_csv.size(), 16u);
  const std::string dir = test::temp_dir();
  {
    std::ofstream json(dir + "/l.json");
    write_landmarks_json(json, to_raw(from_csv));
    std::ofstream a(dir + "/m1.pp"), b(dir + "/m2.pp");
    write_picked_points(a, to_picked_points(from_csv, m1, LandmarkSide::src));
    write_picked_points(b, to_picked_points(from_csv, m2, LandmarkSide::dst));
  }
  const Landmarks from_json = read_landmarks({dir + "/l.json"}, m1, m2);
  ASSERT_EQ(from_json.size(), 16u);
  const Landmarks from_pp = read_landmarks({dir + "/m1.pp", dir + "/m2.pp"}, m1, m2);
  ASSERT_EQ(from_pp.size(), 16u);
  read_landmark_files({dir + "/m1.pp", dir + "/m2.pp"}, 0, &source);
  EXPECT_EQ(source, dir + "/m1.pp + " + dir + "/m2.pp");
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(from_json[i].src.vertices[0], from_csv[i].src.vertices[0]);
    EXPECT_EQ(from_json[i].dst.vertices[0], from_csv[i].dst.vertices[0]);
    // The .pp positions are the vertices' positions, snapped back onto them.
    EXPECT_LT(
        (from_pp[i].src.position(m1.vertices()) - from_csv[i].src.position(m1.vertices())).norm(),
        1e-12);
    EXPECT_LT(
        (from_pp[i].dst.position(m2.vertices()) - from_csv[i].dst.position(m2.vertices())).norm(),
        1e-12);
  }
}

TEST(LandmarkFiles, Errors) {
  const std::string dir = test::temp_dir();
  EXPECT_NE(input_error([&] {
              read_landmark_files({dir + "/missing.csv"});
            }).find(dir + "/missing.csv: cannot open file"),
            std::string::npos);
  EXPECT_THROW(read_landmark_files({}), UsageError);
  EXPECT_THROW(read_landmark_files({dir + "/a.pp"}), UsageError);
  EXPECT_THROW(read_landmark_files({dir + "/a.csv", dir + "/b.csv"}), UsageError);
  EXPECT_THROW(read_landmark_files({dir + "/a.xyz"}), UsageError);
  {
    std::ofstream bad(dir + "/bad.csv");
    bad << "0,0\n1,x\n";
  }
  EXPECT_NE(input_error([&] { read_landmark_files({dir + "/bad.csv"}); }).find("line 2"),
            std::string::npos);
}

}  // namespace
}  // namespace lsmap
