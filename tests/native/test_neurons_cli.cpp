// `brainforest neurons assign|place` end to end on the analytic shell sector
// (tests/support/analytic_hex_model.h: white radius 40 mm, pial 43 mm, 2 x 2 macro elements of 2 x 3 x 2
// elements, two gyri), written as a model folder (model.json + model.geometry.bin).  Assign: every soma's
// element and (u, v, w) equal `brainforest locate` on the same points (run as a separate command), the somata
// outside the shell (analytic radius) are the ones reported outside, the drawer files hold the cells' points
// in mm.  Place: every soma inside its element and in the asked layer (analytic radius), the apical axis
// within 5 degrees of the radial direction (the shell's w direction, analytic) for 95 % of the cells, >= 99 %
// of the neurite points between the two spheres, each gyrus's density within 5 % of the target (its analytic
// volume), reproducible for a seed.  And each refused input: one line, exit 1, nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

#include "../support/analytic_hex_model.h"
#include "cli_runner.h"
#include "sector_model_folder.h"
#include "core/json.h"
#include "elements/model_files.h"
#include "elements/point_location.h"
#include "io/file_io.h"
#include "neurons/swc.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

test::ShellSector shell() { return test::neuronShell(); }

using ModelFolder = test::SectorModelFolder;
const ModelFolder& modelFolder() {
  static const ModelFolder f = test::writeSectorModelFolder("neurons_model");
  return f;
}

std::string number(double d) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, d).ptr);
}

struct Drawer {
  int element = 0;
  SwcFile file;
  std::vector<Eigen::Vector3d> somaUvw;  // per cell, from the header comments
  std::vector<int> sourceCell;
};

// Every drawer file listed in DIR4/index.json, read back.
std::vector<Drawer> readDrawers(const fs::path& out, Json& index) {
  std::vector<Drawer> drawers;
  auto j = parseJson(test::slurp(out / "index.json"));
  if (!j) return drawers;
  index = *j;
  for (const Json& e : index.find("elements")->asArray()) {
    Drawer d;
    d.element = static_cast<int>(e.find("id")->asNumber());
    const std::string path = (out / e.find("file")->asString()).string();
    auto f = parseSwc(test::slurp(path), path);
    if (!f) {
      ADD_FAILURE() << f.message();
      continue;
    }
    d.file = *f;
    for (const std::string& c : d.file.comments) {
      if (c.rfind(" cell ", 0) != 0) continue;
      const size_t at = c.find("(u,v,w) ");
      const char* s = c.c_str() + at + 8;
      char* end = nullptr;
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) {
        p[k] = std::strtod(s, &end);
        s = end;
      }
      d.somaUvw.push_back(p);
      d.sourceCell.push_back(std::atoi(c.c_str() + c.rfind(" cell ") + 6));
    }
    EXPECT_EQ(d.somaUvw.size(), d.file.cells.size()) << path;
    drawers.push_back(std::move(d));
  }
  return drawers;
}

TEST(NeuronsAssign, SomaElementAndUvwEqualLocate) {
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("neurons_assign");
  const test::ShellSector s = shell();
  // 600 cells in world coordinates (um): somata in the sector's angles, radius 38.5..44.5 mm (some outside
  // the shell), each with two neurite points.
  std::mt19937_64 rng(7);
  auto uniform = [&](double a, double b) {
    return a + (b - a) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  SwcFile cells;
  std::string csv = "x,y,z\n";
  std::vector<Eigen::Vector3d> somaMm;
  long long id = 1;
  for (int c = 0; c < 600; ++c) {
    const double th = uniform(s.theta0 + 0.02, s.theta1 - 0.02), ph = uniform(s.phi0 + 0.02, s.phi1 - 0.02),
                 r = uniform(38.5, 44.5) * 1000;
    const Eigen::Vector3d x =
        r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    SwcCell cell;
    for (int k = 0; k < 3; ++k) {
      SwcPoint p;
      p.id = id++;
      p.type = k == 0 ? 1 : 3;
      p.position = x + Eigen::Vector3d(10.0 * k, -5.0 * k, 2.5 * k);
      p.radius = k == 0 ? 8 : 1;
      p.parent = k - 1;
      cell.points.push_back(p);
    }
    cells.cells.push_back(cell);
    somaMm.push_back(x * 1e-3);  // the command's conversion, the same double operation
    for (const SwcPoint& p : cell.points) {
      const Eigen::Vector3d mm = p.position * 1e-3;
      csv += number(mm.x()) + "," + number(mm.y()) + "," + number(mm.z()) + "\n";
    }
  }
  ASSERT_TRUE(io::writeFileAtomic((dir / "cells.swc").string(), writeSwc(cells)).isOk());
  ASSERT_TRUE(io::writeFileAtomic((dir / "somata.csv").string(), csv).isOk());
  const auto run =
      test::runCli("neurons assign --model '" + m.json.string() + "' --swc '" + (dir / "cells.swc").string() +
                       "' --out '" + (dir / "drawers").string() + "'",
                   dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const auto loc =
      test::runCli("locate --model '" + m.json.string() + "' --points '" + (dir / "somata.csv").string() +
                       "' --out '" + (dir / "located.csv").string() + "'",
                   dir);
  ASSERT_EQ(loc.code, 0) << loc.err;
  // locate's answer per soma: element (-1 outside) and (u, v, w).
  std::vector<int> element;
  std::vector<Eigen::Vector3d> uvw;
  std::istringstream lines(test::slurp(dir / "located.csv"));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    f.resize(10);
    element.push_back(std::atoi(f[3].c_str()));
    uvw.emplace_back(std::strtod(f[7].c_str(), nullptr), std::strtod(f[8].c_str(), nullptr),
                     std::strtod(f[9].c_str(), nullptr));
  }
  ASSERT_EQ(element.size(), 1800u);  // three points per cell, the soma first

  Json index;
  const auto drawers = readDrawers(dir / "drawers", index);
  std::vector<int> assigned(600, -1);
  size_t inDrawers = 0;
  for (const Drawer& d : drawers)
    for (size_t c = 0; c < d.file.cells.size(); ++c) {
      const int k = d.sourceCell[c] - 1;
      ASSERT_TRUE(k >= 0 && k < 600);
      ++inDrawers;
      assigned[k] = d.element;
      EXPECT_EQ(d.element, element[3 * k]) << "cell " << k + 1;
      for (int a = 0; a < 3; ++a) EXPECT_EQ(d.somaUvw[c][a], uvw[3 * k][a]) << "cell " << k + 1;
      // The points in world mm, as given in um.
      for (size_t p = 0; p < 3; ++p)
        for (int a = 0; a < 3; ++a)
          EXPECT_EQ(d.file.cells[c].points[p].position[a], cells.cells[k].points[p].position[a] * 1e-3);
      EXPECT_EQ(d.file.cells[c].points[2].parent, 1);
    }
  // Every point's element and (u, v, w) in the drawer's local file, as locate finds them.
  size_t localRows = 0;
  for (const Json& e : index.find("elements")->asArray()) {
    ASSERT_TRUE(e.find("local_file"));
    const Drawer* d = nullptr;
    for (const Drawer& x : drawers)
      if (x.element == static_cast<int>(e.find("id")->asNumber())) d = &x;
    ASSERT_TRUE(d);
    std::istringstream rows(test::slurp(dir / "drawers" / e.find("local_file")->asString()));
    std::getline(rows, line);
    EXPECT_EQ(line, "cell,id,element,u,v,w");
    while (std::getline(rows, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
      f.resize(6);
      const int c = std::atoi(f[0].c_str()) - 1, id = std::atoi(f[1].c_str());
      ASSERT_TRUE(c >= 0 && c < static_cast<int>(d->sourceCell.size())) << line;
      const int k = d->sourceCell[c] - 1,
                point = id - 1 - 3 * c;  // 3 points per cell, ids 1.. through the file
      ASSERT_TRUE(point >= 0 && point < 3) << line;
      EXPECT_EQ(std::atoi(f[2].c_str()), element[3 * k + point]) << line;
      if (element[3 * k + point] > 0)
        for (int a = 0; a < 3; ++a)
          EXPECT_EQ(std::strtod(f[3 + a].c_str(), nullptr), uvw[3 * k + point][a]) << line;
      ++localRows;
    }
  }
  size_t outside = 0;
  for (int k = 0; k < 600; ++k) {
    if (element[3 * k] == -1) {
      ++outside;
      EXPECT_EQ(assigned[k], -1) << "cell " << k + 1 << " is outside every element";
    }
    // Analytic truth, away from the spheres: inside the shell <=> assigned.
    const double r = somaMm[k].norm();
    if (r > s.rw + 0.01 && r < s.rp - 0.01) {
      EXPECT_NE(assigned[k], -1) << "cell " << k + 1 << " r " << r;
    }
    if (r < s.rw - 0.01 || r > s.rp + 0.01) {
      EXPECT_EQ(assigned[k], -1) << "cell " << k + 1 << " r " << r;
    }
  }
  EXPECT_GT(outside, 50u);
  EXPECT_GT(inDrawers, 200u);
  EXPECT_EQ(localRows, 3 * inDrawers);
  EXPECT_EQ(index.find("cells")->asNumber(), 600);
  EXPECT_EQ(index.find("outside")->asNumber(), static_cast<double>(outside));
  EXPECT_EQ(index.find("assigned")->asNumber(), static_cast<double>(inDrawers));
  EXPECT_EQ(index.find("outside_cells")->size(), outside);
  double lobeCells = 0, gyrusCells = 0;
  for (const Json& l : index.find("lobes")->asArray()) lobeCells += l.find("cells")->asNumber();
  for (const Json& g : index.find("gyri")->asArray()) gyrusCells += g.find("cells")->asNumber();
  EXPECT_EQ(lobeCells, static_cast<double>(inDrawers));
  EXPECT_EQ(gyrusCells, static_cast<double>(inDrawers));
  // The tree: lobe / gyrus / ME / fe-NNNNNN.swc.
  EXPECT_TRUE(fs::exists(dir / "drawers" / "Lobe_A" / "Gyrus_1" / "Gyrus_1.1"));
  // inspect validates a drawer file cell by cell.
  const std::string first =
      (dir / "drawers" / index.find("elements")->asArray()[0].find("file")->asString()).string();
  const auto inspect = test::runCli("inspect '" + first + "'", dir);
  ASSERT_EQ(inspect.code, 0) << inspect.err;
  auto summary = parseJson(inspect.out);
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->find("kind")->asString(), "swc");
  EXPECT_EQ(summary->find("units")->asString(), "mm");
  EXPECT_EQ(summary->find("cells")->asNumber(),
            index.find("elements")->asArray()[0].find("cells")->asNumber());
}

// A template pyramidal cell (um): soma at the origin, an apical trunk of 600 um along +y with a small
// wiggle and an oblique branch, four basal dendrites of 150 um in the x-z plane, an axon down.
SwcFile templateCell() {
  SwcFile f;
  f.comments = {" synthetic pyramidal template, um"};
  SwcCell c;
  auto add = [&](int type, Eigen::Vector3d x, double r, int parent) {
    SwcPoint p;
    p.id = static_cast<long long>(c.points.size()) + 1;
    p.type = type;
    p.position = x;
    p.radius = r;
    p.parent = parent;
    c.points.push_back(p);
    return static_cast<int>(c.points.size()) - 1;
  };
  int prev = add(1, {0, 0, 0}, 10, -1);
  for (int k = 1; k <= 30; ++k)
    prev = add(4, {3 * std::sin(k * 0.7), 20.0 * k, 3 * std::cos(k * 0.5)}, 2, prev);
  int oblique = 10;
  for (int k = 1; k <= 5; ++k) oblique = add(4, {20.0 * k, 200 + 10.0 * k, 0}, 1, oblique);
  for (int b = 0; b < 4; ++b) {
    int q = 0;
    for (int k = 1; k <= 6; ++k)
      q = add(3, {25.0 * k * std::cos(b * M_PI / 2), -3.0 * k, 25.0 * k * std::sin(b * M_PI / 2)}, 1, q);
  }
  int a = 0;
  for (int k = 1; k <= 5; ++k) a = add(2, {0, -40.0 * k, 0}, 0.5, a);
  f.cells.push_back(c);
  return f;
}

double degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
}

TEST(NeuronsPlace, SomataInTheirElementsApicalRadialPointsInShellDensityPerGyrus) {
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("neurons_place");
  const test::ShellSector s = shell();
  ASSERT_TRUE(io::writeFileAtomic((dir / "cell.swc").string(), writeSwc(templateCell())).isOk());
  const double density = 4, w0 = 0.2, w1 = 0.6;
  const std::string args = "neurons place --model '" + m.json.string() + "' --cell '" +
                           (dir / "cell.swc").string() + "' --density 4 --layer 0.2:0.6 --seed 5 --out '";
  const auto run = test::runCli(args + (dir / "a").string() + "'", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  Json index;
  const auto drawers = readDrawers(dir / "a", index);
  PointLocator locator(m.model);
  std::vector<double> angles;
  size_t neurite = 0, inShell = 0, cells = 0;
  for (const Drawer& d : drawers)
    for (size_t c = 0; c < d.file.cells.size(); ++c) {
      ++cells;
      const SwcCell& cell = d.file.cells[c];
      const Eigen::Vector3d soma = cell.points[0].position;
      Eigen::Vector3d p;
      EXPECT_TRUE(locator.invert(d.element, soma, p, 1e-9)) << "soma in its element " << d.element;
      EXPECT_LT((p - d.somaUvw[c]).cwiseAbs().maxCoeff(), 1e-8);
      const double r = soma.norm();
      EXPECT_GE(r, s.rw + w0 * (s.rp - s.rw) - 1e-6);
      EXPECT_LE(r, s.rw + w1 * (s.rp - s.rw) + 1e-6);
      Eigen::Vector3d apical = Eigen::Vector3d::Zero();
      for (size_t i = 1; i < cell.points.size(); ++i) {
        const double ri = cell.points[i].position.norm();
        ++neurite;
        if (ri >= s.rw - 1e-6 && ri <= s.rp + 1e-6) ++inShell;
        if (cell.points[i].type == kSwcApical) apical += cell.points[i].position - soma;
      }
      angles.push_back(degrees(apical, soma));  // the radial direction: the shell's w
      EXPECT_EQ(cell.points.size(), templateCell().cells[0].points.size());
    }
  ASSERT_GT(cells, 1000u);
  std::sort(angles.begin(), angles.end());
  const double p95 = angles[static_cast<size_t>(0.95 * (angles.size() - 1))];
  EXPECT_LE(p95, 5.0) << "apical axis vs local w, p95 (degrees)";
  EXPECT_GE(static_cast<double>(inShell) / neurite, 0.99) << inShell << " of " << neurite;
  // Density per gyrus: gyrus g is ME column g (u in [0, 0.5] or [0.5, 1]), the layer a range of radius.
  const double r0 = s.rw + w0 * (s.rp - s.rw), r1 = s.rw + w1 * (s.rp - s.rw);
  for (const Json& g : index.find("gyri")->asArray()) {
    const int id = static_cast<int>(g.find("id")->asNumber());
    const double ta = s.theta0 + (id - 1) * 0.5 * (s.theta1 - s.theta0),
                 tb = ta + 0.5 * (s.theta1 - s.theta0);
    const double volume =
        (r1 * r1 * r1 - r0 * r0 * r0) / 3 * (std::cos(ta) - std::cos(tb)) * (s.phi1 - s.phi0);
    EXPECT_NEAR(g.find("cells")->asNumber() / volume / density, 1.0, 0.05) << "gyrus " << id;
  }
  std::printf("place: %zu cells, apical p95 %.3f deg, %.5f of neurite points in the shell\n", cells, p95,
              static_cast<double>(inShell) / neurite);
  // Reproducible: the same seed gives the same bytes, another seed other somata.
  const auto again = test::runCli(args + (dir / "b").string() + "'", dir);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(test::slurp(dir / "a" / "index.json").size(), test::slurp(dir / "b" / "index.json").size());
  const std::string file = index.find("elements")->asArray()[0].find("file")->asString();
  EXPECT_TRUE(test::slurp(dir / "a" / file) == test::slurp(dir / "b" / file));
  const auto other =
      test::runCli("neurons place --model '" + m.json.string() + "' --cell '" + (dir / "cell.swc").string() +
                       "' --density 4 --layer 0.2:0.6 --seed 6 --out '" + (dir / "c").string() + "'",
                   dir);
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_FALSE(test::slurp(dir / "a" / file) == test::slurp(dir / "c" / file));
}

// The real cell (tools/nrn_to_swc.py on Debian's pyramid.nrn: an apical tree rising 0.9 mm, basal dendrites
// 0.3 mm down) placed in the middle of the 3 mm shell: the same measures as above.
TEST(NeuronsPlace, RealPyramidalCellFollowsTheShell) {
  if (!fs::exists("/usr/share/nrn/demo/pyramid.nrn") ||
      std::system("/usr/bin/python3 -c 'import neuron' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-neuron missing (tools/install_deps.sh installs it)";
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("neurons_place_pyramid");
  const std::string convert = std::string("/usr/bin/python3 ") + BF_SOURCE_DIR +
                              "/tools/nrn_to_swc.py --apical dendrite_1 /usr/share/nrn/demo/pyramid.nrn " +
                              (dir / "pyramid.swc").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(convert.c_str()), 0);
  const auto run = test::runCli("neurons place --model '" + m.json.string() + "' --cell '" +
                                    (dir / "pyramid.swc").string() +
                                    "' --density 0.5 --layer 0.3:0.5 --out '" + (dir / "o").string() + "'",
                                dir);
  ASSERT_EQ(run.code, 0) << run.err;
  Json index;
  const auto drawers = readDrawers(dir / "o", index);
  const test::ShellSector s = shell();
  PointLocator locator(m.model);
  std::vector<double> angles;
  size_t neurite = 0, inShell = 0;
  for (const Drawer& d : drawers)
    for (const SwcCell& cell : d.file.cells) {
      const Eigen::Vector3d soma = cell.points[0].position;
      Eigen::Vector3d p;
      EXPECT_TRUE(locator.invert(d.element, soma, p, 1e-9));
      Eigen::Vector3d apical = Eigen::Vector3d::Zero();
      for (size_t i = 1; i < cell.points.size(); ++i) {
        const double r = cell.points[i].position.norm();
        ++neurite;
        inShell += r >= s.rw - 1e-6 && r <= s.rp + 1e-6;
        if (cell.points[i].type == kSwcApical) apical += cell.points[i].position - soma;
      }
      angles.push_back(degrees(apical, soma));
    }
  ASSERT_GT(angles.size(), 100u);
  std::sort(angles.begin(), angles.end());
  const double p95 = angles[static_cast<size_t>(0.95 * (angles.size() - 1))];
  EXPECT_LE(p95, 5.0);
  EXPECT_GE(static_cast<double>(inShell) / neurite, 0.99);
  std::printf("pyramid placed: %zu cells, %zu neurite points, apical p95 %.3f deg, %.5f in the shell\n",
              angles.size(), neurite, p95, static_cast<double>(inShell) / neurite);
}

TEST(NeuronsPlace, PerElementFillsEveryElementOfTheLayer) {
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("neurons_place_per_element");
  ASSERT_TRUE(io::writeFileAtomic((dir / "cell.swc").string(), writeSwc(templateCell())).isOk());
  // The layer 0.6:0.9 meets only the outer layer of elements (w in [0.5, 1]).
  const auto run =
      test::runCli("neurons place --model '" + m.json.string() + "' --cell '" + (dir / "cell.swc").string() +
                       "' --per-element 3 --layer 0.6:0.9 --out '" + (dir / "o").string() + "'",
                   dir);
  ASSERT_EQ(run.code, 0) << run.err;
  Json index;
  const auto drawers = readDrawers(dir / "o", index);
  size_t outer = 0;
  for (const HexElement& e : m.model.elements) outer += e.w[0] >= 0.5;
  EXPECT_EQ(drawers.size(), outer);
  for (const Drawer& d : drawers) {
    EXPECT_EQ(d.file.cells.size(), 3u);
    EXPECT_GE(m.model.elements[d.element - 1].w[0], 0.5);
    for (const Eigen::Vector3d& p : d.somaUvw) {
      EXPECT_GE(p.z(), 0.2 - 1e-12);  // w 0.6..0.9 of the ME is 0.2..0.8 of an element spanning 0.5..1
      EXPECT_LE(p.z(), 0.8 + 1e-12);
    }
  }
}

// Somata 0.1 mm under the pial (layer 0.95:1 of a 3 mm shell) with a 600 um apical trunk: the trunk's top
// leaves the ME and is clamped onto the pial surface (counted in clamped_points), never outside the shell.
TEST(NeuronsPlace, PointsPastThePialAreClampedOntoIt) {
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("neurons_place_clamped");
  ASSERT_TRUE(io::writeFileAtomic((dir / "cell.swc").string(), writeSwc(templateCell())).isOk());
  const auto run =
      test::runCli("neurons place --model '" + m.json.string() + "' --cell '" + (dir / "cell.swc").string() +
                       "' --per-element 2 --layer 0.95:1 --out '" + (dir / "o").string() + "'",
                   dir);
  ASSERT_EQ(run.code, 0) << run.err;
  Json index;
  const auto drawers = readDrawers(dir / "o", index);
  const test::ShellSector s = shell();
  double maxR = 0;
  size_t atPial = 0;
  for (const Drawer& d : drawers)
    for (const SwcCell& cell : d.file.cells)
      for (const SwcPoint& p : cell.points) {
        maxR = std::max(maxR, p.position.norm());
        atPial += std::abs(p.position.norm() - s.rp) < 1e-3;
      }
  EXPECT_GT(index.find("clamped_points")->asNumber(), 0);
  // Most clamped points lie on the pial; the others at the sector's sides (somata near its border).
  EXPECT_GE(static_cast<double>(atPial), 0.95 * index.find("clamped_points")->asNumber());
  EXPECT_LE(maxR, s.rp + 1e-4) << "the tricubic pial face deviates from the sphere by less than this";
  std::printf("clamped: %g points, max radius %.6f mm (pial %g)\n", index.find("clamped_points")->asNumber(),
              maxR, s.rp);
}

TEST(NeuronsCli, RefusesBadInputWithOneLineAndWritesNothing) {
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("neurons_bad");
  ASSERT_TRUE(io::writeFileAtomic((dir / "cell.swc").string(), writeSwc(templateCell())).isOk());
  ASSERT_TRUE(io::writeFileAtomic((dir / "two.swc").string(), "1 1 0 0 0 1 -1\n2 1 5 0 0 1 -1\n").isOk());
  ASSERT_TRUE(io::writeFileAtomic((dir / "bad.swc").string(), "1 1 0 0 0 1 -1\n2 3 0 0 0 -1 1\n").isOk());
  fs::create_directories(dir / "mine");
  ASSERT_TRUE(io::writeFileAtomic((dir / "mine" / "notes.txt").string(), "keep me").isOk());
  const std::string model = " --model '" + m.json.string() + "'",
                    cell = " --cell '" + (dir / "cell.swc").string() + "'";
  const std::string out = " --out '" + (dir / "out").string() + "'";
  const struct {
    std::string args, message;
  } cases[] = {
      {"neurons place --model '" + (dir / "none.json").string() + "'" + cell + " --density 1" + out,
       "none.json: cannot open"},
      {"neurons assign --model '" + (dir / "none.json").string() + "' --swc '" + (dir / "cell.swc").string() +
           "'" + out,
       "none.json: cannot open"},
      {"neurons place" + model + " --cell '" + (dir / "two.swc").string() + "' --density 1" + out,
       "two.swc: line 2: a second root (parent -1; the first is on line 1): a template cell has exactly one "
       "root"},
      {"neurons assign" + model + " --swc '" + (dir / "bad.swc").string() + "'" + out,
       "bad.swc: line 2: negative radius -1"},
      {"neurons assign" + model + " --swc '" + (dir / "nothing.swc").string() + "'" + out,
       "nothing.swc: no such file or folder"},
      {"neurons place" + model + cell + " --density 1 --layer 0.5:0.2" + out,
       "--layer: expected W0:W1 with 0 <= W0 < W1 <= 1, got 0.5:0.2"},
      {"neurons place" + model + cell + " --density 1 --layer a:b" + out, "--layer: expected W0:W1"},
      {"neurons place" + model + cell + " --density 1 --layer 0:1.5" + out, "--layer: expected W0:W1"},
      {"neurons place" + model + cell + " --density 1 --per-element 2" + out,
       "give one of --density PER_MM3 and --per-element N"},
      {"neurons place" + model + cell + out, "give one of --density PER_MM3 and --per-element N"},
      {"neurons place" + model + cell + " --density -3" + out, "--density: expected a positive number"},
      {"neurons place" + model + cell + " --per-element 0" + out,
       "--per-element: expected an integer in 1..1000000"},
      {"neurons place" + model + cell + " --density 1e9" + out, "the population would exceed"},
      {"neurons place" + model + cell + " --density 1 --seed -1" + out,
       "--seed: expected a non-negative integer"},
      {"neurons place" + model + cell + " --density 1 --out '" + (dir / "mine").string() + "'",
       "mine: not empty and holds no index.json: refusing to replace it"},
      {"neurons sort" + model, "unknown subcommand 'sort'"},
  };
  for (const auto& c : cases) {
    const auto run = test::runCli(c.args, dir);
    EXPECT_EQ(run.code, 1) << c.args;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.args << "\n" << run.err;
    EXPECT_EQ(run.err.find("brainforest: neurons"), 0u) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line: " << run.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args;
  }
  EXPECT_EQ(test::slurp(dir / "mine" / "notes.txt"), "keep me");
  // inspect names the line and the problem.
  const auto inspect = test::runCli("inspect '" + (dir / "bad.swc").string() + "'", dir);
  EXPECT_EQ(inspect.code, 1);
  EXPECT_NE(inspect.err.find("bad.swc: line 2: negative radius -1"), std::string::npos) << inspect.err;
}

}  // namespace
}  // namespace bf
