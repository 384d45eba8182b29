// `brainforest anatomy` on the folded phantom (tests/support/anatomy_phantom.h),
// whose fundi, crests, medial wall and columns are analytic, and on the bad
// inputs the issue lists: each rejected with one line, leaving no output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../support/anatomy_phantom.h"
#include "anatomy/anatomy_json.h"
#include "core/json.h"
#include "cli_runner.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "io/nifti_io.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 1e300;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

const test::AnatomyPhantom& phantom() {
  static const test::AnatomyPhantom ph = test::makeAnatomyPhantom();
  return ph;
}

// The phantom's files in `dir`: white.ply, pial.ply, atlas.nii.gz, atlas.txt.
void writePhantom(const fs::path& dir, const TriangleMesh& white, const TriangleMesh& pial, const std::string& table) {
  const test::AnatomyPhantom& ph = phantom();
  ASSERT_TRUE(io::writeSurfaceByExtension((dir / "white.ply").string(), white).isOk());
  ASSERT_TRUE(io::writeSurfaceByExtension((dir / "pial.ply").string(), pial).isOk());
  ASSERT_TRUE(io::writeLabelVolume((dir / "atlas.nii.gz").string(), ph.atlas).isOk());
  ASSERT_TRUE(io::writeFileAtomic((dir / "atlas.txt").string(), table).isOk());
}

std::string anatomyArgs(const fs::path& dir, const std::string& extra = "") {
  return "anatomy --quiet --pial '" + (dir / "pial.ply").string() + "' --white '" + (dir / "white.ply").string() +
         "' --atlas '" + (dir / "atlas.nii.gz").string() + "' --atlas-table '" + (dir / "atlas.txt").string() +
         "' --out '" + (dir / "out").string() + "' " + extra;
}

TEST(AnatomyCli, SameInputGivesTheSameBytes) {
  // The stage runs threads (the GIFTI files beside anatomy.json, the parallel steps): two runs into two
  // folders, at 8 threads and at 1, every file compared byte for byte (the timings are in the stdout summary,
  // not in the files).
  const test::AnatomyPhantom& ph = phantom();
  ASSERT_TRUE(ph.status.isOk()) << ph.status.message();
  const fs::path dir = test::scratchDir("anatomy_bytes");
  writePhantom(dir, ph.white, ph.pial, ph.tableText);
  const test::CliRun first = test::runCli(anatomyArgs(dir), dir, "BRAINFOREST_THREADS=8 ");
  ASSERT_EQ(first.code, 0) << first.err;
  fs::rename(dir / "out", dir / "first");
  const test::CliRun second = test::runCli(anatomyArgs(dir), dir, "BRAINFOREST_THREADS=1 ");
  ASSERT_EQ(second.code, 0) << second.err;
  for (const char* f : {"pial.surf.gii", "white.surf.gii", "pial.gyri.label.gii", "white.gyri.label.gii",
                        "white.columns.func.gii", "pial.columns.func.gii", "anatomy.json"})
    EXPECT_TRUE(test::slurp(dir / "first" / f) == test::slurp(dir / "out" / f)) << f;
}

TEST(AnatomyCli, PhantomBordersOnTheFundiLinesOnTheCrests) {
  const test::AnatomyPhantom& ph = phantom();
  ASSERT_TRUE(ph.status.isOk()) << ph.status.message();
  const fs::path dir = test::scratchDir("anatomy_phantom");
  writePhantom(dir, ph.white, ph.pial, ph.tableText);
  const test::CliRun r = test::runCli(anatomyArgs(dir), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"pial.surf.gii", "white.surf.gii", "pial.gyri.label.gii", "white.gyri.label.gii",
                        "white.columns.func.gii", "pial.columns.func.gii", "anatomy.json"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  auto text = io::readTextFile((dir / "out" / "anatomy.json").string());
  ASSERT_TRUE(text.isOk());
  auto anatomy = parseAnatomyJson(*text);
  ASSERT_TRUE(anatomy.isOk()) << anatomy.message();
  ASSERT_EQ(anatomy->gyri.size(), ph.gyri.size());

  // Borders on the analytic fundi, both surfaces; every border on a fundus.
  std::vector<double> white, pial;
  for (const auto& b : anatomy->boundaries) {
    EXPECT_TRUE(b.onFundus) << b.gyrusA << "-" << b.gyrusB;
    for (const auto& p : b.white) white.push_back(ph.distanceToFundus(p, test::PhantomSurface::White));
    for (const auto& p : b.pial) pial.push_back(ph.distanceToFundus(p, test::PhantomSurface::Pial));
  }
  EXPECT_EQ(anatomy->boundaries.size(), static_cast<size_t>(ph.N()));
  EXPECT_LE(percentile(white, 0.95), 1.0) << "median " << percentile(white, 0.5);
  EXPECT_LE(percentile(pial, 0.95), 1.0) << "median " << percentile(pial, 0.5);
  std::printf("phantom borders to fundi: white p50 %.3f p95 %.3f max %.3f mm, pial p50 %.3f p95 %.3f max %.3f mm\n",
              percentile(white, 0.5), percentile(white, 0.95), percentile(white, 1), percentile(pial, 0.5),
              percentile(pial, 0.95), percentile(pial, 1));

  // Lines of symmetry of the bands (the caps' crest is a pole, a point) on their crest circles, spanning the
  // gyrus from one edge of the medial wall to the other.
  for (const Gyrus& g : anatomy->gyri) {
    const int j = g.id - 1;  // crest circle index
    if (j == 0 || j == ph.N()) continue;
    for (int s = 0; s < 2; ++s) {
      const Polyline3& line = s == 0 ? g.symmetryWhite : g.symmetryPial;
      ASSERT_GE(line.size(), 10u) << g.name;
      // Distances to the crest circle, and those of the points more than 8 mm (along the line) from its ends.
      std::vector<double> d, interior, along(line.size(), 0.0);
      for (size_t i = 1; i < line.size(); ++i) along[i] = along[i - 1] + (line[i] - line[i - 1]).norm();
      for (size_t i = 0; i < line.size(); ++i) {
        d.push_back(ph.distanceToCircle(line[i], ph.crests[s][j]));
        if (along[i] > 8 && along.back() - along[i] > 8) interior.push_back(d.back());
      }
      // The bound, 1 mm p95 over the whole line, on both surfaces (the pial line is the white one carried
      // along the columns, so a bias of the white borders would show on it amplified by the offset).
      EXPECT_LE(percentile(d, 0.95), 1.0) << g.name << (s ? " pial" : " white");
      EXPECT_LE(percentile(interior, 0.95), 1.0) << g.name << (s ? " pial" : " white");
      std::printf("phantom %s line of symmetry (%s) to crest: p50 %.3f p95 %.3f mm (away from the ends p95 %.3f)\n",
                  g.name.c_str(), s ? "pial" : "white", percentile(d, 0.5), percentile(d, 0.95),
                  percentile(interior, 0.95));
      // Spans the gyrus: its two ends within 3 mm of the wedge's edges (azimuth 150 and 210 degrees).
      auto azimuth = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d q = p - ph.options.centre;
        double a = std::atan2(q.y(), q.x()) * 180 / M_PI;
        return a < 0 ? a + 360 : a;
      };
      const double a0 = azimuth(line.front()), a1 = azimuth(line.back());
      const double lo = std::min(a0, a1), hi = std::max(a0, a1);
      const double rho = ph.crests[s][j].rho;
      EXPECT_LE((180 - ph.options.wedgeHalfAngleDeg - lo) * M_PI / 180 * rho, 3.0) << g.name;
      EXPECT_LE((hi - (180 + ph.options.wedgeHalfAngleDeg)) * M_PI / 180 * rho, 3.0) << g.name;
    }
  }

  // Every gyrus a disk, the medial wall out, the rest in, on both surfaces.
  for (const char* surface : {"white", "pial"}) {
    auto labels = io::readGiftiLabels((dir / "out" / (std::string(surface) + ".gyri.label.gii")).string());
    ASSERT_TRUE(labels.isOk()) << labels.message();
    const TriangleMesh& mesh = std::string(surface) == "white" ? ph.white : ph.pial;
    ASSERT_EQ(labels->keys.size(), mesh.vertices.size());
    int wall = 0, wallOut = 0, rest = 0, restIn = 0, agree = 0;
    const std::vector<int> truth = ph.vertexGyri();
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (truth[v] == 0) ++wall, wallOut += labels->keys[v] == 0;
      else ++rest, restIn += labels->keys[v] > 0, agree += labels->keys[v] == truth[v];
    }
    EXPECT_GE(wallOut, 0.99 * wall) << surface;
    EXPECT_GE(restIn, 0.99 * rest) << surface;
    EXPECT_GE(agree, 0.97 * rest) << surface;  // the 2 mm atlas shift undone: vertices in their analytic gyrus
    std::printf("phantom %s: medial wall excluded %.4f, neocortex kept %.4f, in the analytic gyrus %.4f\n", surface,
                double(wallOut) / wall, double(restIn) / rest, double(agree) / rest);
  }
  const Json* report = nullptr;
  auto doc = parseJson(*text);
  ASSERT_TRUE(doc.isOk());
  report = doc->find("report");
  ASSERT_NE(report, nullptr);
  EXPECT_TRUE(report->find("disks")->find("white")->asBool());
  EXPECT_TRUE(report->find("disks")->find("pial")->asBool());

  // Columns end on the pial surface at the analytic column's end, and cross nothing.
  auto columns = io::readGiftiMetrics((dir / "out" / "white.columns.func.gii").string());
  ASSERT_TRUE(columns.isOk()) << columns.message();
  ASSERT_EQ(columns->size(), 3u);
  std::vector<double> endError;
  for (size_t v = 0; v < ph.white.vertices.size(); ++v) {
    const Eigen::Vector3d end((*columns)[0].values[v], (*columns)[1].values[v], (*columns)[2].values[v]);
    endError.push_back((end - ph.columnEnd(ph.white.vertices[v])).norm());
  }
  EXPECT_LE(percentile(endError, 0.95), 0.25);
  // And traced inward from the pial vertices, at the white vertex under each (the phantom's columns are its
  // normals, and white and pial share their connectivity).
  auto inward = io::readGiftiMetrics((dir / "out" / "pial.columns.func.gii").string());
  ASSERT_TRUE(inward.isOk()) << inward.message();
  ASSERT_EQ(inward->size(), 3u);
  ASSERT_EQ((*inward)[0].values.size(), ph.pial.vertices.size());
  std::vector<double> footError;
  for (size_t v = 0; v < ph.pial.vertices.size(); ++v) {
    const Eigen::Vector3d foot((*inward)[0].values[v], (*inward)[1].values[v], (*inward)[2].values[v]);
    footError.push_back((foot - ph.white.vertices[v]).norm());
  }
  EXPECT_LE(percentile(footError, 0.95), 0.25);
  const Json* c = report->find("columns");
  EXPECT_EQ(c->find("crossing_white")->asNumber(), 0);
  EXPECT_EQ(c->find("crossing_pial")->asNumber(), 0);
  EXPECT_EQ(c->find("folded_triangles")->asNumber(), 0);
  EXPECT_LE(c->find("max_end_distance_mm")->asNumber(), 1e-3);
  std::printf("phantom columns: end vs analytic p50 %.3f p95 %.3f mm\n", percentile(endError, 0.5),
              percentile(endError, 0.95));
}

// A rejected input: exit 1, one line naming `expect`, and nothing in the output folder.
void expectRejected(const fs::path& dir, const std::string& extra, const std::string& expect) {
  const test::CliRun r = test::runCli(anatomyArgs(dir, extra), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(!fs::exists(dir / "out") || fs::is_empty(dir / "out")) << "partial output";
}

TEST(AnatomyCli, RejectsASurfaceThatIsNotClosed) {
  const test::AnatomyPhantom& ph = phantom();
  const fs::path dir = test::scratchDir("anatomy_open");
  TriangleMesh open = ph.pial;
  open.triangles.pop_back();
  writePhantom(dir, ph.white, open, ph.tableText);
  expectRejected(dir, "", "pial.ply: not a closed surface (3 boundary edges)");
}

TEST(AnatomyCli, RejectsTheWhiteOutsideThePial) {
  const test::AnatomyPhantom& ph = phantom();
  const fs::path dir = test::scratchDir("anatomy_swapped");
  writePhantom(dir, ph.pial, ph.white, ph.tableText);  // the two swapped
  expectRejected(dir, "", "the white surface is not inside the pial surface");
}

TEST(AnatomyCli, RejectsAnAtlasThatDoesNotOverlap) {
  const test::AnatomyPhantom& ph = phantom();
  const fs::path dir = test::scratchDir("anatomy_far_atlas");
  writePhantom(dir, ph.white, ph.pial, ph.tableText);
  expectRejected(dir, "--atlas-shift 200,0,0", "the atlas does not overlap the surfaces");
}

TEST(AnatomyCli, RejectsATableThatLacksTheAtlasLabels) {
  const test::AnatomyPhantom& ph = phantom();
  const fs::path dir = test::scratchDir("anatomy_short_table");
  std::string table = ph.tableText;
  table = table.substr(table.find('\n') + 1);  // the first label's line dropped
  writePhantom(dir, ph.white, ph.pial, table);
  expectRejected(dir, "", "is not in the table");
}

TEST(AnatomyCli, RejectsTheOtherHemispheresAtlasSide) {
  const test::AnatomyPhantom& ph = phantom();
  const fs::path dir = test::scratchDir("anatomy_other_side");
  writePhantom(dir, ph.white, ph.pial, ph.tableText);
  expectRejected(dir, "--hemisphere left", "labels at the surfaces are of the right hemisphere");
}

TEST(AnatomyCli, RejectsNonFiniteCoordinates) {
  const test::AnatomyPhantom& ph = phantom();
  const fs::path dir = test::scratchDir("anatomy_nan");
  writePhantom(dir, ph.white, ph.pial, ph.tableText);
  // An OBJ with one coordinate "nan".
  std::ofstream obj(dir / "white.obj");
  for (size_t v = 0; v < ph.white.vertices.size(); ++v) {
    const auto& p = ph.white.vertices[v];
    if (v == 7) obj << "v nan " << p.y() << " " << p.z() << "\n";
    else obj << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  for (const auto& t : ph.white.triangles) obj << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  obj.close();
  const std::string args = "anatomy --quiet --pial '" + (dir / "pial.ply").string() + "' --white '" +
                           (dir / "white.obj").string() + "' --atlas '" + (dir / "atlas.nii.gz").string() +
                           "' --atlas-table '" + (dir / "atlas.txt").string() + "' --out '" + (dir / "out").string() + "'";
  const test::CliRun r = test::runCli(args, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("white.obj"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace bf

namespace bf {
namespace {

// --columns offset on the fused-sulcus phantom: the pial written is the white's triangles grown outward, the
// input kept beside it; columns straight and unfolded; the pial's gyri the white's, disks; every pial vertex
// on the input pial (its ray's end) within the input's sag; a bad value refused.
TEST(AnatomyCli, OffsetColumnsGrowThePialFromTheWhite) {
  test::PhantomOptions o;
  o.fusedFundus = 2;
  const test::AnatomyPhantom ph = test::makeAnatomyPhantom(o);
  ASSERT_TRUE(ph.status.isOk()) << ph.status.message();
  const fs::path dir = test::scratchDir("anatomy_offset");
  ASSERT_TRUE(io::writeSurfaceByExtension((dir / "white.ply").string(), ph.white).isOk());
  ASSERT_TRUE(io::writeSurfaceByExtension((dir / "pial.ply").string(), ph.pial).isOk());
  ASSERT_TRUE(io::writeLabelVolume((dir / "atlas.nii.gz").string(), ph.atlas).isOk());
  ASSERT_TRUE(io::writeFileAtomic((dir / "atlas.txt").string(), ph.tableText).isOk());
  const test::CliRun r = test::runCli(anatomyArgs(dir, "--columns offset"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto white = io::readGiftiSurface((dir / "out" / "white.surf.gii").string());
  auto pial = io::readGiftiSurface((dir / "out" / "pial.surf.gii").string());
  auto input = io::readGiftiSurface((dir / "out" / "pial.input.surf.gii").string());
  ASSERT_TRUE(white && pial && input);
  EXPECT_EQ(pial->triangles, white->triangles);
  EXPECT_EQ(input->vertices.size(), ph.pial.vertices.size());
  auto whiteLabels = io::readGiftiLabels((dir / "out" / "white.gyri.label.gii").string());
  auto pialLabels = io::readGiftiLabels((dir / "out" / "pial.gyri.label.gii").string());
  ASSERT_TRUE(whiteLabels && pialLabels);
  EXPECT_EQ(whiteLabels->keys, pialLabels->keys);
  auto text = io::readTextFile((dir / "out" / "anatomy.json").string());
  ASSERT_TRUE(text.isOk());
  auto doc = parseJson(*text);
  ASSERT_TRUE(doc.isOk());
  const Json* report = doc->find("report");
  ASSERT_NE(report, nullptr);
  EXPECT_EQ(report->find("columns")->find("folded_triangles")->asNumber(), 0);
  EXPECT_TRUE(report->find("disks")->find("pial")->asBool());
  const Json* offset = report->find("pial_offset");
  ASSERT_NE(offset, nullptr);
  // The phantom's pial is exactly reachable along every column (its banks' offsets meet in a crease).
  EXPECT_LT(offset->find("distance_to_input_pial_mm")->find("p95")->asNumber(), 0.01);
  EXPECT_NEAR(offset->find("thickness_mm")->find("median")->asNumber(), o.thickness, 0.01);

  const test::CliRun bad = test::runCli(anatomyArgs(dir, "--columns straight"), dir);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("--columns must be offset or laplace, got 'straight'"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace bf
