// The figure plumbing (tools/figure_support.h): a figure draws M1 in M2's frame
// with the pre-alignment recorded in report.json, read back exactly.
#include "figure_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace lsmap::cli {
namespace {

// A report's `alignment` as lsmap map writes it (docs/formats.md).
nlohmann::json alignment_json(const Similarity& s, bool fitted) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    rows.push_back({s.rotation(i, 0), s.rotation(i, 1), s.rotation(i, 2)});
  return {{"alignment",
           {{"fitted", fitted},
            {"scale", s.scale},
            {"rotation", rows},
            {"translation", {s.translation[0], s.translation[1], s.translation[2]}}}}};
}

Similarity known_similarity() {
  Similarity s;
  s.scale = 2.5;
  s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.translation = Vec3(0.5, -1, 4);
  return s;
}

TEST(ReportAlignment, ReadsBackTheRecordedSimilarity) {
  const Similarity s = known_similarity();
  std::string note;
  const auto a = report_alignment(alignment_json(s, true), &note);
  ASSERT_TRUE(a.has_value()) << note;
  const Vec3 p(0.3, -0.2, 1.7);
  const Vec3 expected = s.scale * s.rotation * p + s.translation;
  EXPECT_LT(((*a) * p - expected).norm(), 1e-14);
  EXPECT_LT(((similarity_affine(s)) * p - expected).norm(), 1e-14);
}

TEST(ReportAlignment, NotFittedOrMalformedGivesNoneWithANote) {
  std::string note;
  EXPECT_FALSE(report_alignment(alignment_json(known_similarity(), false), &note));
  EXPECT_NE(note.find("not pre-aligned"), std::string::npos) << note;
  note.clear();
  EXPECT_FALSE(report_alignment(nlohmann::json::object(), &note));
  EXPECT_NE(note.find("no alignment"), std::string::npos) << note;
  nlohmann::json bad = alignment_json(known_similarity(), true);
  bad["alignment"]["rotation"][1] = {1, "x", 0};
  note.clear();
  EXPECT_FALSE(report_alignment(bad, &note));
  EXPECT_NE(note.find("3x3 rotation"), std::string::npos) << note;
  bad = alignment_json(known_similarity(), true);
  bad["alignment"]["scale"] = -1;
  EXPECT_FALSE(report_alignment(bad));
}

}  // namespace
}  // namespace lsmap::cli
