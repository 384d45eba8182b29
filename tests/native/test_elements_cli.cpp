// `brainforest elements` and `brainforest locate` end to end on a
// macro-elements folder of known answer (tests/support/analytic_macro_folder.h:
// a spherical shell sector in 2 x 2 macro elements, two gyri): random points of
// the shell (0.2 mm from both spheres) inside exactly one element of the
// analytic gyrus, every element positive with Verdict's scaled Jacobian near
// 1, volumes adding up to the sector's, the exports read by VTK and Gmsh
// (tests/peers/model_counts_peer.py), located points at their known local
// parameters; each refused input: one line, exit 1, nothing written.  And the
// anatomy phantom through macro-elements, from its analytic anatomy and from
// the anatomy stage's own (its surfaces and atlas through all three stages): at
// 0.5 mm edges every element is positive and holds the shell of its analytic gyrus;
// at 1 mm a few elements at the medial border fold (the label borders' zig-zag
// is then the size of a knot span at the macro elements' corners) and the stage
// refuses the model.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "cli_runner.h"
#include "core/json.h"
#include "elements/element_quality.h"
#include "elements/model_files.h"
#include "elements/point_location.h"
#include "io/file_io.h"
#include "io/mesh_writers.h"
#include "io/nifti_io.h"
#include "phantom_folders.h"
#include "../support/analytic_macro_folder.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

const test::SectorMacroFolder& sectorFolder() {
  static const test::SectorMacroFolder f;
  return f;
}

struct StageRun {
  fs::path dir, macro, model;
  test::CliRun cli;
  Json report;
  HexModel hex;
  bool ok = false;
};

HexModel readModel(const fs::path& dir) {
  auto json = io::readTextFile((dir / "model.json").string());
  auto geom = io::readTextFile((dir / "model.geometry.bin").string());
  if (!json || !geom) return HexModel();
  auto m = parseModel(*json, "model.json", *geom, "model.geometry.bin");
  return m ? *m : HexModel();
}

// Recomputed from the nodes (not read from the report): every element's scaled Jacobian (Verdict's, of its
// 8 corners), sorted, and the smallest Jacobian of any element's tricubic map.
std::pair<std::vector<double>, double> elementQuality(const HexModel& hex) {
  std::vector<double> sj;
  double minDet = 1e300;
  for (const auto& e : hex.elements) {
    const auto nodes = elementNodes(hex, e);
    std::array<Eigen::Vector3d, 8> c;
    for (int k = 0; k < 8; ++k) c[k] = nodes[HexModel::kCornerNodes[k]];
    sj.push_back(hexScaledJacobian(c));
    minDet = std::min(minDet, minTricubicJacobian(nodes));
  }
  std::sort(sj.begin(), sj.end());
  return {sj, minDet};
}

const StageRun& sectorRun() {
  static const StageRun run = [] {
    StageRun r;
    r.dir = test::scratchDir("elements_cli_sector");
    r.macro = r.dir / "macro";
    r.model = r.dir / "model";
    if (!sectorFolder().write(r.macro)) return r;
    r.cli = test::runCli("elements --quiet --macro-elements '" + r.macro.string() + "' --out '" + r.model.string() + "'", r.dir);
    if (r.cli.code != 0) return r;
    auto j = parseJson(r.cli.out);
    if (j) r.report = *j;
    r.hex = readModel(r.model);
    r.ok = !r.hex.elements.empty();
    return r;
  }();
  return run;
}

TEST(ElementsCli, SectorElementsArePositiveWellShapedAndFillTheShell) {
  const StageRun& r = sectorRun();
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  ASSERT_TRUE(r.ok);
  for (const char* f : {"model.json", "model.geometry.bin", "model.vtu", "model.msh", "model.glb", "white.elements.label.gii",
                        "pial.elements.label.gii"})
    EXPECT_TRUE(fs::exists(r.model / f)) << f;
  // Recomputed here from the nodes (not read from the report).
  const auto [sj, minDet] = elementQuality(r.hex);
  EXPECT_GT(minDet, 0.0);
  EXPECT_GE(sj[sj.size() / 20], 0.5) << "scaled Jacobian min " << sj.front() << " median " << sj[sj.size() / 2];
  EXPECT_EQ(r.report.find("quality")->find("inverted")->asNumber(), 0);
  // 8 spans cut at every second knot: 4 x 4 x 1 elements per ME.
  EXPECT_EQ(r.hex.elements.size(), 4u * 16u);
  EXPECT_EQ(r.hex.gyri.size(), 2u);
  double volume = 0;
  for (const auto& e : r.hex.elements) volume += tricubicVolume(elementNodes(r.hex, e));
  const double exact = sectorFolder().sector.volume();
  EXPECT_NEAR(volume, exact, 2e-3 * exact);
  EXPECT_GE(sj.front(), 0.8);
  // The five properties as the stage measured them against the folder's surfaces (grid meshes of the spheres,
  // within 0.03 mm of the patches).
  const Json& pr = *r.report.find("properties");
  EXPECT_EQ(pr.find("inside_shell")->find("samples_outside")->asNumber(), 0);
  EXPECT_EQ(pr.find("disjoint")->find("in_two_or_more")->asNumber(), 0);
  EXPECT_EQ(pr.find("conforming")->find("interior_faces")->asNumber(), 2 * 8 * 7);  // an 8 x 8 grid of columns
  EXPECT_EQ(pr.find("conforming")->find("border_faces")->asNumber(), 4 * 8);
  EXPECT_GE(pr.find("similar")->find("coverage")->asNumber(), 0.98);
  EXPECT_LE(pr.find("similar")->find("white_face_distance_mm")->find("p95")->asNumber(), 0.05);
  EXPECT_LE(pr.find("similar")->find("pial_face_distance_mm")->find("p95")->asNumber(), 0.05);
  EXPECT_EQ(pr.find("consistent")->find("other_macro_element")->asNumber(), 0);
  std::printf("sector: volume %.3f mm3 (exact %.3f); %zu MEs, %zu elements, %zu nodes; scaled Jacobian min %.3f p5 %.3f median %.3f\n",
              volume, exact, r.hex.macroElements.size(), r.hex.elements.size(), r.hex.nodes.size(), sj.front(), sj[sj.size() / 20],
              sj[sj.size() / 2]);
}

TEST(ElementsCli, InspectSummarizesTheModelAndItsFiveProperties) {
  const StageRun& r = sectorRun();
  ASSERT_TRUE(r.ok) << r.cli.err;
  const auto run = test::runCli("inspect '" + (r.model / "model.json").string() + "'", r.dir);
  ASSERT_EQ(run.code, 0) << run.err;
  auto j = parseJson(run.out);
  ASSERT_TRUE(j) << run.out;
  EXPECT_EQ(j->find("kind")->asString(), "model");
  EXPECT_EQ(j->find("counts")->find("elements")->asNumber(), 64);
  EXPECT_EQ(j->find("quality")->find("inverted")->asNumber(), 0);
  EXPECT_EQ(j->find("neighbours_not_symmetric")->asNumber(), 0);
  for (const char* p : {"inside_shell", "disjoint", "conforming", "similar", "consistent"})
    EXPECT_TRUE(j->find("properties")->find(p)) << p;
}

TEST(ElementsCli, SectorShellPointsLieInOneElementOfTheirAnalyticGyrus) {
  const StageRun& r = sectorRun();
  ASSERT_TRUE(r.ok) << r.cli.err;
  const auto& f = sectorFolder();
  PointLocator loc(r.hex);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  const int n = 20000;
  int inside = 0, twice = 0, rightGyrus = 0;
  const double margin = 0.2 / (f.sector.rp - f.sector.rw);
  for (int i = 0; i < n; ++i) {
    const double U = u01(rng), V = u01(rng), W = margin + (1 - 2 * margin) * u01(rng);
    const Eigen::Vector3d x = f.sector.map(U, V, W);
    const auto all = loc.locateAll(x);
    if (all.empty()) continue;
    ++inside;
    twice += all.size() > 1;
    rightGyrus += r.hex.elements[all.front().element - 1].gyrus == f.gyrusOf(U);
  }
  std::printf("sector shell points: %d of %d inside (%.3f %%), %d in two, %d of the analytic gyrus (%.3f %%)\n", inside,
              n, 100.0 * inside / n, twice, rightGyrus, 100.0 * rightGyrus / std::max(inside, 1));
  // Only points within the patches' 0.01 mm of the sector's side walls may miss.
  EXPECT_GE(inside, 0.999 * n);
  EXPECT_LE(twice, 0.001 * n);
  EXPECT_GE(rightGyrus, 0.999 * inside);
}

TEST(ElementsCli, LocateWritesTheElementAndLocalParametersOfEachPoint) {
  const StageRun& r = sectorRun();
  ASSERT_TRUE(r.ok) << r.cli.err;
  // Points at known local parameters of known elements, plus one outside.
  std::mt19937 rng(5);
  std::uniform_int_distribution<size_t> pick(0, r.hex.elements.size() - 1);
  std::uniform_real_distribution<double> u01(0.05, 0.95);
  std::ostringstream csv;
  csv << "x,y,z\n";
  std::vector<std::pair<int, Eigen::Vector3d>> truth;
  csv.precision(17);
  for (int i = 0; i < 200; ++i) {
    const HexElement& e = r.hex.elements[pick(rng)];
    const Eigen::Vector3d p(u01(rng), u01(rng), u01(rng));
    const Eigen::Vector3d x = mapTricubic(elementNodes(r.hex, e), p);
    csv << x.x() << "," << x.y() << "," << x.z() << "\n";
    truth.push_back({e.id, p});
  }
  csv << "1000,0,0\n";
  const fs::path in = r.dir / "points.csv", out = r.dir / "located.csv";
  ASSERT_TRUE(io::writeFileAtomic(in.string(), csv.str()));
  const auto run = test::runCli("locate --model '" + (r.model / "model.json").string() + "' --points '" + in.string() +
                                    "' --out '" + out.string() + "'",
                                r.dir);
  ASSERT_EQ(run.code, 0) << run.err;
  std::ifstream f(out);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "x,y,z,element,macro_element,gyrus,lobe,u,v,w");
  int right = 0;
  for (size_t i = 0; i <= truth.size(); ++i) {
    ASSERT_TRUE(std::getline(f, line));
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) fields.push_back(x);
    if (i == truth.size()) {
      EXPECT_EQ(line, "1000,0,0,-1,,,,,,");
      break;
    }
    ASSERT_EQ(fields.size(), 10u) << line;
    const int id = std::stoi(fields[3]);
    const HexElement& e = r.hex.elements[id - 1];
    EXPECT_EQ(std::stoi(fields[4]), e.macroElement);
    EXPECT_EQ(std::stoi(fields[5]), e.gyrus);
    EXPECT_EQ(std::stoi(fields[6]), e.lobe);
    const Eigen::Vector3d p(std::stod(fields[7]), std::stod(fields[8]), std::stod(fields[9]));
    if (id == truth[i].first && (p - truth[i].second).norm() < 1e-6) ++right;
  }
  EXPECT_EQ(right, static_cast<int>(truth.size()));
}

TEST(ElementsCli, SectorExportsAgreeWithVtkGmshAndTheGltfValidator) {
  const StageRun& r = sectorRun();
  ASSERT_TRUE(r.ok) << r.cli.err;
  const auto& s = sectorFolder().sector;
  // The peer evaluates the cells with VTK's and Gmsh's own bases against the analytic sector; the model's nodes
  // come from patches within 0.04 mm of it (Schoenberg's approximation), so the node and volume bounds are
  // loosened accordingly (a wrong point order puts nodes millimetres off).
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << "/usr/bin/python3 '" << BF_SOURCE_DIR << "/tests/peers/model_exports_peer.py' --vtu '"
      << (r.model / "model.vtu").string() << "' --msh '" << (r.model / "model.msh").string() << "' --rw " << s.rw
      << " --rp " << s.rp << " --theta0 " << s.theta0 << " --theta1 " << s.theta1 << " --phi0 " << s.phi0
      << " --phi1 " << s.phi1 << " --meU " << s.meU << " --meV " << s.meV
      << " --eu 4 --ev 4 --ew 1 --tol 0.1 --node-tol 0.1 --volume-tol 0.01";
  int status = std::system(cmd.str().c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd.str();
  const std::string validate = "cd '" + std::string(BF_SOURCE_DIR) + "' && NODE_PATH=/usr/share/nodejs node tests/support/validate_gltf.mjs '" +
                               (r.model / "model.glb").string() + "'";
  status = std::system(validate.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << validate;
}

TEST(ElementsCli, SameInputGivesTheSameBytes) {
  // The stage runs threads (sampling, quality, the properties' point location): its files must not depend on
  // them.  A second run on one thread into another folder, compared byte for byte with the first (the cores).
  const StageRun& r = sectorRun();
  ASSERT_TRUE(r.ok) << r.cli.err;
  const fs::path dir = test::scratchDir("elements_cli_again");
  const auto again = test::runCli("elements --quiet --macro-elements '" + r.macro.string() + "' --out '" +
                                      (dir / "model").string() + "'", dir, "BRAINFOREST_THREADS=1 ");
  ASSERT_EQ(again.code, 0) << again.err;
  for (const char* f : {"model.json", "model.geometry.bin", "model.vtu", "model.msh", "model.glb",
                        "white.elements.label.gii", "pial.elements.label.gii"})
    EXPECT_TRUE(test::slurp(r.model / f) == test::slurp(dir / "model" / f)) << f;
}

void expectRefused(const std::string& name, const std::function<void(const fs::path&)>& corrupt,
                   const std::string& expected) {
  const StageRun& r = sectorRun();
  ASSERT_TRUE(r.ok) << r.cli.err;
  const fs::path dir = test::scratchDir("elements_cli_refuse_" + name);
  fs::copy(r.macro, dir / "macro", fs::copy_options::recursive);
  corrupt(dir / "macro");
  const auto run = test::runCli("elements --quiet --macro-elements '" + (dir / "macro").string() + "' --out '" +
                                    (dir / "out").string() + "'",
                                dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Edits the first ME of macro_elements.json.
void editFirstMe(const fs::path& dir, const std::function<void(Json&)>& edit) {
  auto text = io::readTextFile((dir / "macro_elements.json").string());
  ASSERT_TRUE(text);
  auto j = parseJson(*text);
  ASSERT_TRUE(j);
  edit(j->find("macro_elements")->asArray()[0]);
  ASSERT_TRUE(io::writeFileAtomic((dir / "macro_elements.json").string(), j->dump()));
}

TEST(ElementsCli, RefusesABrokenSide) {
  expectRefused("broken_side", [](const fs::path& d) {
    editFirstMe(d, [](Json& me) {
      // Move the white patch's last coefficient row (side 1, u = 1, shared with ME 3) by 0.5 mm.
      Json& c = *me.find("patch")->find("white")->find("coefficients");
      for (size_t i = c.size() - 3 * 11; i < c.size(); i += 3) c.asArray()[i] = Json(c[i].asNumber() + 0.5);
    });
  }, "macro_elements[0] (Gyrus_1.1) side 1: broken side: the white curve is 0.5");
}

TEST(ElementsCli, RefusesAPatchThatFolds) {
  expectRefused("folds", [](const fs::path& d) {
    editFirstMe(d, [](Json& me) {
      // The pial patch's inner coefficients pulled through the white ones (its sides, set by the border rows of
      // coefficients alone, stay shared): the columns inside the ME run inward.
      Json& patch = *me.find("patch");
      const Json white = *patch.find("white")->find("coefficients");
      Json& pial = *patch.find("pial")->find("coefficients");
      const int n = 11;  // 8 spans: 11 coefficients per direction
      for (int i = 1; i + 1 < n; ++i)
        for (int j = 1; j + 1 < n; ++j)
          for (int c = 0; c < 3; ++c) {
            const size_t k = (static_cast<size_t>(i) * n + j) * 3 + c;
            pial.asArray()[k] = Json(2 * white[k].asNumber() - pial[k].asNumber());
          }
    });
  }, "no inverted elements:");
}

TEST(ElementsCli, RefusesMismatchedPialAndWhitePatches) {
  expectRefused("mismatch", [](const fs::path& d) {
    editFirstMe(d, [](Json& me) {
      Json& k = *me.find("patch")->find("pial")->find("knots_u");
      k.asArray()[4] = Json(k[4].asNumber() * 0.9);
    });
  }, "mismatched pial/white patches");
}

TEST(ElementsCli, RefusesAMissingFileAndBadOptions) {
  expectRefused("missing", [](const fs::path& d) { fs::remove(d / "white.uv.func.gii"); },
                "missing white.uv.func.gii (not a macro-elements folder)");
  const fs::path dir = test::scratchDir("elements_cli_options");
  for (const auto& [args, msg] : std::vector<std::pair<std::string, std::string>>{
           {"--split 0", "--split: expected an integer in 1..1000, got 0"},
           {"--layers x", "--layers: expected an integer in 1..1000, got x"},
           {"--layering thick", "--layering: expected equidistant or equivolume, got thick"}}) {
    const auto run = test::runCli("elements --macro-elements '" + dir.string() + "' --out '" + (dir / "o").string() +
                                      "' " + args, dir);
    EXPECT_EQ(run.code, 1);
    EXPECT_NE(run.err.find(msg), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "o"));
  }
}

TEST(ElementsCli, LocateRefusesAMalformedCsv) {
  const StageRun& r = sectorRun();
  ASSERT_TRUE(r.ok) << r.cli.err;
  const fs::path dir = test::scratchDir("elements_cli_locate_bad");
  for (const auto& [text, msg] : std::vector<std::pair<std::string, std::string>>{
           {"a,b,c\n1,2,3\n", "points.csv: line 1: expected the header x,y,z"},
           {"x,y,z\n1,2,3\n4,5\n", "points.csv: line 3: expected 3 fields, got 2"},
           {"x,y,z\n1,2,nan\n", "points.csv: line 2: field 3 'nan' is not a finite number"},
           {"x,y,z\n1,2,3,4\n", "points.csv: line 2: expected 3 fields, got 4"}}) {
    ASSERT_TRUE(io::writeFileAtomic((dir / "points.csv").string(), text));
    const auto run = test::runCli("locate --model '" + (r.model / "model.json").string() + "' --points '" +
                                      (dir / "points.csv").string() + "' --out '" + (dir / "o.csv").string() + "'",
                                  dir);
    EXPECT_EQ(run.code, 1);
    EXPECT_NE(run.err.find(msg), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "o.csv"));
  }
}

// The anatomy phantom at a mesh of Colin27's resolution (0.5 mm edges; the white surface's are 0.44 mm), built once.
const test::PhantomOptions& fineOptions() {
  static const test::PhantomOptions o = [] {
    test::PhantomOptions p;
    p.targetEdge = 0.5;
    return p;
  }();
  return o;
}
const test::AnatomyPhantom& finePhantom() {
  static const test::AnatomyPhantom ph = test::makeAnatomyPhantom(fineOptions());
  return ph;
}

// The phantom's anatomy folder `dir` through macro-elements and elements into dir/model: every element positive
// and well shaped, random shell points (0.2 mm from
// both surfaces, off the medial wall by 2 degrees of azimuth: the wall's border is the mesh's label border
// there, not the analytic wedge) inside one element of their analytic gyrus; the exports read by their peers.
void expectPhantomModel(const fs::path& dir, const test::AnatomyPhantom& ph, const test::PhantomOptions& o,
                        const char* what) {
  const auto macro = test::runCli("macro-elements --quiet --anatomy '" + dir.string() + "' --out '" + (dir / "macro").string() + "'", dir);
  ASSERT_EQ(macro.code, 0) << macro.err;
  const auto run = test::runCli("elements --quiet --macro-elements '" + (dir / "macro").string() + "' --out '" + (dir / "model").string() + "'", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const HexModel hex = readModel(dir / "model");
  ASSERT_FALSE(hex.elements.empty());
  const auto [sj, minDet] = elementQuality(hex);
  EXPECT_GT(minDet, 0.0);
  EXPECT_GE(sj[sj.size() / 20], 0.5);
  std::map<int, int> analyticGyrusOf;  // model gyrus id -> phantom gyrus g, from the name Phantom_G<g>_R
  for (const auto& g : hex.gyri) analyticGyrusOf[g.id] = std::atoi(g.name.c_str() + std::string("Phantom_G").size());
  PointLocator loc(hex);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u01(0, 1);
  const double t = o.thickness, wedge = (o.wedgeHalfAngleDeg + 2) * M_PI / 180;
  int n = 0, inside = 0, twice = 0, judged = 0, rightGyrus = 0;
  std::vector<Eigen::Vector3d> shellPoints;
  while (n < 20000) {
    const double theta = std::acos(1 - 2 * u01(rng)), phi = M_PI * (2 * u01(rng) - 1);
    if (std::abs(std::abs(phi) - M_PI) < wedge) continue;
    const Eigen::Vector3d x = ph.pointAt(theta, phi, 0.2 + (t - 0.4) * u01(rng));
    if (++n <= 2000) shellPoints.push_back(x);
    const auto all = loc.locateAll(x);
    if (all.empty()) continue;
    ++inside;
    twice += all.size() > 1;
    if (ph.distanceToFundus(ph.pointAt(theta, phi, 0), test::PhantomSurface::White) < 1.5) continue;
    ++judged;
    rightGyrus += analyticGyrusOf[hex.elements[all.front().element - 1].gyrus] == ph.gyrusOfTheta(theta);
  }
  std::printf("%s: %zu elements, scaled Jacobian min %.3f p5 %.3f median %.3f, smallest Jacobian %.3g mm3; "
              "shell points %d of %d inside (%.3f %%), %d in two, %d of %d of the analytic gyrus\n",
              what, hex.elements.size(), sj.front(), sj[sj.size() / 20], sj[sj.size() / 2], minDet, inside, n,
              100.0 * inside / n, twice, rightGyrus, judged);
  EXPECT_GE(inside, 0.99 * n);
  EXPECT_LE(twice, 0.001 * n);
  EXPECT_GE(rightGyrus, 0.99 * judged);
  // The exports read by their peers: VTK and Gmsh hold every element, VTK's own point location names the
  // element `brainforest locate` names for 2,000 of the shell points, the glTF validator passes model.glb.
  std::ostringstream csv;
  csv.precision(17);
  csv << "x,y,z\n";
  for (const auto& x : shellPoints) csv << x.x() << "," << x.y() << "," << x.z() << "\n";
  const fs::path in = dir / "points.csv", out = dir / "located.csv";
  ASSERT_TRUE(io::writeFileAtomic(in.string(), csv.str()));
  const auto located = test::runCli("locate --model '" + (dir / "model" / "model.json").string() + "' --points '" +
                                        in.string() + "' --out '" + out.string() + "'",
                                    dir);
  ASSERT_EQ(located.code, 0) << located.err;
  const std::string peer = "/usr/bin/python3 '" + std::string(BF_SOURCE_DIR) + "/tests/peers/model_locate_peer.py' --vtu '" +
                           (dir / "model" / "model.vtu").string() + "' --msh '" + (dir / "model" / "model.msh").string() +
                           "' --elements " + std::to_string(hex.elements.size()) + " --located '" + out.string() + "'";
  int status = std::system(peer.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << peer;
  const std::string validate = "cd '" + std::string(BF_SOURCE_DIR) +
                               "' && NODE_PATH=/usr/share/nodejs node tests/support/validate_gltf.mjs '" +
                               (dir / "model" / "model.glb").string() + "'";
  status = std::system(validate.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << validate;
}

// The anatomy phantom (its analytic anatomy) through macro-elements and elements.
TEST(ElementsCli, PhantomElementsArePositiveAndHoldTheShellByGyrus) {
  const fs::path dir = test::scratchDir("elements_cli_phantom_fine");
  const test::AnatomyPhantom& ph = finePhantom();
  ASSERT_TRUE(ph.status) << ph.status.message();
  test::writeAnatomyFolder(dir, ph, test::analyticAnatomy(ph));
  expectPhantomModel(dir, ph, fineOptions(), "phantom model (analytic anatomy)");
}

// The phantom run: its surfaces and atlas through all three stages, the anatomy stage's own gyri, lines
// and columns (its caps are domes: no line; its bands curve evenly: no rib).
TEST(ElementsCli, PhantomThroughAnatomyMacroElementsAndElements) {
  const fs::path dir = test::scratchDir("elements_cli_phantom_stages");
  const test::AnatomyPhantom& ph = finePhantom();
  ASSERT_TRUE(ph.status) << ph.status.message();
  const fs::path in = dir / "in";
  fs::create_directories(in);
  ASSERT_TRUE(io::writeSurfaceByExtension((in / "white.ply").string(), ph.white).isOk());
  ASSERT_TRUE(io::writeSurfaceByExtension((in / "pial.ply").string(), ph.pial).isOk());
  ASSERT_TRUE(io::writeLabelVolume((in / "atlas.nii.gz").string(), ph.atlas).isOk());
  ASSERT_TRUE(io::writeFileAtomic((in / "atlas.txt").string(), ph.tableText).isOk());
  const auto anatomy = test::runCli("anatomy --quiet --pial '" + (in / "pial.ply").string() + "' --white '" +
                                        (in / "white.ply").string() + "' --atlas '" + (in / "atlas.nii.gz").string() +
                                        "' --atlas-table '" + (in / "atlas.txt").string() + "' --out '" + dir.string() + "'",
                                    dir);
  ASSERT_EQ(anatomy.code, 0) << anatomy.err;
  expectPhantomModel(dir, ph, fineOptions(), "phantom model (anatomy stage)");
}

// Known defect, asserted so that its fix shows: since the layout opens the polar caps' reflex corners
// (quad_layout), the caps no longer fold, but a few elements on the white side of the medial-wall border
// still do (1 of 3740 at --split 2).  The stage must refuse the model, name the macro element and write
// nothing.
TEST(ElementsCli, PhantomFoldsAtTheMedialBorderAreRefusedNamingTheirMacroElement) {
  const fs::path dir = test::scratchDir("elements_cli_phantom");
  test::PhantomOptions o;
  o.targetEdge = 1.0;
  const auto ph = test::makeAnatomyPhantom(o);
  test::writeAnatomyFolder(dir, ph, test::analyticAnatomy(ph));
  const auto macro = test::runCli("macro-elements --quiet --anatomy '" + dir.string() + "' --out '" + (dir / "macro").string() + "'", dir);
  ASSERT_EQ(macro.code, 0) << macro.err;
  const auto run = test::runCli("elements --quiet --macro-elements '" + (dir / "macro").string() + "' --out '" + (dir / "model").string() + "'", dir);
  std::printf("phantom: %s", run.err.c_str());
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("no inverted elements:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("of macro element "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("(Phantom_G"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("(Phantom_G1_R.1)"), std::string::npos) << "the north cap folds again: " << run.err;
  EXPECT_FALSE(fs::exists(dir / "model"));
}

}  // namespace
}  // namespace bf
