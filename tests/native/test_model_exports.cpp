// io/model_vtu_writer.h and io/model_msh_writer.h: the finite-element model as
// .vtu (VTK Lagrange hexahedra) and .msh (Gmsh 64-node hexahedra), checked by
// independent readers: tests/peers/model_exports_peer.py reads both files with
// VTK and Gmsh (Debian's python3-vtk9 and python3-gmsh), evaluates each element
// with their own bases and point orders and compares with the analytic map of
// the shell sector (support/analytic_hex_model.h) the model was sampled from.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include <Eigen/Dense>

#include "../support/analytic_hex_model.h"
#include "cli_runner.h"
#include "io/model_msh_writer.h"
#include "io/model_vtu_writer.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

// Verdict's hexahedral scaled Jacobian of the 8 corners (VTK corner order): the
// smallest determinant of the normalized edge triads at the corners and of the
// normalized principal axes.  The model builder in the tests leaves
// HexElement::scaledJacobian 0; the peer compares this with vtkMeshQuality's.
double verdictScaledJacobian(const std::array<Eigen::Vector3d, 8>& p) {
  auto det = [](Eigen::Vector3d a, Eigen::Vector3d b, Eigen::Vector3d c) {
    return a.normalized().dot(b.normalized().cross(c.normalized()));
  };
  // Corner i: its edges to the next corner of its face, the previous one, and the one across.
  static constexpr int kTriad[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                       {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  const Eigen::Vector3d xi = (p[1] - p[0]) + (p[2] - p[3]) + (p[5] - p[4]) + (p[6] - p[7]);
  const Eigen::Vector3d eta = (p[3] - p[0]) + (p[2] - p[1]) + (p[7] - p[4]) + (p[6] - p[5]);
  const Eigen::Vector3d zeta = (p[4] - p[0]) + (p[5] - p[1]) + (p[6] - p[2]) + (p[7] - p[3]);
  double m = det(xi, eta, zeta);
  for (int i = 0; i < 8; ++i)
    m = std::min(m, det(p[kTriad[i][0]] - p[i], p[kTriad[i][1]] - p[i], p[kTriad[i][2]] - p[i]));
  return m;
}

HexModel sectorModel(const test::ShellSector& s) {
  HexModel m = test::makeShellSectorModel(s);
  for (HexElement& e : m.elements) {
    std::array<Eigen::Vector3d, 8> corners;
    for (int i = 0; i < 8; ++i) corners[i] = m.nodes[e.nodes[HexModel::kCornerNodes[i]]];
    e.scaledJacobian = verdictScaledJacobian(corners);
  }
  return m;
}

// Exit code of the peer on the two files (77: vtk or gmsh not installed); its report goes to stdout.
int runPeer(const fs::path& vtu, const fs::path& msh, const test::ShellSector& s) {
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << "/usr/bin/python3 '" << BF_SOURCE_DIR << "/tests/peers/model_exports_peer.py' --vtu '"
      << vtu.string() << "' --msh '" << msh.string() << "' --rw " << s.rw << " --rp " << s.rp << " --theta0 "
      << s.theta0 << " --theta1 " << s.theta1 << " --phi0 " << s.phi0 << " --phi1 " << s.phi1 << " --meU "
      << s.meU << " --meV " << s.meV << " --eu " << s.eu << " --ev " << s.ev << " --ew " << s.ew
      << " --tol 1e-2";
  const int status = std::system(cmd.str().c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void exportAndCheck(const test::ShellSector& s, const std::string& name) {
  const HexModel model = sectorModel(s);
  ASSERT_EQ(model.elements.size(), static_cast<size_t>(s.meU * s.meV * s.eu * s.ev * s.ew));
  const fs::path dir = test::scratchDir(name);
  const fs::path vtu = dir / "model.vtu", msh = dir / "model.msh";
  const Status v = io::writeModelVtu(vtu.string(), model);
  ASSERT_TRUE(v.isOk()) << v.message();
  const Status g = io::writeModelMsh(msh.string(), model);
  ASSERT_TRUE(g.isOk()) << g.message();
  std::printf("model.vtu %ju bytes, model.msh %ju bytes (%zu elements, %zu nodes)\n",
              static_cast<uintmax_t>(fs::file_size(vtu)), static_cast<uintmax_t>(fs::file_size(msh)),
              model.elements.size(), model.nodes.size());
  std::fflush(stdout);
  const int code = runPeer(vtu, msh, s);
  if (code == 77) GTEST_SKIP() << "python3 vtk or gmsh module missing (tools/install_deps.sh installs them)";
  EXPECT_EQ(code, 0) << "tests/peers/model_exports_peer.py disagrees (its report is above)";
  // Nothing but the two files: the temporary files were renamed.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2);
}

TEST(ModelExports, PointOrdersArePermutationsStartingWithTheCorners) {
  for (const auto* order : {&io::vtkLagrangeHexOrder(), &io::gmshHex64Order()}) {
    std::array<int, 64> sorted = *order;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < 64; ++k) EXPECT_EQ(sorted[k], k);
    for (int k = 0; k < 8; ++k) EXPECT_EQ((*order)[k], HexModel::kCornerNodes[k]);
  }
}

TEST(ModelExports, VtkAndGmshReadTheDefaultSectorAsItsAnalyticMap) {
  exportAndCheck(test::ShellSector{}, "model_exports");
}

TEST(ModelExports, VtkAndGmshReadASectorWithThreeGyriAndTwoLayers) {
  test::ShellSector s;
  s.meU = 3;
  s.meV = 1;
  s.ew = 2;
  s.eu = 1;
  exportAndCheck(s, "model_exports_layers");
}

TEST(ModelExports, NonexistentDirectoryFailsNamingThePathAndLeavesNoFile) {
  const HexModel model = sectorModel(test::ShellSector{});
  const fs::path dir = test::scratchDir("model_exports_missing");
  for (const std::string file : {"model.vtu", "model.msh"}) {
    const fs::path path = dir / "absent" / file;
    const Status s = file == "model.vtu" ? io::writeModelVtu(path.string(), model)
                                         : io::writeModelMsh(path.string(), model);
    ASSERT_FALSE(s.isOk());
    EXPECT_NE(s.message().find(path.string()), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("cannot write"), std::string::npos) << s.message();
    EXPECT_FALSE(fs::exists(dir / "absent"));
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(ModelExports, InconsistentModelFailsAndLeavesNoFile) {
  const fs::path dir = test::scratchDir("model_exports_bad");
  HexModel badNode = sectorModel(test::ShellSector{});
  badNode.elements[3].nodes[17] = static_cast<int>(badNode.nodes.size());
  const Status v = io::writeModelVtu((dir / "model.vtu").string(), badNode);
  ASSERT_FALSE(v.isOk());
  EXPECT_NE(v.message().find("element 4 refers to node"), std::string::npos) << v.message();
  const Status m = io::writeModelMsh((dir / "model.msh").string(), badNode);
  ASSERT_FALSE(m.isOk());
  EXPECT_NE(m.message().find("element 4 refers to node"), std::string::npos) << m.message();

  HexModel badGyrus = sectorModel(test::ShellSector{});
  badGyrus.elements[0].gyrus = 99;
  const Status g = io::writeModelMsh((dir / "model.msh").string(), badGyrus);
  ASSERT_FALSE(g.isOk());
  EXPECT_NE(g.message().find("gyrus 99"), std::string::npos) << g.message();
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace bf
