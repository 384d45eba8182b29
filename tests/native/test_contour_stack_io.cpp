// Contour stack format v1: round trip, normalization, links, one test per
// rejected input (the message must name where and what), validation speed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "contours/contour_stack_io.h"
#include "contours/polygon_geometry.h"

namespace bf {
namespace {

const char* kFrame = R"("frame": {"origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "normal": [0, 0, 1]})";

std::string stackText(const std::string& sections, const std::string& extra = "", const std::string& frame = kFrame) {
  return std::string(R"({"format": "brainforest-contours", "version": 1, "units": "mm", "name": "t", )") + frame +
         ", \"sections\": [" + sections + "]" + extra + "}";
}
const std::string kSquare = "[[0,0],[4,0],[4,4],[0,4]]";

std::string errorOf(const std::string& text) {
  auto r = parseContourStack(text);
  EXPECT_FALSE(r.isOk()) << text;
  return r.isOk() ? std::string() : r.message();
}

TEST(ContourStackIo, ReadsNormalizesAndSummarizes) {
  // Outer given clockwise, hole given counter-clockwise, plus an island in the hole.
  const std::string text = stackText(
      R"({"offset": 1.5, "contours": [[[0,0],[0,10],[10,10],[10,0]], [[2,2],[8,2],[8,8],[2,8]], [[4,4],[6,4],[6,6],[4,6]]]},
         {"offset": 2.5, "contours": [[[1,1],[9,1],[9,9],[1,9]]], "comment": "unknown keys are ignored"})",
      R"(, "links": [[0, 0, 0]])");
  auto r = parseContourStack(text);
  ASSERT_TRUE(r.isOk()) << r.message();
  const ContourStack& s = *r;
  ASSERT_EQ(s.sections.size(), 2u);
  EXPECT_EQ(s.sections[0].depth, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(s.sections[0].parent, (std::vector<int>{-1, 0, 1}));
  EXPECT_NEAR(signedArea(s.sections[0].contours[0]), 100.0, 1e-12);
  EXPECT_NEAR(signedArea(s.sections[0].contours[1]), -36.0, 1e-12);
  EXPECT_NEAR(signedArea(s.sections[0].contours[2]), 4.0, 1e-12);
  ASSERT_EQ(s.links.size(), 1u);
  Json sum = summarizeContourStack(s);
  EXPECT_EQ(sum.find("kind")->asString(), "contours");
  EXPECT_EQ(sum.find("sections")->asNumber(), 2);
  EXPECT_EQ(sum.find("contours")->asNumber(), 4);
  EXPECT_EQ(sum.find("points")->asNumber(), 16);
  EXPECT_EQ(sum.find("max_nesting_depth")->asNumber(), 2);
  const Json& bbox = *sum.find("bbox");
  EXPECT_EQ(bbox[0][0].asNumber(), 0);
  EXPECT_EQ(bbox[0][2].asNumber(), 1.5);
  EXPECT_EQ(bbox[1][1].asNumber(), 10);
  EXPECT_EQ(bbox[1][2].asNumber(), 2.5);
}

TEST(ContourStackIo, RoundTripKeepsGeometryExactly) {
  ContourStack s;
  s.name = "pial";
  const double c = std::cos(0.3), sn = std::sin(0.3);
  s.frame.origin = Eigen::Vector3d(1.25, -3.5, 7.0);
  s.frame.uAxis = Eigen::Vector3d(c, sn, 0);
  s.frame.vAxis = Eigen::Vector3d(-sn, c, 0);
  s.frame.normal = Eigen::Vector3d(0, 0, 1);
  for (int k = 0; k < 3; ++k) {
    Section sec;
    sec.offset = 0.7 * k + 0.1;
    Contour ring;
    for (int i = 0; i < 37; ++i) ring.emplace_back(10 * std::cos(i * 0.17) + 0.1 * k, 8 * std::sin(i * 0.17) / 3.0);
    sec.contours.push_back(ring);
    s.sections.push_back(sec);
  }
  s.links = {{0, 0, 0}, {1, 0, 0}};
  auto r = parseContourStack(writeContourStack(s));
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->name, "pial");
  EXPECT_EQ(r->frame.origin, s.frame.origin);
  EXPECT_EQ(r->frame.uAxis, s.frame.uAxis);
  ASSERT_EQ(r->sections.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r->sections[k].offset, s.sections[k].offset);
    ASSERT_EQ(r->sections[k].contours[0].size(), 37u);
    for (int i = 0; i < 37; ++i) EXPECT_EQ(r->sections[k].contours[0][i], s.sections[k].contours[0][i]);
  }
  ASSERT_EQ(r->links.size(), 2u);
  EXPECT_EQ(r->links[1].section, 1);
}

TEST(ContourStackIo, RepeatedClosingPointIsDropped) {
  auto r = parseContourStack(stackText(R"({"offset": 0, "contours": [[[0,0],[4,0],[4,4],[0,4],[0,0]]]})"));
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->sections[0].contours[0].size(), 4u);
}

TEST(ContourStackIo, RejectsNotJsonWithLineAndColumn) {
  std::string m = errorOf("{\"format\": \"brainforest-contours\",\n \"version\": 1,,}");
  EXPECT_EQ(m.rfind("not JSON: line 2, column ", 0), 0u) << m;
}

TEST(ContourStackIo, RejectsNonFiniteNumberWithItsPosition) {
  // JSON cannot spell NaN or infinity; an overflowing literal is the way in.
  std::string m = errorOf(stackText(R"({"offset": 0, "contours": [[[0,0],[1e999,0],[4,4]]]})"));
  EXPECT_NE(m.find("not JSON: line 1, column"), std::string::npos) << m;
  EXPECT_NE(m.find("1e999"), std::string::npos) << m;
}

TEST(ContourStackIo, RejectsWrongFormat) {
  std::string t = stackText("");
  t.replace(t.find("brainforest-contours"), 20, "brainforest-surfaces");
  EXPECT_EQ(errorOf(t), "format is \"brainforest-surfaces\", expected \"brainforest-contours\"");
}

TEST(ContourStackIo, RejectsWrongVersion) {
  std::string t = stackText("");
  t.replace(t.find("\"version\": 1"), 12, "\"version\": 2");
  EXPECT_EQ(errorOf(t), "unsupported version 2 (this reader knows version 1)");
}

TEST(ContourStackIo, RejectsMissingKeys) {
  EXPECT_EQ(errorOf(R"({"format": "brainforest-contours", "version": 1, "units": "mm", "sections": []})"),
            "missing key \"frame\"");
  EXPECT_EQ(errorOf(stackText(R"({"contours": []})")), "section 0: missing key \"offset\"");
  EXPECT_EQ(errorOf(stackText(R"({"offset": 0, "contours": []}, {"offset": 1})")), "section 1: missing key \"contours\"");
  EXPECT_EQ(errorOf(stackText("", "", R"("frame": {"origin": [0,0,0], "u": [1,0,0], "normal": [0,0,1]})")),
            "frame: missing key \"v\"");
  EXPECT_EQ(errorOf(R"({"format": "brainforest-contours", "version": 1, "units": "mm", )" + std::string(kFrame) + "}"),
            "missing key \"sections\"");
}

TEST(ContourStackIo, RejectsMalformedPoint) {
  EXPECT_EQ(errorOf(stackText("{\"offset\": 0, \"contours\": [[[0,0],[4,0],[4,4,1]]]}")),
            "section 0, contour 0, point 2: expected [u, v] numbers");
}

TEST(ContourStackIo, RejectsFewerThanThreeDistinctPoints) {
  EXPECT_EQ(errorOf(stackText("{\"offset\": 0, \"contours\": [" + kSquare + "]}, {\"offset\": 1, \"contours\": [" +
                              kSquare + ", [[7,7],[9,9],[7,7],[9,9]]]}")),
            "section 1, contour 1: fewer than 3 distinct points (2)");
}

TEST(ContourStackIo, RejectsSelfIntersectingContourNamingEdges) {
  EXPECT_EQ(errorOf(stackText(R"({"offset": 0, "contours": [[[0,0],[4,0],[4,4],[0,4]]]},
                                 {"offset": 1, "contours": [[[0,0],[4,0],[4,4],[0,4]], [[10,0],[12,2],[12,0],[10,2]]]})")),
            "section 1, contour 1: self-intersecting contour (edges 0 and 2 cross)");
  // A vertex touching another edge is rejected too (edge indices count the file's points).
  EXPECT_EQ(errorOf(stackText(R"({"offset": 0, "contours": [[[0,0],[4,0],[4,0],[4,4],[2,0],[0,4]]]})")),
            "section 0, contour 0: self-intersecting contour (edges 0 and 3 touch)");
}

TEST(ContourStackIo, RejectsIntersectingOrTouchingContoursOfOneSection) {
  EXPECT_EQ(errorOf(stackText("{\"offset\": 0, \"contours\": [" + kSquare + ", [[2,2],[6,2],[6,6],[2,6]]]}")),
            "section 0, contour 0: crosses contour 1 (edge 1 and edge 0 of contour 1 cross)");
  EXPECT_EQ(errorOf(stackText("{\"offset\": 0, \"contours\": [" + kSquare + ", [[4,4],[6,4],[6,6],[4,6]]]}")),
            "section 0, contour 0: touches contour 1 (edge 1 and edge 0 of contour 1 touch)");
}

TEST(ContourStackIo, RejectsNonIncreasingOffsets) {
  EXPECT_EQ(errorOf(stackText("{\"offset\": 0.7, \"contours\": []}, {\"offset\": 1.4, \"contours\": []}, "
                              "{\"offset\": 1.4, \"contours\": []}")),
            "section 2: offset 1.4 does not increase (section 1 has offset 1.4)");
}

TEST(ContourStackIo, RejectsFrameNotOrthonormal) {
  EXPECT_EQ(errorOf(stackText("", "", R"("frame": {"origin": [0,0,0], "u": [1,0,0], "v": [0.1,1,0], "normal": [0,0,1]})")),
            "frame: not orthonormal (|v| = 1.004987562112089)");
  EXPECT_EQ(errorOf(stackText("", "", R"("frame": {"origin": [0,0,0], "u": [1,0,0], "v": [0.6,0.8,0], "normal": [0,0,1]})")),
            "frame: not orthonormal (u.v = 0.6)");
}

TEST(ContourStackIo, RejectsLeftHandedFrame) {
  EXPECT_EQ(errorOf(stackText("", "", R"("frame": {"origin": [0,0,0], "u": [0,1,0], "v": [1,0,0], "normal": [0,0,1]})")),
            "frame: left-handed (u x v = -normal; expected u x v = normal)");
}

TEST(ContourStackIo, RejectsBadLinks) {
  const std::string two = "{\"offset\": 0, \"contours\": [" + kSquare + "]}, {\"offset\": 1, \"contours\": [" + kSquare + "]}";
  EXPECT_EQ(errorOf(stackText(two, R"(, "links": [[0, 0, 0], [0, 0, 3]])")), "links[1]: section 1 has no contour 3");
  EXPECT_EQ(errorOf(stackText(two, R"(, "links": [[1, 0, 0]])")), "links[0]: section 1 has no next section to link to");
  EXPECT_EQ(errorOf(stackText(two, R"(, "links": [[0, 0.5, 0]])")),
            "links[0]: expected [section, from, to] with non-negative integers");
}

TEST(ContourStackIo, ValidatesALargeStack) {
  // 256 sections x 5 contours x 1000 points: one big wiggly outer contour with
  // three holes and one separate island.
  // The text is built here (9 significant digits) rather than by the writer,
  // so this measures the reader alone.
  auto ring = [](std::string& out, double cx, double cy, double r, double wiggle, int n, bool cw) {
    char buf[64];
    out += '[';
    for (int i = 0; i < n; ++i) {
      const double a = (cw ? -2 : 2) * M_PI * i / n;
      const double rr = r * (1 + wiggle * std::sin(23 * a));
      std::snprintf(buf, sizeof buf, "%s[%.9g,%.9g]", i ? "," : "", cx + rr * std::cos(a), cy + rr * std::sin(a));
      out += buf;
    }
    out += ']';
  };
  std::string sections;
  for (int k = 0; k < 256; ++k) {
    sections += (k ? ",\n{\"offset\": " : "{\"offset\": ") + std::to_string(0.7 * k) + ", \"contours\": [";
    ring(sections, 0, 0, 60, 0.05, 1000, false);
    sections += ',';
    ring(sections, -25, 0, 10, 0.1, 1000, true);
    sections += ',';
    ring(sections, 25, 0, 10, 0.1, 1000, true);
    sections += ',';
    ring(sections, 0, 30, 8, 0.1, 1000, true);
    sections += ',';
    ring(sections, 150, 0, 20, 0.1, 1000, false);
    sections += "]}";
  }
  const std::string text = stackText(sections);
  // Speed is measured by tools/bench/contour_io.py, not asserted here.
  Result<ContourStack> r = parseContourStack(text);
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->sections.size(), 256u);
  EXPECT_EQ(r->sections[100].depth, (std::vector<int>{0, 1, 1, 1, 0}));
  EXPECT_EQ(r->sections[100].parent, (std::vector<int>{-1, 0, 0, 0, -1}));
}

}  // namespace
}  // namespace bf
