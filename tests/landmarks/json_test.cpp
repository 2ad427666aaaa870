// JSON landmark files (DESIGN §5): parsing, round trip, and error messages.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "landmark_test_util.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {
namespace {

using test::input_error;

RawLandmarks parse(const std::string& text, const std::string& source = "pairs.json") {
  std::istringstream in(text);
  return read_landmarks_json(in, source);
}

std::string with_pairs(const std::string& pairs) {
  return R"({"format": "landmark-pairs", "version": 1, "index_base": 0, "pairs": [)" + pairs + "]}";
}

TEST(LandmarkJson, DesignExample) {
  const RawLandmarks r = parse(R"(
    {"format": "landmark-pairs", "version": 1, "index_base": 0,
     "pairs": [{"name": "nose", "src": {"vertex": 12}, "dst": {"face": 40, "w": [0.2, 0.3, 0.5]}},
               {"name": "chin", "src": {"position": [0.1, 1.2, 0.3]}, "dst": {"vertex": 7}}]})");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].name, "nose");
  EXPECT_EQ(r[0].src.kind, RawPoint::Kind::vertex);
  EXPECT_EQ(r[0].src.vertex, 12);
  EXPECT_EQ(r[0].dst.kind, RawPoint::Kind::face);
  EXPECT_EQ(r[0].dst.face, 40);
  EXPECT_EQ(r[0].dst.weights, Vec3(0.2, 0.3, 0.5));
  EXPECT_EQ(r[1].name, "chin");
  EXPECT_EQ(r[1].src.kind, RawPoint::Kind::position);
  EXPECT_EQ(r[1].src.position, Vec3(0.1, 1.2, 0.3));
  EXPECT_EQ(r[1].dst.vertex, 7);
  EXPECT_EQ(r[0].element, "pair 0 (\"nose\")");
}

TEST(LandmarkJson, IndexBaseOneAndOptionalKeys) {
  const RawLandmarks r = parse(
      R"({"format": "landmark-pairs", "version": 1, "index_base": 1, "extra": true,
          "pairs": [{"src": {"vertex": 1}, "dst": {"face": 3, "w": [1, 0, 0]}, "note": "x"}]})");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].src.vertex, 0);
  EXPECT_EQ(r[0].dst.face, 2);
  EXPECT_EQ(r[0].index_base, 1);
  EXPECT_TRUE(r[0].name.empty());
  EXPECT_EQ(r[0].element, "pair 0");
  // index_base is optional (0).
  const RawLandmarks z = parse(R"({"format": "landmark-pairs", "version": 1,
      "pairs": [{"src": {"vertex": 0}, "dst": {"vertex": 0}}]})");
  EXPECT_EQ(z[0].src.vertex, 0);
  EXPECT_TRUE(parse(with_pairs("")).empty());
}

TEST(LandmarkJson, RoundTripOfVertexFacePositionPairs) {
  RawLandmarks r(3);
  r[0].name = "nose";
  r[0].src = RawPoint::at_vertex(12);
  r[0].dst = RawPoint::on_face(40, Vec3(0.1, 0.2, 0.7));
  r[1].src = RawPoint::at_position(Vec3(0.1, -1.0 / 3.0, 1e-300));
  r[1].dst = RawPoint::at_vertex(0);
  r[2].name = "quote \" and \\ and ü";
  r[2].src = RawPoint::on_face(0, Vec3(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0));
  r[2].dst = RawPoint::at_position(Vec3(M_PI, -2.5e17, 0));
  for (Index base : {0, 1}) {
    std::ostringstream out;
    write_landmarks_json(out, r, base);
    const RawLandmarks back = parse(out.str());
    ASSERT_EQ(back.size(), r.size()) << out.str();
    for (std::size_t i = 0; i < r.size(); ++i) {
      EXPECT_EQ(back[i].name, r[i].name);
      EXPECT_EQ(back[i].index_base, base);
      for (const auto& [a, b] : {std::pair{&back[i].src, &r[i].src}, {&back[i].dst, &r[i].dst}}) {
        ASSERT_EQ(a->kind, b->kind);
        EXPECT_EQ(a->vertex, b->vertex);
        EXPECT_EQ(a->face, b->face);
        EXPECT_EQ(a->weights, b->weights);  // exact: doubles round-trip
        EXPECT_EQ(a->position, b->position);
      }
    }
  }
  EXPECT_THROW(
      [&] {
        std::ostringstream out;
        write_landmarks_json(out, r, 3);
      }(),
      UsageError);
}

TEST(LandmarkJson, BadJsonNamesTheLine) {
  const std::string m = input_error(
      [] { parse("{\"format\": \"landmark-pairs\",\n \"version\": 1,\n oops}", "p.json"); });
  EXPECT_NE(m.find("p.json: invalid JSON"), std::string::npos) << m;
  EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  EXPECT_NE(input_error([] { parse(""); }).find("invalid JSON"), std::string::npos);
  EXPECT_NE(input_error([] { parse("[1, 2]"); }).find("expected a JSON object"), std::string::npos);
}

TEST(LandmarkJson, WrongFormatOrVersion) {
  std::string m = input_error([] { parse(R"({"version": 1, "pairs": []})"); });
  EXPECT_NE(m.find("missing key \"format\""), std::string::npos) << m;
  m = input_error([] { parse(R"({"format": "meshlab", "version": 1, "pairs": []})"); });
  EXPECT_NE(m.find("\"format\": expected \"landmark-pairs\""), std::string::npos) << m;
  m = input_error([] { parse(R"({"format": "landmark-pairs", "version": 2, "pairs": []})"); });
  EXPECT_NE(m.find("unsupported version 2"), std::string::npos) << m;
  m = input_error([] { parse(R"({"format": "landmark-pairs", "pairs": []})"); });
  EXPECT_NE(m.find("missing key \"version\""), std::string::npos) << m;
  m = input_error([] { parse(R"({"format": "landmark-pairs", "version": 1})"); });
  EXPECT_NE(m.find("missing key \"pairs\""), std::string::npos) << m;
  m = input_error([] { parse(R"({"format": "landmark-pairs", "version": 1, "pairs": {}})"); });
  EXPECT_NE(m.find("\"pairs\": expected an array"), std::string::npos) << m;
  m = input_error(
      [] { parse(R"({"format": "landmark-pairs", "version": 1, "index_base": 2, "pairs": []})"); });
  EXPECT_NE(m.find("\"index_base\": expected 0 or 1"), std::string::npos) << m;
}

TEST(LandmarkJson, MissingKeysAndWrongTypesNameThePairAndKey) {
  const std::string ok = R"({"src": {"vertex": 0}, "dst": {"vertex": 1}}, )";
  struct Case {
    std::string pair;
    std::string expected;
  };
  const Case cases[] = {
      {R"({"src": {"vertex": 1}})", "pair 1: missing key \"dst\""},
      {R"({"dst": {"vertex": 1}})", "pair 1: missing key \"src\""},
      {R"({"src": {"vertex": "3"}, "dst": {"vertex": 1}})",
       "pair 1: \"src\".\"vertex\": expected an integer index, found a string"},
      {R"({"src": {"vertex": 1.5}, "dst": {"vertex": 1}})",
       "pair 1: \"src\".\"vertex\": expected an integer index"},
      {R"({"src": {"vertex": -1}, "dst": {"vertex": 1}})",
       "pair 1: \"src\".\"vertex\": index -1 is negative"},
      {R"({"src": {"vertex": 1}, "dst": {"face": 2}})", "pair 1: \"dst\": missing key \"w\""},
      {R"({"src": {"vertex": 1}, "dst": {"face": 2, "w": [0.5, 0.5]}})",
       "pair 1: \"dst\".\"w\": expected an array of 3 numbers"},
      {R"({"src": {"vertex": 1}, "dst": {"face": 2, "w": [0.5, "a", 0]}})",
       "pair 1: \"dst\".\"w\": expected an array of 3 numbers"},
      {R"({"src": {"position": [1, 2]}, "dst": {"vertex": 1}})",
       "pair 1: \"src\".\"position\": expected an array of 3 numbers"},
      {R"({"src": {}, "dst": {"vertex": 1}})", "pair 1: \"src\": expected exactly one of"},
      {R"({"src": {"vertex": 1, "face": 2, "w": [1, 0, 0]}, "dst": {"vertex": 1}})",
       "pair 1: \"src\": expected exactly one of"},
      {R"({"src": [1], "dst": {"vertex": 1}})", "pair 1: \"src\": expected an object"},
      {R"({"name": 3, "src": {"vertex": 1}, "dst": {"vertex": 1}})",
       "pair 1: \"name\": expected a string"},
      {R"(7)", "pair 1: expected an object"},
  };
  for (const Case& c : cases) {
    const std::string m = input_error([&] { parse(with_pairs(ok + c.pair), "lm.json"); });
    EXPECT_NE(m.find("lm.json: " + c.expected), std::string::npos) << c.pair << "\n" << m;
  }
}

}  // namespace
}  // namespace lsmap
