// tools/nrn_to_swc.py on Debian's traced pyramidal cell (/usr/share/nrn/demo/pyramid.nrn) against NEURON
// itself (tests/peers/neuron_cell_peer.py: sum of n3d and of L over the sections): our SWC reader's point
// count equals NEURON's 3-D point count, and its cable length minus the soma joins (segments from a soma
// point to a neurite's first point, which NEURON leaves out of every section's L) equals NEURON's total
// length within 1e-6 relative; the apical tree (--apical dendrite_1) and the soma keep their point counts
// and lengths.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.h"
#include "core/json.h"
#include "io/file_io.h"
#include "neurons/swc.h"

namespace bf {
namespace {

namespace fs = std::filesystem;
const char* kPyramid = "/usr/share/nrn/demo/pyramid.nrn";

bool haveNeuron() {
  return fs::exists(kPyramid) && std::system("/usr/bin/python3 -c 'import neuron' > /dev/null 2>&1") == 0;
}

// Sums over the segments whose child has type `type` (all when -1), and over the soma joins.
struct Lengths {
  double all = 0, joins = 0;
  size_t points = 0;
};
Lengths lengthsOf(const SwcCell& c, int type) {
  Lengths l;
  for (const SwcPoint& p : c.points) {
    if (type >= 0 && p.type != type) continue;
    ++l.points;
    if (p.parent < 0) continue;
    const SwcPoint& q = c.points[p.parent];
    const double d = (p.position - q.position).norm();
    l.all += d;
    if (q.type == kSwcSoma && p.type != kSwcSoma) l.joins += d;
  }
  return l;
}

TEST(NeuronsNrnToSwc, PyramidPointCountAndLengthEqualNeurons) {
  if (!haveNeuron())
    GTEST_SKIP() << "python3-neuron or " << kPyramid << " missing (tools/install_deps.sh installs them)";
  const fs::path dir = test::scratchDir("nrn_to_swc");
  const std::string swc = (dir / "pyramid.swc").string(), peer = (dir / "peer.json").string();
  const std::string convert = std::string("/usr/bin/python3 ") + BF_SOURCE_DIR +
                              "/tools/nrn_to_swc.py --apical dendrite_1 " + kPyramid + " " + swc + " > " +
                              (dir / "convert.log").string() + " 2>&1";
  ASSERT_EQ(std::system(convert.c_str()), 0) << convert;
  const std::string cmd = std::string("/usr/bin/python3 ") + BF_SOURCE_DIR +
                          "/tests/peers/neuron_cell_peer.py " + kPyramid + " " + peer + " > " +
                          (dir / "peer.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto peerText = io::readTextFile(peer);
  ASSERT_TRUE(peerText) << peerText.message();
  auto nrn = parseJson(*peerText);
  ASSERT_TRUE(nrn) << nrn.message();
  auto text = io::readTextFile(swc);
  ASSERT_TRUE(text);
  auto file = parseSwcCell(*text, swc);
  ASSERT_TRUE(file) << file.message();
  ASSERT_EQ(file->cells.size(), 1u);
  const SwcCell& cell = file->cells[0];
  EXPECT_EQ(cell.points[0].type, kSwcSoma) << "the root is the soma";

  const Lengths total = lengthsOf(cell, -1);
  const double nrnLength = nrn->find("length_um")->asNumber();
  EXPECT_EQ(static_cast<double>(total.points), nrn->find("n3d")->asNumber());
  EXPECT_NEAR((total.all - total.joins) / nrnLength, 1.0, 1e-6)
      << "SWC " << total.all << " um, soma joins " << total.joins << " um, NEURON " << nrnLength << " um";
  EXPECT_GT(total.joins, 0) << "pyramid.nrn's primary neurites start away from the soma's middle";
  EXPECT_EQ(cableLength(cell), total.all);

  // Per tree: the soma (type 1, its own length unchanged by rooting at its middle) and the apical tree.
  const Json& trees = *nrn->find("trees");
  const Lengths soma = lengthsOf(cell, kSwcSoma), apical = lengthsOf(cell, kSwcApical);
  EXPECT_EQ(static_cast<double>(soma.points), trees.find("soma")->find("n3d")->asNumber());
  EXPECT_NEAR(soma.all / trees.find("soma")->find("length_um")->asNumber(), 1.0, 1e-6);
  EXPECT_EQ(static_cast<double>(apical.points), trees.find("dendrite_1")->find("n3d")->asNumber());
  EXPECT_NEAR((apical.all - apical.joins) / trees.find("dendrite_1")->find("length_um")->asNumber(), 1.0,
              1e-6);
  std::printf(
      "pyramid.nrn: %zu points (NEURON %g), length %.9g um - soma joins %.9g um = %.9g um (NEURON %.9g um)\n",
      total.points, nrn->find("n3d")->asNumber(), total.all, total.joins, total.all - total.joins, nrnLength);
}

}  // namespace
}  // namespace bf
