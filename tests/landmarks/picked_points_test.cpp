// MeshLab picked points (.pp): parsing, pairing by name, writing, errors.

#include <gtest/gtest.h>

#include <sstream>

#include "landmark_test_util.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {
namespace {

using test::input_error;

PickedPoints parse(const std::string& text, const std::string& source = "a.pp") {
  std::istringstream in(text);
  return read_picked_points(in, source);
}

// As MeshLab writes it (DocumentData, attributes in MeshLab's order).
const char* const meshlab_file = R"(<!DOCTYPE PickedPoints>
<PickedPoints>
 <DocumentData>
  <DateTime time="16:22:08" date="2024-03-01"/>
  <User name="someone"/>
  <DataFileName name="cat-00.off"/>
  <templateName name=""/>
 </DocumentData>
 <point x="0.25" y="-1.5" z="3e-2" active="1" name="nose"/>
 <point active="0" x="0" y="0" z="0" name="tail"/>
 <point name='left ear' z='3' y="2" x = '1'/>
 <!-- a comment <point x="9" y="9" z="9" name="commented"/> -->
 <point x="4" y="5" z="6" name="a&amp;b &lt;&#x41;&#66;&gt;"></point>
</PickedPoints>
)";

TEST(PickedPoints, ParsesMeshLabFile) {
  const PickedPoints pp = parse(meshlab_file, "cat.pp");
  EXPECT_EQ(pp.source, "cat.pp");
  EXPECT_EQ(pp.mesh_file, "cat-00.off");
  ASSERT_EQ(pp.points.size(), 4u);
  EXPECT_EQ(pp.points[0].name, "nose");
  EXPECT_EQ(pp.points[0].position, Vec3(0.25, -1.5, 0.03));
  EXPECT_TRUE(pp.points[0].active);
  EXPECT_EQ(pp.points[0].line, 9);
  EXPECT_EQ(pp.points[1].name, "tail");
  EXPECT_FALSE(pp.points[1].active);
  EXPECT_EQ(pp.points[2].name, "left ear");
  EXPECT_EQ(pp.points[2].position, Vec3(1, 2, 3));
  EXPECT_TRUE(pp.points[2].active);  // active defaults to 1
  EXPECT_EQ(pp.points[3].name, "a&b <AB>");
  EXPECT_EQ(pp.points[3].line, 13);
}

TEST(PickedPoints, MinimalFileWithoutDoctypeOrDocumentData) {
  const PickedPoints pp = parse(
      "<?xml version=\"1.0\"?>\n<PickedPoints><point x=\"1\" y=\"2\" z=\"3\" name=\"p\"/>"
      "</PickedPoints>");
  ASSERT_EQ(pp.points.size(), 1u);
  EXPECT_TRUE(pp.mesh_file.empty());
  EXPECT_TRUE(parse("<!DOCTYPE PickedPoints><PickedPoints/>").points.empty());
}

TEST(PickedPoints, PairsByNameSkippingInactivePoints) {
  const PickedPoints a = parse(R"(<PickedPoints>
    <point x="1" y="0" z="0" name="nose"/>
    <point x="2" y="0" z="0" name="tail" active="0"/>
    <point x="3" y="0" z="0" name="ear"/>
  </PickedPoints>)",
                               "a.pp");
  const PickedPoints b = parse(R"(<PickedPoints>
    <point x="30" y="0" z="0" name="ear"/>
    <point x="20" y="0" z="0" name="tail" active="0"/>
    <point x="10" y="0" z="0" name="nose"/>
  </PickedPoints>)",
                               "b.pp");
  const RawLandmarks r = pair_picked_points(a, b);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].name, "nose");  // in the order of the first file
  EXPECT_EQ(r[0].src.kind, RawPoint::Kind::position);
  EXPECT_EQ(r[0].src.position, Vec3(1, 0, 0));
  EXPECT_EQ(r[0].dst.position, Vec3(10, 0, 0));
  EXPECT_EQ(r[1].name, "ear");
  EXPECT_EQ(r[1].dst.position, Vec3(30, 0, 0));
  EXPECT_EQ(r[1].element, "point \"ear\"");
}

TEST(PickedPoints, NameOnOneSideOnlyIsAnError) {
  const PickedPoints a = parse(R"(<PickedPoints>
    <point x="1" y="0" z="0" name="nose"/>
    <point x="3" y="0" z="0" name="ear"/>
  </PickedPoints>)",
                               "a.pp");
  const PickedPoints b = parse(R"(<PickedPoints>
    <point x="10" y="0" z="0" name="nose"/>
    <point x="30" y="0" z="0" name="ear" active="0"/>
    <point x="40" y="0" z="0" name="chin"/>
  </PickedPoints>)",
                               "b.pp");
  std::string m = input_error([&] { pair_picked_points(a, b); });
  EXPECT_NE(m.find("a.pp: line 3: point \"ear\" has no point of that name in b.pp"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("active=0"), std::string::npos) << m;
  const PickedPoints a2 = parse(R"(<PickedPoints><point x="1" y="0" z="0" name="nose"/>
  </PickedPoints>)",
                                "a.pp");
  const PickedPoints b2 = parse(R"(<PickedPoints><point x="1" y="0" z="0" name="nose"/>
  <point x="40" y="0" z="0" name="chin"/></PickedPoints>)",
                                "b.pp");
  m = input_error([&] { pair_picked_points(a2, b2); });
  EXPECT_NE(m.find("b.pp: line 2: point \"chin\" has no point of that name in a.pp"),
            std::string::npos)
      << m;
}

TEST(PickedPoints, DuplicateNamesAreAnError) {
  const std::string m = input_error([] {
    parse(
        "<PickedPoints>\n<point x=\"1\" y=\"0\" z=\"0\" name=\"nose\"/>\n"
        "<point x=\"2\" y=\"0\" z=\"0\" name=\"nose\"/>\n</PickedPoints>",
        "d.pp");
  });
  EXPECT_NE(m.find("d.pp: line 3: point name \"nose\" used twice (also on line 2)"),
            std::string::npos)
      << m;
  // An inactive point may share a name with a placed one.
  EXPECT_EQ(parse("<PickedPoints><point x=\"1\" y=\"0\" z=\"0\" name=\"n\"/>"
                  "<point x=\"2\" y=\"0\" z=\"0\" name=\"n\" active=\"0\"/></PickedPoints>")
                .points.size(),
            2u);
}

TEST(PickedPoints, MalformedFiles) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"<PickedPoints>\n<point x=\"1\" y=\"2\" name=\"p\"/>\n</PickedPoints>",
       "line 2: <point> without attribute z"},
      {"<PickedPoints>\n<point x=\"1\" y=\"abc\" z=\"3\" name=\"p\"/>\n</PickedPoints>",
       "line 2: <point> attribute y=\"abc\" is not a finite number"},
      {"<PickedPoints>\n<point x=\"1\" y=\"nan\" z=\"3\" name=\"p\"/>\n</PickedPoints>",
       "line 2: <point> attribute y=\"nan\" is not a finite number"},
      {"<PickedPoints>\n<point x=\"1\" y=\"2\" z=\"3\"/>\n</PickedPoints>",
       "line 2: <point> without attribute name"},
      {"<PickedPoints>\n<point x=\"1\" y=\"2\" z=\"3\" name=\"p\" "
       "active=\"yes\"/>\n</PickedPoints>",
       "line 2: <point> attribute active=\"yes\": expected 0 or 1"},
      {"<PickedPoints>\n<point x=\"1\" y=\"2\" z=\"3\" name=\"p\"/>\n",
       "line 1: element <PickedPoints> is never closed"},
      {"<PickedPoints>\n<point x=\"1 y=\"2\" z=\"3\" name=\"p\"/>\n</PickedPoints>", "line 2:"},
      {"<PickedPoints>\n<point x=1 y=\"2\" z=\"3\" name=\"p\"/>\n</PickedPoints>",
       "line 2: attribute x of <point>: expected a quoted value"},
      {"<PickedPoints>\n<DocumentData>\n</PickedPoints>",
       "line 3: closing tag </PickedPoints> does not match <DocumentData> opened on line 2"},
      {"<?xml version=\"1.0\"?>\n<Points/>", "line 2: root element is <Points>"},
      {"just text", "no <PickedPoints> element"},
      {"<PickedPoints>\n<point x=\"1\" x=\"1\" y=\"2\" z=\"3\" name=\"p\"/>\n</PickedPoints>",
       "line 2: attribute x of <point> given twice"},
      {"<PickedPoints>\n<point x=\"1\" y=\"2\" z=\"3\" name=\"&nbsp;\"/>\n</PickedPoints>",
       "line 2: unknown entity &nbsp;"},
      {"<PickedPoints>\n<!-- unterminated\n</PickedPoints>", "line 2: unterminated comment"},
  };
  for (const Case& c : cases) {
    const std::string m = input_error([&] { parse(c.text, "bad.pp"); });
    EXPECT_NE(m.find(std::string("bad.pp: ") + c.expected), std::string::npos) << c.text << "\n"
                                                                               << m;
  }
}

TEST(PickedPoints, WriterRoundTrips) {
  PickedPoints pp;
  pp.source = "out.pp";
  pp.mesh_file = "horse & cart.obj";
  pp.points.push_back({"nose", Vec3(0.1, -1.0 / 3.0, 1e-17), true, 0});
  pp.points.push_back({"tail \"x\" <y>", Vec3(1, 2, 3), false, 0});
  pp.points.push_back({"'apostrophe'", Vec3(-0.0, 5e300, 7), true, 0});
  std::ostringstream out;
  write_picked_points(out, pp);
  const PickedPoints back = parse(out.str(), "out.pp");
  EXPECT_EQ(back.mesh_file, pp.mesh_file);
  ASSERT_EQ(back.points.size(), pp.points.size()) << out.str();
  for (std::size_t i = 0; i < pp.points.size(); ++i) {
    EXPECT_EQ(back.points[i].name, pp.points[i].name);
    EXPECT_EQ(back.points[i].position, pp.points[i].position);  // exact
    EXPECT_EQ(back.points[i].active, pp.points[i].active);
    EXPECT_EQ(back.points[i].line, static_cast<Index>(i + 6));
  }
}

}  // namespace
}  // namespace lsmap
