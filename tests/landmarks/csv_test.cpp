// CSV landmark files: the real marker files of shared/data and every error path.

#include <gtest/gtest.h>

#include <sstream>

#include "landmark_test_util.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {
namespace {

using test::input_error;

RawLandmarks parse(const std::string& text, Index base = 0,
                   const std::string& source = "pairs.csv") {
  std::istringstream in(text);
  return read_landmarks_csv(in, source, base);
}

void expect_vertex_pair(const RawLandmark& r, Index i, Index j) {
  ASSERT_EQ(r.src.kind, RawPoint::Kind::vertex);
  ASSERT_EQ(r.dst.kind, RawPoint::Kind::vertex);
  EXPECT_EQ(r.src.vertex, i);
  EXPECT_EQ(r.dst.vertex, j);
}

TEST(LandmarkCsv, HorseCamelConsWithCountLine) {
  LSMAP_REQUIRE_CORPUS();
  auto in = test::open_shared("gt-correspondence/sumner-deftransfer/markers/horse_camel.cons");
  const RawLandmarks r = read_landmarks_csv(in, "horse_camel.cons");
  ASSERT_EQ(r.size(), 107u);
  expect_vertex_pair(r.front(), 750, 3386);
  expect_vertex_pair(r.back(), 2070, 8896);
  EXPECT_EQ(r.front().element, "line 2");  // line 1 is the count
  EXPECT_EQ(r.back().element, "line 108");
}

TEST(LandmarkCsv, CatLionMarkersWithComments) {
  LSMAP_REQUIRE_CORPUS();
  auto in = test::open_shared("gt-correspondence/sumner-deftransfer/markers/CatLionMarkers.txt");
  const RawLandmarks r = read_landmarks_csv(in, "CatLionMarkers.txt");
  ASSERT_EQ(r.size(), 55u);
  expect_vertex_pair(r.front(), 2653, 1316);
  expect_vertex_pair(r.back(), 3236, 1641);  // last line has no newline
  EXPECT_EQ(r.front().element, "line 3");
}

TEST(LandmarkCsv, PyfmLandmarksSpaceSeparated) {
  LSMAP_REQUIRE_CORPUS();
  auto in = test::open_shared("gt-correspondence/pyfm-cat-lion/landmarks.txt");
  const RawLandmarks r = read_landmarks_csv(in, "landmarks.txt");
  ASSERT_EQ(r.size(), 20u);
  expect_vertex_pair(r.front(), 3177, 1685);
  expect_vertex_pair(r.back(), 5206, 4005);
}

TEST(LandmarkCsv, SeparatorsCommentsBlankLinesAndCrlf) {
  const RawLandmarks r = parse("# header\n\n1,2\n3 4\r\n5, 6 # nose\n\t7\t8\n  9 ,\t10  \n   \n");
  ASSERT_EQ(r.size(), 5u);
  expect_vertex_pair(r[0], 1, 2);
  expect_vertex_pair(r[1], 3, 4);
  expect_vertex_pair(r[2], 5, 6);
  expect_vertex_pair(r[3], 7, 8);
  expect_vertex_pair(r[4], 9, 10);
  EXPECT_EQ(r[0].element, "line 3");
  EXPECT_EQ(r[4].element, "line 7");
}

TEST(LandmarkCsv, OneBasedIndices) {
  const RawLandmarks r = parse("1,1\n10,20\n", 1);
  ASSERT_EQ(r.size(), 2u);
  expect_vertex_pair(r[0], 0, 0);
  expect_vertex_pair(r[1], 9, 19);
  EXPECT_EQ(r[0].index_base, 1);
  const std::string m = input_error([] { parse("1,1\n0,3\n", 1); });
  EXPECT_NE(m.find("pairs.csv: line 2:"), std::string::npos) << m;
  EXPECT_NE(m.find("below the index base 1"), std::string::npos) << m;
  EXPECT_THROW(parse("1,1\n", 2), UsageError);
}

TEST(LandmarkCsv, CountLineMustMatch) {
  EXPECT_EQ(parse("2\n1, 2\n3, 4\n").size(), 2u);
  EXPECT_TRUE(parse("# only a count\n0\n").empty());
  const std::string m = input_error([] { parse("# markers\n3\n1, 2\n3, 4\n", 0, "m.cons"); });
  EXPECT_NE(m.find("m.cons: line 2:"), std::string::npos) << m;
  EXPECT_NE(m.find("the count line says 3 pairs, but the file has 2"), std::string::npos) << m;
  // A single value after the first data line is not a count.
  const std::string m2 = input_error([] { parse("1, 2\n7\n"); });
  EXPECT_NE(m2.find("line 2:"), std::string::npos) << m2;
  EXPECT_NE(m2.find("expected two vertex indices"), std::string::npos) << m2;
}

TEST(LandmarkCsv, NonNumericTokens) {
  for (const char* text : {"1,2\n3,abc\n", "1,2\n3,4.5\n", "1,2\n3,+4\n", "1,2\n0x3,4\n"}) {
    const std::string m = input_error([&] { parse(text, 0, "bad.csv"); });
    EXPECT_NE(m.find("bad.csv: line 2:"), std::string::npos) << m;
    EXPECT_NE(m.find("is not a vertex index"), std::string::npos) << m;
  }
  const std::string neg = input_error([] { parse("1,-2\n"); });
  EXPECT_NE(neg.find("line 1:"), std::string::npos) << neg;
  EXPECT_NE(neg.find("negative"), std::string::npos) << neg;
  const std::string big = input_error([] { parse("1,99999999999\n"); });
  EXPECT_NE(big.find("too large"), std::string::npos) << big;
  const std::string huge = input_error([] { parse("1,99999999999999999999999\n"); });
  EXPECT_NE(huge.find("too large"), std::string::npos) << huge;
}

TEST(LandmarkCsv, WrongNumberOfValues) {
  const std::string three = input_error([] { parse("1,2\n\n1,2,3\n"); });
  EXPECT_NE(three.find("line 3:"), std::string::npos) << three;
  EXPECT_NE(three.find("found 3 values"), std::string::npos) << three;
  const std::string empty_field = input_error([] { parse("1,,2\n"); });
  EXPECT_NE(empty_field.find("line 1:"), std::string::npos) << empty_field;
  EXPECT_NE(empty_field.find("empty value"), std::string::npos) << empty_field;
  const std::string trailing = input_error([] { parse("1,2,\n"); });
  EXPECT_NE(trailing.find("empty value"), std::string::npos) << trailing;
}

TEST(LandmarkCsv, WriterRoundTripsAndRejectsNonVertexSides) {
  const RawLandmarks r = parse("0,5\n7,3\n");
  for (Index base : {0, 1}) {
    std::ostringstream out;
    write_landmarks_csv(out, r, base);
    const RawLandmarks back = parse(out.str(), base);
    ASSERT_EQ(back.size(), 2u);
    expect_vertex_pair(back[0], 0, 5);
    expect_vertex_pair(back[1], 7, 3);
  }
  RawLandmarks mixed = r;
  mixed[1].dst = RawPoint::on_face(2, Vec3(1, 0, 0));
  std::ostringstream out;
  EXPECT_THROW(write_landmarks_csv(out, mixed), UsageError);
}

TEST(LandmarkFormat, FromExtension) {
  EXPECT_EQ(landmark_format_from_path("a/b/horse_camel.cons"), LandmarkFormat::csv);
  EXPECT_EQ(landmark_format_from_path("x.CSV"), LandmarkFormat::csv);
  EXPECT_EQ(landmark_format_from_path("landmarks.txt"), LandmarkFormat::csv);
  EXPECT_EQ(landmark_format_from_path("p.json"), LandmarkFormat::json);
  EXPECT_EQ(landmark_format_from_path("cat.pp"), LandmarkFormat::picked_points);
  EXPECT_THROW(landmark_format_from_path("x.yml"), UsageError);
  EXPECT_THROW(landmark_format_from_path("dir.pp/file"), UsageError);
}

// Issue 15, class 5: a UTF-8 byte order mark on line 1 is skipped; a NUL inside a
// number is an error (not a shorter number).
TEST(LandmarkCsv, ByteOrderMarkIsSkippedAndNulIsAnError) {
  std::istringstream bom(
      "\xEF\xBB\xBF"
      "3,4\n5,6\n");
  const RawLandmarks raw = read_landmarks_csv(bom, "bom.csv");
  ASSERT_EQ(raw.size(), 2u);
  EXPECT_EQ(raw[0].src.vertex, 3);
  std::istringstream nul(std::string("1,2") + '\0' + "7\n");
  const std::string m = input_error([&] { read_landmarks_csv(nul, "nul.csv"); });
  EXPECT_EQ(m.rfind("nul.csv: line 1", 0), 0u) << m;
}

}  // namespace
}  // namespace lsmap
