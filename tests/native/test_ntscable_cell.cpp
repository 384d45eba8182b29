// neurons/ntscable_cell on Debian's pyramid.nrn against tools/nrn_to_swc.py (NEURON's own sections, through
// python3-neuron): the same SWC point for point (ids, types, parents, positions and radii bit for bit), so
// that `brainforest build` places the converter's cell without Python.  And on a small ntscable file written
// here: the tree it describes, and each refused input (one line naming the file and the problem).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.h"
#include "io/file_io.h"
#include "neurons/ntscable_cell.h"
#include "neurons/swc.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

const char* kPyramid = "/usr/share/nrn/demo/pyramid.nrn";

TEST(NtscableCell, PyramidIsNrnToSwcsCellPointForPoint) {
  if (!fs::exists(kPyramid))
    GTEST_SKIP() << "Debian's neuron package missing (tools/install_deps.sh installs it)";
  auto text = io::readTextFile(kPyramid);
  ASSERT_TRUE(text.isOk());
  auto cell = parseNtscableCell(*text, kPyramid, "dendrite_1");
  ASSERT_TRUE(cell.isOk()) << cell.message();
  ASSERT_EQ(cell->cells.size(), 1u);
  const SwcCell& c = cell->cells[0];
  EXPECT_EQ(c.points.size(), 2116u) << "NEURON's sum of n3d";
  size_t apical = 0;
  for (const SwcPoint& p : c.points) apical += p.type == kSwcApical;
  EXPECT_GT(apical, 500u);
  // The SWC written and read back is a valid template cell.
  EXPECT_TRUE(parseSwcCell(writeSwc(*cell), "pyramid.swc").isOk());
  if (std::system("/usr/bin/python3 -c 'import neuron' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-neuron missing: the converter's peer not run";
  const fs::path dir = test::scratchDir("ntscable_pyramid");
  const std::string swc = (dir / "pyramid.swc").string();
  const std::string convert = std::string("/usr/bin/python3 ") + BF_SOURCE_DIR +
                              "/tools/nrn_to_swc.py --apical dendrite_1 " + kPyramid + " " + swc +
                              " > /dev/null 2>&1";
  ASSERT_EQ(std::system(convert.c_str()), 0);
  auto peer = parseSwcCell(test::slurp(swc), swc);
  ASSERT_TRUE(peer.isOk()) << peer.message();
  const SwcCell& q = peer->cells[0];
  ASSERT_EQ(c.points.size(), q.points.size());
  size_t differ = 0;
  for (size_t i = 0; i < c.points.size(); ++i) {
    const SwcPoint &a = c.points[i], &b = q.points[i];
    if (a.id != b.id || a.type != b.type || a.parent != b.parent || a.position != b.position ||
        a.radius != b.radius) {
      if (++differ <= 3)
        ADD_FAILURE() << "point " << i + 1 << ": (" << a.type << " " << a.position.transpose() << " "
                      << a.radius << " parent " << a.parent << ") vs the converter's (" << b.type << " "
                      << b.position.transpose() << " " << b.radius << " parent " << b.parent << ")";
    }
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(cableLength(c), cableLength(q));
  std::printf("pyramid.nrn without NEURON: %zu points, %zu apical, cable %.6f um, equal to nrn_to_swc.py's\n",
              c.points.size(), apical, cableLength(c));
}

// A soma of 3 points; dendrite_1[0..2] (1 and 2 on 0's end), dendrite_2[0]; `connections` replaces the
// CONNECTIONS part.
std::string smallCell(const std::string& connections = "0 1\n0 1\n", const std::string& extraNeurite = "") {
  return "/* translated by ntscable */\n"
         "create    soma,\\\n          dendrite_1[3],\\\n          dendrite_2[1]\n"
         "proc chkspine() {\n    if($4 < 0) { nspine = nspine + 1 }\n    pt3dadd($1,$2,$3,abs($4))\n}\n"
         "proc geometry() { local i, j\n"
         "    soma {\n        nseg = 1\n        pt3dclear()\n        for j = 1, fscan() {\n"
         "            chkspine(fscan(),fscan(),fscan(),fscan())\n        }\n    }\n"
         "    soma connect dendrite_1[0] (0), 0.5\n    soma connect dendrite_2[0] (0), 0.5\n"
         "    for i = 0,2 {\n        dendrite_1[i] {\n            nseg = fscan()\n        }\n    }\n"
         "    for i = 0,0 {\n        dendrite_2[i] {\n            nseg = fscan()\n        }\n    }\n"
         "    for i = 1,2 {\n        dendrite_1[fscan()] connect dendrite_1[i] (0), fscan()\n    }\n"
         "    for i = 1,0 {\n        dendrite_2[fscan()] connect dendrite_2[i] (0), fscan()\n    }\n"
         "}\ngeometry()\n\nSOMA COORDINATES AND DIAMETERS:\n\n    3\n   -5 0 0 10\n    0 0 0 12\n    5 0 0 "
         "10\n\n"
         "NEURITE COORDINATES AND DIAMETERS:\n\n"
         "    1 2\n 0 0 0 2\n 0 10 0 2\n"
         "    1 2\n 0 10 0 1\n -5 20 0 -1\n"
         "    1 2\n 0 10 0 1\n 5 20 0 1\n" +
         extraNeurite +
         "    1 2\n 0 0 0 1.5\n 0 -8 0 1.5\n\n"
         "CONNECTIONS:\n\n" +
         connections +
         "\n/*----*/\nproc geometry() {\n    printf(\"You must re-read the entire geometry\")\n}\n";
}

TEST(NtscableCell, SmallCellGivesItsTreeInNeuronsOrder) {
  auto cell = parseNtscableCell(smallCell(), "small.hoc", "dendrite_1");
  ASSERT_TRUE(cell.isOk()) << cell.message();
  const SwcCell& c = cell->cells[0];
  ASSERT_EQ(c.points.size(), 11u);
  // Root: the soma's middle point; its two chains; then dendrite_2 (connected last: NEURON lists it first),
  // then dendrite_1[0], its children [2] then [1] (latest connected first), each hanging from [0]'s end.
  EXPECT_EQ(c.points[0].position, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(c.points[0].radius, 6);
  EXPECT_EQ(c.points[0].type, kSwcSoma);
  EXPECT_EQ(c.points[1].position.x(), -5);
  EXPECT_EQ(c.points[2].position.x(), 5);
  EXPECT_EQ(c.points[2].parent, 0);
  EXPECT_EQ(c.points[3].type, kSwcBasal);  // dendrite_2
  EXPECT_EQ(c.points[3].parent, 0);
  EXPECT_EQ(c.points[4].position.y(), -8);
  EXPECT_EQ(c.points[5].type, kSwcApical);  // dendrite_1[0]
  EXPECT_EQ(c.points[5].parent, 0);
  EXPECT_EQ(c.points[7].position, Eigen::Vector3d(0, 10, 0));  // dendrite_1[2]'s first point
  EXPECT_EQ(c.points[7].parent, 6);                            // [0]'s end (x = 1)
  EXPECT_EQ(c.points[8].position.x(), 5);
  EXPECT_EQ(c.points[9].parent, 6);  // dendrite_1[1]
  EXPECT_EQ(c.points[10].radius, 0.5) << "a negative diameter (ntscable's spine mark) is taken absolute";
  EXPECT_NEAR(cableLength(c), 5 + 5 + 8 + 10 + 2 * std::sqrt(125.0), 1e-12) << "zero-length joins kept";
  // Without the apical tree named, every neurite is basal.
  auto basal = parseNtscableCell(smallCell(), "small.hoc", "");
  ASSERT_TRUE(basal.isOk());
  for (size_t i = 3; i < basal->cells[0].points.size(); ++i)
    EXPECT_EQ(basal->cells[0].points[i].type, kSwcBasal);
}

TEST(NtscableCell, RefusesWhatIsNotNtscablesLayoutWithOneLine) {
  struct Case {
    std::string text, expected;
  };
  std::string noPt3d = smallCell();
  noPt3d.replace(noPt3d.find("pt3dadd"), 7, "pt3dxxx");
  std::string reordered = smallCell();
  reordered.replace(reordered.find("dendrite_1[i] {"), 15, "dendrite_3[i] {");
  std::string unconnected = smallCell();
  unconnected.replace(unconnected.find("    soma connect dendrite_2[0] (0), 0.5\n"), 40, "");
  const Case cases[] = {
      {"create soma\nsoma { pt3dadd(1,2,3,4) }\n", "not ntscable's NEURON form (expected its data parts"},
      {noPt3d, "no pt3dadd($1,$2,$3,abs($4))"},
      {reordered, "do not follow the create statement's trees in order"},
      {unconnected, "dendrite_2[0] is not connected to the soma"},
      {smallCell("0 1\n"), "CONNECTIONS: a number is missing at its end"},
      {smallCell("0 1\n0 1\n7\n"), "numbers left over after the last connection"},
      {smallCell("0 1\n3 1\n"), "expected an integer in 0..2, got 3"},
      {smallCell("0 1\n2 1\n"), "dendrite_1[2]: parent 2"},
      {smallCell("2 1\n1 1\n"), "2 section(s) not connected to the soma (a cycle in CONNECTIONS:)"},
      {smallCell("0 1\n0 1.5\n"), "(expected another section, at 0..1)"},
      {smallCell("0 1\n0 1\n", "    1 x\n"), "expected a number, got 'x'"},
  };
  for (const Case& c : cases) {
    auto r = parseNtscableCell(c.text, "bad.hoc", "dendrite_1");
    ASSERT_FALSE(r.isOk()) << c.expected;
    EXPECT_EQ(r.message().rfind("bad.hoc: ", 0), 0u) << r.message();
    EXPECT_NE(r.message().find(c.expected), std::string::npos) << r.message();
    EXPECT_EQ(r.message().find('\n'), std::string::npos) << r.message();
  }
}

}  // namespace
}  // namespace bf
