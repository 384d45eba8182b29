// The anatomy stage's file formats: anatomy.json (shared/anatomy/anatomy_json)
// round trip of a hand-made anatomy and one test per rejected case; GIFTI
// labels and metrics (native/io/gifti_io) against Connectome Workbench and
// nibabel as independent readers and writers; `brainforest inspect` on both.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "anatomy/anatomy_json.h"
#include "cli_runner.h"
#include "io/gifti_io.h"

namespace {

using namespace bf;

// Three gyri, all neighbours of each other, in two lobes; numbers chosen to
// need all 17 digits (1/3, 0.1 + 0.2) or an exponent.
GyralAnatomy handMadeAnatomy() {
  GyralAnatomy a;
  a.lobes = {{1, "frontal", 2, {1, 2}}, {2, "temporal", 8, {3}}};
  auto gyrus = [](int id, const char* name, int index, int code, int lobe, std::vector<int> nb) {
    Gyrus g;
    g.id = id;
    g.name = name;
    g.atlasIndex = index;
    g.atlasCode = code;
    g.lobe = lobe;
    g.neighbours = std::move(nb);
    g.areaPialMm2 = 1000.0 / 3 * id;
    g.areaWhiteMm2 = 0.1 + 0.2 * id;
    const double x = id;
    g.symmetryPial = {{x, -2.5, 1e-10}, {x + 1.0 / 7, -3.25, 4}};
    g.symmetryWhite = {{x, -2.0, 0}};
    return g;
  };
  a.gyri = {gyrus(1, "Frontal_Sup_R", 4, 2102, 1, {2, 3}), gyrus(2, "Frontal_Mid_R", 8, 2202, 1, {1, 3}),
            gyrus(3, "Temporal_Mid_R", 86, 8202, 2, {1, 2})};
  a.gyri[0].ribs = {{{{0, 0, 0}, {1, 1, 1}}, {{0.5, 0.5, 0.5}}, 12.75}, {{}, {}, -3.0 / 11}};
  a.boundaries = {{1, 2, true, 12.5, 10.0 / 3, {{1, 2, 3}, {4, 5, 6}}, {{1.1, 2.2, 3.3}}},
                  {1, 3, false, 5, 2, {}, {}},
                  {2, 3, true, 7.125, 6, {{-70.123456789012345, 8, 9}}, {{7, 8, 9}, {7, 8, 9.5}}}};
  a.nonNeocortexPialMm2 = 1234.5;
  a.nonNeocortexWhiteMm2 = 987.0 / 13;
  return a;
}

Json extraKeys() {
  Json nesting = Json::object(), report = Json::object(), extra = Json::object();
  nesting.set("inside_fraction", 0.999);
  report.set("seconds", 1.5);
  extra.set("nesting", nesting).set("report", report).set("format", "overridden?");
  return extra;
}

void expectSameAnatomy(const GyralAnatomy& x, const GyralAnatomy& y) {
  ASSERT_EQ(x.lobes.size(), y.lobes.size());
  for (size_t i = 0; i < x.lobes.size(); ++i) {
    EXPECT_EQ(x.lobes[i].id, y.lobes[i].id);
    EXPECT_EQ(x.lobes[i].name, y.lobes[i].name);
    EXPECT_EQ(x.lobes[i].group, y.lobes[i].group);
    EXPECT_EQ(x.lobes[i].gyri, y.lobes[i].gyri);
  }
  ASSERT_EQ(x.gyri.size(), y.gyri.size());
  for (size_t i = 0; i < x.gyri.size(); ++i) {
    const Gyrus &g = x.gyri[i], &h = y.gyri[i];
    EXPECT_EQ(g.id, h.id);
    EXPECT_EQ(g.name, h.name);
    EXPECT_EQ(g.atlasIndex, h.atlasIndex);
    EXPECT_EQ(g.atlasCode, h.atlasCode);
    EXPECT_EQ(g.lobe, h.lobe);
    EXPECT_EQ(g.neighbours, h.neighbours);
    EXPECT_EQ(g.areaPialMm2, h.areaPialMm2);  // exact: the writer's numbers read back to the same double
    EXPECT_EQ(g.areaWhiteMm2, h.areaWhiteMm2);
    EXPECT_EQ(g.symmetryPial, h.symmetryPial);
    EXPECT_EQ(g.symmetryWhite, h.symmetryWhite);
    ASSERT_EQ(g.ribs.size(), h.ribs.size());
    for (size_t r = 0; r < g.ribs.size(); ++r) {
      EXPECT_EQ(g.ribs[r].pial, h.ribs[r].pial);
      EXPECT_EQ(g.ribs[r].white, h.ribs[r].white);
      EXPECT_EQ(g.ribs[r].bendDeg, h.ribs[r].bendDeg);
    }
  }
  ASSERT_EQ(x.boundaries.size(), y.boundaries.size());
  for (size_t i = 0; i < x.boundaries.size(); ++i) {
    const SulcalBoundary &b = x.boundaries[i], &c = y.boundaries[i];
    EXPECT_EQ(b.gyrusA, c.gyrusA);
    EXPECT_EQ(b.gyrusB, c.gyrusB);
    EXPECT_EQ(b.onFundus, c.onFundus);
    EXPECT_EQ(b.lengthPialMm, c.lengthPialMm);
    EXPECT_EQ(b.lengthWhiteMm, c.lengthWhiteMm);
    EXPECT_EQ(b.pial, c.pial);
    EXPECT_EQ(b.white, c.white);
  }
  EXPECT_EQ(x.nonNeocortexPialMm2, y.nonNeocortexPialMm2);
  EXPECT_EQ(x.nonNeocortexWhiteMm2, y.nonNeocortexWhiteMm2);
}

std::vector<std::string> keysOf(const Json& object) {
  std::vector<std::string> keys;
  for (const auto& m : object.asObject()) keys.push_back(m.first);
  return keys;
}

TEST(AnatomyJson, RoundTripOfAHandMadeAnatomyIsExact) {
  const GyralAnatomy a = handMadeAnatomy();
  const Json doc = anatomyJson(a, "right", extraKeys());
  for (int indent : {-1, 2}) {
    auto back = parseAnatomyJson(doc.dump(indent));
    ASSERT_TRUE(back) << back.message();
    expectSameAnatomy(a, *back);
    EXPECT_TRUE(back->pialLabels.empty() && back->columnEnds.empty());  // those live in the GIFTI files
  }
}

TEST(AnatomyJson, WritesExactlyTheDocumentedKeys) {
  const Json doc = anatomyJson(handMadeAnatomy(), "left", extraKeys());
  // docs/formats.md "Gyral anatomy"; "format" of `extra` does not replace the document's.
  EXPECT_EQ(keysOf(doc),
            (std::vector<std::string>{"format", "version", "hemisphere", "lobes", "gyri", "sulcal_boundaries",
                                      "non_neocortex", "nesting", "report"}));
  EXPECT_EQ(doc.find("format")->asString(), "brainforest-anatomy");
  EXPECT_EQ(doc.find("version")->asNumber(), 1);
  EXPECT_EQ(doc.find("hemisphere")->asString(), "left");
  EXPECT_EQ(doc.find("nesting")->find("inside_fraction")->asNumber(), 0.999);
  EXPECT_EQ(keysOf((*doc.find("lobes"))[0]), (std::vector<std::string>{"id", "name", "gyri"}));
  const Json& g = (*doc.find("gyri"))[0];
  EXPECT_EQ(keysOf(g), (std::vector<std::string>{"id", "name", "atlas_index", "atlas_code", "lobe",
                                                 "neighbours", "area_mm2", "line_of_symmetry", "ribs"}));
  EXPECT_EQ(keysOf(*g.find("area_mm2")), (std::vector<std::string>{"pial", "white"}));
  EXPECT_EQ(keysOf(*g.find("line_of_symmetry")), (std::vector<std::string>{"pial", "white"}));
  EXPECT_EQ(keysOf((*g.find("ribs"))[0]), (std::vector<std::string>{"pial", "white", "bend_deg"}));
  const Json& b = (*doc.find("sulcal_boundaries"))[0];
  EXPECT_EQ(keysOf(b), (std::vector<std::string>{"gyri", "on_fundus", "length_mm", "pial", "white"}));
  EXPECT_EQ(keysOf(*doc.find("non_neocortex")), (std::vector<std::string>{"area_mm2"}));
  // A polyline is an array of [x, y, z].
  EXPECT_EQ((*b.find("pial")).dump(), "[[1,2,3],[4,5,6]]");
  EXPECT_EQ((*g.find("neighbours")).dump(), "[2,3]");
}

TEST(AnatomyJson, EntriesInAnyOrderAreSortedById) {
  Json doc = anatomyJson(handMadeAnatomy(), "right", Json());
  auto& gyri = doc.find("gyri")->asArray();
  std::swap(gyri[0], gyri[2]);
  auto& lobes = doc.find("lobes")->asArray();
  std::swap(lobes[0], lobes[1]);
  auto back = anatomyFromJson(doc);
  ASSERT_TRUE(back) << back.message();
  expectSameAnatomy(handMadeAnatomy(), *back);
}

TEST(AnatomyJson, ANonFiniteNumberIsWrittenAsNullAndRejected) {
  GyralAnatomy a = handMadeAnatomy();
  a.gyri[1].areaPialMm2 = NAN;
  a.boundaries[2].white[0].y() = INFINITY;
  auto back = parseAnatomyJson(anatomyJson(a, "right", Json()).dump());
  ASSERT_FALSE(back);
  EXPECT_EQ(back.message(), "gyri[1].area_mm2.pial: expected a number, got null");
  a.gyri[1].areaPialMm2 = 1;
  back = parseAnatomyJson(anatomyJson(a, "right", Json()).dump());
  ASSERT_FALSE(back);
  EXPECT_EQ(back.message(), "sulcal_boundaries[2].white[0]: coordinate y is not a finite number");
}

// Each broken case: an edit of the good document and the one-line error it must give.
struct Broken {
  const char* what;
  std::function<void(Json&)> edit;
  std::string message;
};

Json& member(Json& j, const char* key) { return *j.find(key); }
Json& gyrus(Json& d, size_t i) { return member(d, "gyri").asArray()[i]; }
Json& lobe(Json& d, size_t i) { return member(d, "lobes").asArray()[i]; }
Json& boundary(Json& d, size_t i) { return member(d, "sulcal_boundaries").asArray()[i]; }
Json& item(Json& j, size_t i) { return j.asArray()[i]; }
Json ids(std::vector<double> v) { return Json::numbers(v.begin(), v.end()); }

TEST(AnatomyJson, RejectsEachBrokenCaseNamingThePlace) {
  const std::vector<Broken> cases = {
      {"not an object", [](Json& d) { d = Json::array(); }, "document: expected an object, got an array"},
      {"no format", [](Json& d) { d.asObject().erase(d.asObject().begin()); },
       "document: missing \"format\""},
      {"other format", [](Json& d) { d.set("format", "brainforest-contours"); },
       "format: \"brainforest-contours\" is not \"brainforest-anatomy\""},
      {"version 2", [](Json& d) { d.set("version", 2); },
       "version: 2 is not supported (this reader reads version 1)"},
      {"version text", [](Json& d) { d.set("version", "1"); }, "version: expected an integer, got a string"},
      {"hemisphere", [](Json& d) { d.set("hemisphere", "both"); },
       "hemisphere: \"both\" is not \"left\" or \"right\""},
      {"lobes not array", [](Json& d) { d.set("lobes", Json::object()); },
       "lobes: expected an array, got an object"},
      {"no lobes", [](Json& d) { d.set("lobes", Json::array()); },
       "lobes: empty (an anatomy has at least one lobe)"},
      {"no gyri", [](Json& d) { d.set("gyri", Json::array()); },
       "gyri: empty (an anatomy has at least one gyrus)"},
      {"no boundaries key", [](Json& d) { d.asObject().erase(d.asObject().begin() + 5); },
       "document: missing \"sulcal_boundaries\""},
      {"no non_neocortex area", [](Json& d) { d.set("non_neocortex", Json::object()); },
       "non_neocortex: missing \"area_mm2\""},
      {"lobe not object", [](Json& d) { lobe(d, 1) = Json(2); },
       "lobes[1]: expected an object, got a number"},
      {"lobe name", [](Json& d) { lobe(d, 0).set("name", "frontal lobe"); },
       "lobes[0].name: \"frontal lobe\" is not a neocortical lobe group (frontal, insula, limbic, occipital, "
       "parietal, temporal)"},
      {"lobe deep grey", [](Json& d) { lobe(d, 0).set("name", "deep_grey"); },
       "lobes[0].name: \"deep_grey\" is not a neocortical lobe group (frontal, insula, limbic, occipital, "
       "parietal, temporal)"},
      {"empty lobe", [](Json& d) { lobe(d, 1).set("gyri", Json::array()); },
       "lobes[1].gyri: empty (a lobe has at least one gyrus)"},
      {"lobe id repeats", [](Json& d) { lobe(d, 1).set("id", 1); }, "lobes[1].id: 1 repeats lobes[0].id"},
      {"lobe id 0", [](Json& d) { lobe(d, 0).set("id", 0); },
       "lobes[0].id: 0 is not in 1..2 (ids are 1 to the number of lobes)"},
      {"gyrus id out of range", [](Json& d) { gyrus(d, 2).set("id", 7); },
       "gyri[2].id: 7 is not in 1..3 (ids are 1 to the number of gyri)"},
      {"gyrus id fraction", [](Json& d) { gyrus(d, 1).set("id", 1.5); },
       "gyri[1].id: expected an integer, got 1.5"},
      {"gyrus id repeats", [](Json& d) { gyrus(d, 2).set("id", 2); }, "gyri[2].id: 2 repeats gyri[1].id"},
      {"gyrus no name", [](Json& d) { gyrus(d, 0).asObject().erase(gyrus(d, 0).asObject().begin() + 1); },
       "gyri[0]: missing \"name\""},
      {"gyrus empty name", [](Json& d) { gyrus(d, 0).set("name", ""); }, "gyri[0].name: empty"},
      {"gyrus lobe missing", [](Json& d) { gyrus(d, 0).set("lobe", 3); },
       "gyri[0].lobe: lobe 3 does not exist"},
      {"lobe lists a missing gyrus", [](Json& d) { member(lobe(d, 0), "gyri").push(57); },
       "lobes[0].gyri[2]: gyrus 57 does not exist"},
      {"gyrus in two lobes", [](Json& d) { member(lobe(d, 1), "gyri").push(1); },
       "lobes[1].gyri[1]: gyrus 1 is already in lobe 1"},
      {"gyrus listed twice", [](Json& d) { member(lobe(d, 0), "gyri").push(2); },
       "lobes[0].gyri[2]: gyrus 2 is already in lobe 1 (listed twice)"},
      {"gyrus in no lobe", [](Json& d) { lobe(d, 0).set("gyri", ids({1})); },
       "gyri[1]: gyrus 2 is in no lobe's \"gyri\" (lobe 1 does not list it)"},
      {"gyrus listed by another lobe", [](Json& d) { gyrus(d, 2).set("lobe", 1).set("atlas_code", 2302); },
       "lobes[1].gyri[0]: gyrus 3 names lobe 1, not lobe 2"},
      {"atlas code of another lobe group", [](Json& d) { gyrus(d, 2).set("atlas_code", 6202); },
       "gyri[2].atlas_code: 6202 is of AAL lobe group 6, but its lobe 2 is temporal (group 8)"},
      {"neighbour missing",
       [](Json& d) {
         gyrus(d, 0).set("neighbours", ids({2, 57}));
       },
       "gyri[0].neighbours[1]: gyrus 57 does not exist"},
      {"neighbour itself",
       [](Json& d) {
         gyrus(d, 0).set("neighbours", ids({1, 2, 3}));
       },
       "gyri[0].neighbours[0]: gyrus 1 is the gyrus itself"},
      {"neighbours descending",
       [](Json& d) {
         gyrus(d, 0).set("neighbours", ids({3, 2}));
       },
       "gyri[0].neighbours[1]: 2 after 3 (neighbours are ascending, without repeats)"},
      {"neighbours not symmetric", [](Json& d) { gyrus(d, 0).set("neighbours", ids({2})); },
       "gyri[2].neighbours[0]: gyrus 1 does not list gyrus 3 among its neighbours"},
      {"neighbours not an array", [](Json& d) { gyrus(d, 1).set("neighbours", "1 3"); },
       "gyri[1].neighbours: expected an array, got a string"},
      {"negative area", [](Json& d) { member(gyrus(d, 1), "area_mm2").set("white", -1); },
       "gyri[1].area_mm2.white: -1 is not a finite number >= 0"},
      {"point of two",
       [](Json& d) {
         item(member(member(gyrus(d, 0), "line_of_symmetry"), "pial"), 0) = ids({1, 2});
       },
       "gyri[0].line_of_symmetry.pial[0]: expected [x, y, z], got an array of 2"},
      {"point not array",
       [](Json& d) { item(member(member(gyrus(d, 0), "line_of_symmetry"), "white"), 0) = Json(1); },
       "gyri[0].line_of_symmetry.white[0]: expected [x, y, z], got a number"},
      {"coordinate text",
       [](Json& d) {
         item(member(member(gyrus(d, 0), "line_of_symmetry"), "pial"), 1) =
             Json(Json::Array{Json(0), Json("a"), Json(0)});
       },
       "gyri[0].line_of_symmetry.pial[1]: coordinate y is not a finite number"},
      {"rib bend", [](Json& d) { item(member(gyrus(d, 0), "ribs"), 1).set("bend_deg", "x"); },
       "gyri[0].ribs[1].bend_deg: expected a number, got a string"},
      {"rib no white",
       [](Json& d) {
         auto& rib = item(member(gyrus(d, 0), "ribs"), 0).asObject();
         rib.erase(rib.begin() + 1);
       },
       "gyri[0].ribs[0]: missing \"white\""},
      {"boundary order",
       [](Json& d) {
         boundary(d, 0).set("gyri", ids({2, 1}));
       },
       "sulcal_boundaries[0].gyri: [2, 1]: expected a < b"},
      {"boundary of three",
       [](Json& d) {
         boundary(d, 0).set("gyri", ids({1, 2, 3}));
       },
       "sulcal_boundaries[0].gyri: expected [a, b], got 3 ids"},
      {"boundary gyrus missing",
       [](Json& d) {
         boundary(d, 1).set("gyri", ids({1, 9}));
       },
       "sulcal_boundaries[1].gyri: gyrus 9 does not exist"},
      {"boundary repeated",
       [](Json& d) {
         Json copy = boundary(d, 2);
         member(d, "sulcal_boundaries").push(copy);
       },
       "sulcal_boundaries[3].gyri: gyri 2 and 3 already have sulcal_boundaries[2]"},
      {"boundary missing", [](Json& d) { member(d, "sulcal_boundaries").asArray().pop_back(); },
       "sulcal_boundaries: gyri 2 and 3 are neighbours but have no entry"},
      {"boundary of non-neighbours",
       [](Json& d) {
         gyrus(d, 0).set("neighbours", ids({2}));
         gyrus(d, 2).set("neighbours", ids({2}));
       },
       "sulcal_boundaries[1].gyri: gyri 1 and 3 are not neighbours"},
      {"on_fundus number", [](Json& d) { boundary(d, 0).set("on_fundus", 1); },
       "sulcal_boundaries[0].on_fundus: expected true or false, got a number"},
      {"length missing white", [](Json& d) { member(boundary(d, 1), "length_mm").asObject().pop_back(); },
       "sulcal_boundaries[1].length_mm: missing \"white\""},
      {"boundary polyline not array", [](Json& d) { boundary(d, 2).set("white", Json::object()); },
       "sulcal_boundaries[2].white: expected an array, got an object"},
  };
  for (const Broken& c : cases) {
    Json doc = anatomyJson(handMadeAnatomy(), "right", Json());
    c.edit(doc);
    // Through the text, as a file is read.
    auto r = parseAnatomyJson(doc.dump());
    ASSERT_FALSE(r) << c.what;
    EXPECT_EQ(r.message(), c.message) << c.what;
  }
  auto r = parseAnatomyJson("{\"format\": \"brainforest-anatomy\",");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.message(), "line 1, column 34: expected a string key in object");
}

// ---------------------------------------------------------------- GIFTI

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::string runShell(const std::string& cmd, const std::filesystem::path& out) {
  const int rc = std::system((cmd + " > " + q(out) + " 2>&1").c_str());
  std::string text = test::slurp(out);
  return rc == 0 ? text : "FAILED (" + std::to_string(rc) + "): " + text;
}

std::string write(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

// A GIFTI label file written by hand (the format's XML, not libgiftiio's writer).
std::string asciiLabelGifti(const std::string& table, const std::string& data, int n,
                            const char* type = "NIFTI_TYPE_INT32",
                            const char* intent = "NIFTI_INTENT_LABEL") {
  return std::string(
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<GIFTI Version=\"1.0\" "
             "NumberOfDataArrays=\"1\">\n") +
         "<LabelTable>" + table + "</LabelTable>\n<DataArray Intent=\"" + intent + "\" DataType=\"" + type +
         "\" ArrayIndexingOrder=\"RowMajorOrder\" Dimensionality=\"1\" Dim0=\"" + std::to_string(n) +
         "\" Encoding=\"ASCII\" Endian=\"LittleEndian\" ExternalFileName=\"\" "
         "ExternalFileOffset=\"\">\n<Data>" +
         data + "</Data>\n</DataArray>\n</GIFTI>\n";
}

std::string labelEntry(int key, const char* name) {
  return "<Label Key=\"" + std::to_string(key) +
         "\" Red=\"1\" Green=\"0\" Blue=\"0.5\" Alpha=\"1\"><![CDATA[" + name + "]]></Label>";
}

// 1000 vertices: key 0 on every 7th, else 1 + (v mod 5); gyri 1..5 of the hand-made anatomy and two more.
std::vector<int> patternKeys() {
  std::vector<int> keys(1000);
  for (int v = 0; v < 1000; ++v) keys[v] = v % 7 == 0 ? 0 : 1 + v % 5;
  return keys;
}

std::vector<io::GiftiLabel> patternTable() {
  GyralAnatomy a = handMadeAnatomy();
  Gyrus g4 = a.gyri[2], g5 = a.gyri[2];
  g4.id = 4, g4.name = "Temporal_Inf_R";
  g5.id = 5, g5.name = "Temporal_Pole_Mid_R";
  a.gyri.push_back(g4);
  a.gyri.push_back(g5);
  return io::gyralLabelTable(a);
}

TEST(GiftiLabels, ColoursAreStableDistinctAndKeyZeroIsGrey) {
  const io::GiftiLabel zero = io::labelWithColour(0, "non-neocortex");
  EXPECT_EQ(zero.name, "non-neocortex");
  EXPECT_FLOAT_EQ(zero.rgba[0], 0.6f);
  EXPECT_FLOAT_EQ(zero.rgba[1], 0.6f);
  EXPECT_FLOAT_EQ(zero.rgba[2], 0.6f);
  EXPECT_FLOAT_EQ(zero.rgba[3], 1.0f);
  // Key 1: hue 137.508 degrees (green, a little toward cyan), saturation 0.7, value 0.75 (1 mod 4).
  const io::GiftiLabel one = io::labelWithColour(1, "x");
  const double r = one.rgba[0], g = one.rgba[1], b = one.rgba[2];
  EXPECT_NEAR(g, 0.75, 1e-6);        // the largest component is the value
  EXPECT_NEAR(r, 0.75 * 0.3, 1e-6);  // the smallest is value (1 - saturation)
  EXPECT_NEAR(120 + 60 * (b - r) / (g - r), 137.50776, 1e-4);
  double closest = INFINITY;
  for (int i = 0; i <= 45; ++i)
    for (int j = i + 1; j <= 45; ++j) {
      const io::GiftiLabel x = io::labelWithColour(i, ""), y = io::labelWithColour(j, "");
      closest = std::min<double>(
          closest, std::hypot(x.rgba[0] - y.rgba[0], x.rgba[1] - y.rgba[1], x.rgba[2] - y.rgba[2]));
    }
  EXPECT_GT(closest, 0.1);
  const io::GiftiLabel again = io::labelWithColour(1, "y");
  EXPECT_EQ(std::vector<float>(one.rgba, one.rgba + 4), std::vector<float>(again.rgba, again.rgba + 4));
}

TEST(GiftiLabels, RoundTripAndTheWrittenXml) {
  const auto dir = test::scratchDir("gifti_labels_round_trip");
  const std::string path = (dir / "pial.gyri.label.gii").string();
  const auto keys = patternKeys();
  const auto table = patternTable();
  ASSERT_EQ(table.size(), 6u);
  EXPECT_EQ(table[0].name, "non-neocortex");
  EXPECT_EQ(table[3].name, "Temporal_Mid_R");
  ASSERT_TRUE(io::writeGiftiLabels(path, keys, table));
  auto back = io::readGiftiLabels(path);
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->keys, keys);
  ASSERT_EQ(back->table.size(), table.size());
  for (size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(back->table[i].key, table[i].key);
    EXPECT_EQ(back->table[i].name, table[i].name);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(back->table[i].rgba[c], table[i].rgba[c], 1e-6);
  }
  const std::string xml = test::slurp(path);
  EXPECT_NE(xml.find("Intent=\"NIFTI_INTENT_LABEL\""), std::string::npos);
  EXPECT_NE(xml.find("DataType=\"NIFTI_TYPE_INT32\""), std::string::npos);
  EXPECT_NE(xml.find("<![CDATA[pial.gyri]]>"), std::string::npos);  // the map's name
  EXPECT_NE(xml.find("<![CDATA[Temporal_Mid_R]]>"), std::string::npos);
  // The reader takes a label array as metrics never.
  auto asMetrics = io::readGiftiMetrics(path);
  ASSERT_FALSE(asMetrics);
  EXPECT_EQ(asMetrics.message(), path + ": no metric data array (a label file?)");
}

TEST(GiftiLabels, WorkbenchReadsTheKeysNamesAndColours) {
  if (std::system("command -v wb_command > /dev/null 2>&1") != 0) GTEST_SKIP() << "wb_command not installed";
  const auto dir = test::scratchDir("gifti_labels_workbench");
  const auto path = dir / "white.gyri.label.gii";
  const auto table = patternTable();
  ASSERT_TRUE(io::writeGiftiLabels(path.string(), patternKeys(), table, "CortexRight"));
  const std::string info = runShell("wb_command -file-information " + q(path), dir / "info.txt");
  EXPECT_NE(info.find("Structure:              CortexRight"), std::string::npos) << info;
  EXPECT_NE(info.find("Number of Vertices:"), std::string::npos) << info;
  EXPECT_NE(info.find("1000"), std::string::npos) << info;
  EXPECT_NE(info.find("white.gyri"), std::string::npos) << info;  // the map name
  for (const auto& l : table) EXPECT_NE(info.find(l.name), std::string::npos) << l.name << "\n" << info;
  // -label-export-table: per label a name line, then "key red green blue alpha" in 0..255.
  const std::string exported =
      runShell("wb_command -label-export-table " + q(path) + " " + q(dir / "table.txt"), dir / "export.txt");
  ASSERT_EQ(exported.rfind("FAILED", 0), std::string::npos) << exported;
  std::istringstream in(test::slurp(dir / "table.txt"));
  std::map<int, std::pair<std::string, std::vector<int>>> read;
  std::string name;
  while (std::getline(in, name)) {
    int key, rgba[4];
    in >> key >> rgba[0] >> rgba[1] >> rgba[2] >> rgba[3];
    in.ignore(1 << 20, '\n');
    read[key] = {name, {rgba[0], rgba[1], rgba[2], rgba[3]}};
  }
  ASSERT_EQ(read.size(), table.size()) << test::slurp(dir / "table.txt");
  for (const auto& l : table) {
    ASSERT_TRUE(read.count(l.key)) << l.key;
    EXPECT_EQ(read[l.key].first, l.name);
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(read[l.key].second[c], l.rgba[c] * 255, 1.0) << l.name << " " << c;
  }
}

TEST(GiftiLabels, NibabelReadsOursAndWeReadNibabels) {
  if (std::system("/usr/bin/python3 -c 'import nibabel' > /dev/null 2>&1") != 0) GTEST_SKIP() << "no nibabel";
  const auto dir = test::scratchDir("gifti_labels_nibabel");
  const auto ours = dir / "ours.label.gii", theirs = dir / "theirs.label.gii";
  const auto keys = patternKeys();
  ASSERT_TRUE(io::writeGiftiLabels(ours.string(), keys, patternTable()));
  // nibabel: per label "key name count", and a file of its own (keys v mod 3, labels 0..2 with colours).
  const std::string script =
      "import sys, nibabel as nb, numpy as np\n"
      "g = nb.load(sys.argv[1]); d = g.darrays[0]\n"
      "assert d.intent == nb.nifti1.intent_codes['NIFTI_INTENT_LABEL'], d.intent\n"
      "assert d.data.dtype == np.int32, d.data.dtype\n"
      "for k, name in g.labeltable.get_labels_as_dict().items(): print(k, name, int((d.data == k).sum()))\n"
      "lt = nb.gifti.GiftiLabelTable()\n"
      "for k, name, rgba in [(0, 'zero', (0.5, 0.5, 0.5, 1)), (1, 'Precentral_R', (1, 0, 0, 1)), (2, 'b c', "
      "(0, 0.25, 1, 1))]:\n"
      "    l = nb.gifti.GiftiLabel(k, *rgba); l.label = name; lt.labels.append(l)\n"
      "out = nb.gifti.GiftiImage(labeltable=lt)\n"
      "out.add_gifti_data_array(nb.gifti.GiftiDataArray(np.arange(10, dtype=np.int32) % 3, "
      "intent='NIFTI_INTENT_LABEL', datatype='NIFTI_TYPE_INT32'))\n"
      "nb.save(out, sys.argv[2])\n";
  write(dir / "peer.py", script);
  const std::string text =
      runShell("/usr/bin/python3 " + q(dir / "peer.py") + " " + q(ours) + " " + q(theirs), dir / "peer.txt");
  std::map<int, size_t> count;
  for (int k : keys) ++count[k];
  std::string expected;
  for (const auto& l : patternTable())
    expected += std::to_string(l.key) + " " + l.name + " " + std::to_string(count[l.key]) + "\n";
  EXPECT_EQ(text, expected);
  auto back = io::readGiftiLabels(theirs.string());
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->keys, (std::vector<int>{0, 1, 2, 0, 1, 2, 0, 1, 2, 0}));
  ASSERT_EQ(back->table.size(), 3u);
  EXPECT_EQ(back->table[1].name, "Precentral_R");
  EXPECT_EQ(back->table[2].name, "b c");
  EXPECT_FLOAT_EQ(back->table[2].rgba[1], 0.25f);
  EXPECT_FLOAT_EQ(back->table[1].rgba[0], 1.0f);
}

TEST(GiftiLabels, TheWriterRefusesBadInputAndLeavesTheOldFile) {
  const auto dir = test::scratchDir("gifti_labels_bad_write");
  const std::string path = (dir / "x.label.gii").string();
  write(path, "old");
  auto table = patternTable();
  auto expectFail = [&](const Status& s, const std::string& message) {
    ASSERT_FALSE(s) << message;
    EXPECT_EQ(s.message(), message);
    EXPECT_EQ(test::slurp(path), "old");
  };
  expectFail(io::writeGiftiLabels(path, {}, table), path + ": no vertices to label");
  expectFail(io::writeGiftiLabels(path, {0, 1}, {}), path + ": empty label table");
  expectFail(io::writeGiftiLabels(path, {0, 1, 6}, table),
             path + ": vertex 2: key 6 is not in the label table");
  auto repeated = table;
  repeated[4].key = 2;
  expectFail(io::writeGiftiLabels(path, {0}, repeated),
             path + ": label table entry 4 (key 2): key repeats an earlier entry");
  auto bright = table;
  bright[1].rgba[2] = 1.5f;
  expectFail(io::writeGiftiLabels(path, {0}, bright),
             path + ": label table entry 1 (key 1): colour component 1.500000 is not in [0, 1]");
  auto cdata = table;
  cdata[2].name = "a]]>b";
  expectFail(io::writeGiftiLabels(path, {0}, cdata),
             path + ": label table entry 2 (key 2): name contains \"]]>\"");
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename(), "x.label.gii") << "left behind: " << e.path();
}

TEST(GiftiLabels, TheReaderRejectsMalformedFilesNamingThem) {
  const auto dir = test::scratchDir("gifti_labels_bad_read");
  auto expectFail = [](const std::string& path, const std::string& problem) {
    auto r = io::readGiftiLabels(path);
    ASSERT_FALSE(r) << problem;
    EXPECT_EQ(r.message(), path + ": " + problem);
  };
  const std::string table = labelEntry(0, "zero") + labelEntry(1, "one");
  // The hand-written form reads.
  auto good = io::readGiftiLabels(write(dir / "good.label.gii", asciiLabelGifti(table, "0 1 1 0", 4)));
  ASSERT_TRUE(good) << good.message();
  EXPECT_EQ(good->keys, (std::vector<int>{0, 1, 1, 0}));
  EXPECT_FLOAT_EQ(good->table[1].rgba[2], 0.5f);
  expectFail(write(dir / "a.label.gii", asciiLabelGifti(table, "0 1 9 0", 4)),
             "vertex 2: key 9 is not in the label table");
  expectFail(write(dir / "b.label.gii", asciiLabelGifti(table + labelEntry(1, "again"), "0 1 1 0", 4)),
             "label table entry 2 (key 1): key repeats an earlier entry");
  expectFail(write(dir / "c.label.gii", asciiLabelGifti("", "0 0 0 0", 4)),
             "no label table (or an empty one)");
  expectFail(write(dir / "d.label.gii", asciiLabelGifti(table, "0 1 1 0", 4, "NIFTI_TYPE_FLOAT32")),
             "label data type 16 is not int32");
  expectFail(write(dir / "e.label.gii",
                   asciiLabelGifti(table, "0 1 1 0", 4, "NIFTI_TYPE_INT32", "NIFTI_INTENT_NONE")),
             "no NIFTI_INTENT_LABEL data array (not a label file)");
  expectFail(write(dir / "f.label.gii", "<GIFTI"), "line 1: tag <GIFTI is never closed by '>'");
  const std::string missing = (dir / "missing.label.gii").string();
  auto r = io::readGiftiLabels(missing);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.message().rfind(missing + ": cannot open", 0), 0u) << r.message();
  // Two label arrays.
  std::string two = asciiLabelGifti(table, "0 1 1 0", 4);
  const size_t start = two.find("<DataArray"), end = two.find("</DataArray>") + 12;
  two.insert(end, "\n" + two.substr(start, end - start));
  two.replace(two.find("NumberOfDataArrays=\"1\""), 22, "NumberOfDataArrays=\"2\"");
  expectFail(write(dir / "g.label.gii", two), "more than one NIFTI_INTENT_LABEL data array (expected one)");
}

TEST(GiftiMetrics, ReadsTheNamedArraysWriteGiftiMetricsWrites) {
  const auto dir = test::scratchDir("gifti_metrics_read");
  const std::string path = (dir / "white.columns.func.gii").string();
  const std::vector<double> x = {0.5, -1.25, 1e-3, 70.5}, y = {1, 2, 3, 4}, z = {-0.1f, 0.2f, 1e6, 0};
  ASSERT_TRUE(io::writeGiftiMetrics(path, {{"x", x}, {"y", y}, {"z", z}}));
  auto back = io::readGiftiMetrics(path);
  ASSERT_TRUE(back) << back.message();
  ASSERT_EQ(back->size(), 3u);
  EXPECT_EQ((*back)[0].name, "x");
  EXPECT_EQ((*back)[2].name, "z");
  for (size_t v = 0; v < 4; ++v) {
    EXPECT_EQ((*back)[0].values[v], static_cast<float>(x[v]));  // float32 on disk
    EXPECT_EQ((*back)[1].values[v], y[v]);
    EXPECT_EQ((*back)[2].values[v], static_cast<float>(z[v]));
  }
  // A metric file with arrays of different lengths, by hand.
  const std::string da =
      "<DataArray Intent=\"NIFTI_INTENT_NONE\" DataType=\"NIFTI_TYPE_FLOAT32\" "
      "ArrayIndexingOrder=\"RowMajorOrder\" Dimensionality=\"1\" Dim0=\"%N\" Encoding=\"ASCII\" "
      "Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\"><Data>%D</Data></DataArray>\n";
  auto array = [&](const char* n, const char* d) {
    std::string s = da;
    s.replace(s.find("%N"), 2, n);
    s.replace(s.find("%D"), 2, d);
    return s;
  };
  const std::string uneven = write(
      dir / "uneven.func.gii", "<?xml version=\"1.0\"?>\n<GIFTI Version=\"1.0\" NumberOfDataArrays=\"2\">\n" +
                                   array("3", "1 2 3") + array("2", "1 2") + "</GIFTI>\n");
  auto r = io::readGiftiMetrics(uneven);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.message(), uneven + ": data array 1: 2 values, array \"\" has 3");
}

// ---------------------------------------------------------------- inspect

TEST(InspectAnatomy, SummarizesAnatomyJsonAndRejectsABrokenOne) {
  const auto dir = test::scratchDir("inspect_anatomy");
  const std::string good =
      write(dir / "anatomy.json", anatomyJson(handMadeAnatomy(), "right", extraKeys()).dump(2));
  test::CliRun run = test::runCli("inspect " + q(good), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  auto s = parseJson(run.out);
  ASSERT_TRUE(s) << run.out;
  EXPECT_EQ(s->find("kind")->asString(), "anatomy");
  EXPECT_TRUE(s->find("valid")->asBool());
  EXPECT_EQ(s->find("hemisphere")->asString(), "right");
  EXPECT_EQ(s->find("gyri")->asNumber(), 3);
  EXPECT_EQ(s->find("ribs")->asNumber(), 2);
  EXPECT_EQ(s->find("boundaries")->asNumber(), 3);
  EXPECT_EQ(s->find("boundaries_on_fundus")->asNumber(), 2);
  const Json& lobes = *s->find("lobes");
  ASSERT_EQ(lobes.size(), 2u);
  EXPECT_EQ(lobes[0].find("name")->asString(), "frontal");
  EXPECT_EQ(lobes[0].find("gyri")->asNumber(), 2);
  EXPECT_EQ(lobes[1].find("gyri")->asNumber(), 1);
  // Boundary lengths pial 12.5, 5, 7.125 (on a fundus: the 1st and 3rd); white 10/3, 2, 6.
  EXPECT_DOUBLE_EQ(s->find("fundus_length_fraction")->find("pial")->asNumber(), 19.625 / 24.625);
  EXPECT_DOUBLE_EQ(s->find("fundus_length_fraction")->find("white")->asNumber(),
                   (10.0 / 3 + 6) / (10.0 / 3 + 8));
  EXPECT_DOUBLE_EQ(s->find("border_length_mm")->find("white")->asNumber(), 10.0 / 3 + 8);
  EXPECT_DOUBLE_EQ(s->find("neocortex_area_mm2")->find("pial")->asNumber(), 2000.0);
  EXPECT_DOUBLE_EQ(s->find("non_neocortex_area_mm2")->find("white")->asNumber(), 987.0 / 13);

  GyralAnatomy a = handMadeAnatomy();
  a.boundaries[0].onFundus = false;
  a.gyri[0].neighbours = {2, 3, 57};
  const std::string bad = write(dir / "bad.json", anatomyJson(a, "right", Json()).dump());
  run = test::runCli("inspect " + q(bad), dir);
  EXPECT_NE(run.code, 0);
  EXPECT_EQ(run.out, "");
  EXPECT_NE(run.err.find(bad + ": invalid anatomy: gyri[0].neighbours[2]: gyrus 57 does not exist"),
            std::string::npos)
      << run.err;
}

TEST(InspectAnatomy, SummarizesLabelFilesAndRejectsABrokenOne) {
  const auto dir = test::scratchDir("inspect_labels");
  const auto path = dir / "pial.gyri.label.gii";
  const auto keys = patternKeys();
  auto table = patternTable();
  table.push_back(io::labelWithColour(9, "Unused_R"));  // listed, on no vertex
  ASSERT_TRUE(io::writeGiftiLabels(path.string(), keys, table));
  test::CliRun run = test::runCli("inspect " + q(path), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  auto s = parseJson(run.out);
  ASSERT_TRUE(s) << run.out;
  EXPECT_EQ(s->find("kind")->asString(), "labels");
  EXPECT_EQ(s->find("vertices")->asNumber(), 1000);
  EXPECT_EQ(s->find("keys_used")->asNumber(), 6);
  const Json& labels = *s->find("labels");
  ASSERT_EQ(labels.size(), 7u);
  EXPECT_EQ(labels[6].find("name")->asString(), "Unused_R");
  EXPECT_EQ(labels[6].find("vertices")->asNumber(), 0);
  // Key 0 on v = 0, 7, ..., 994: 143 vertices; key k > 0 on the others with v mod 5 = k - 1.
  EXPECT_EQ(labels[0].find("name")->asString(), "non-neocortex");
  EXPECT_EQ(labels[0].find("vertices")->asNumber(), 143);
  size_t k3 = 0;
  for (int v = 0; v < 1000; ++v) k3 += v % 7 != 0 && v % 5 == 2;
  EXPECT_EQ(labels[3].find("key")->asNumber(), 3);
  EXPECT_EQ(labels[3].find("name")->asString(), "Temporal_Mid_R");
  EXPECT_EQ(labels[3].find("vertices")->asNumber(), k3);

  const std::string bad = write(dir / "bad.label.gii", asciiLabelGifti(labelEntry(0, "zero"), "0 0 3", 3));
  run = test::runCli("inspect " + q(bad), dir);
  EXPECT_NE(run.code, 0);
  EXPECT_NE(run.err.find(bad + ": vertex 2: key 3 is not in the label table"), std::string::npos) << run.err;

  const auto metric = dir / "white.columns.func.gii";
  ASSERT_TRUE(
      io::writeGiftiMetrics(metric.string(), {{"x", {1, 2, -3}}, {"y", {0, 0, 0}}, {"z", {5, 5, 5}}}));
  run = test::runCli("inspect " + q(metric), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  s = parseJson(run.out);
  ASSERT_TRUE(s) << run.out;
  EXPECT_EQ(s->find("kind")->asString(), "metrics");
  EXPECT_EQ(s->find("vertices")->asNumber(), 3);
  EXPECT_EQ((*s->find("arrays"))[0].find("min")->asNumber(), -3);
  EXPECT_EQ((*s->find("arrays"))[2].find("name")->asString(), "z");
}

}  // namespace
