// `brainforest curvature` (native/cli/curvature_command.cpp): outputs in each
// format checked against the analytic sphere, Connectome Workbench as a peer
// reader of the GIFTI output (when wb_command is installed), and one test per
// kind of bad input checking its message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cli_runner.h"
#include "feature_meshes.h"
#include "io/mesh_reader.h"
#include "io/obj_io.h"
#include "io/ply_io.h"

namespace {

using namespace bf;
using bf::test::runCli;
using bf::test::scratchDir;

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// The sphere as an ASCII GIFTI surface, written independently of our code.
void writeAsciiGiftiSurface(const std::filesystem::path& p, const TriangleMesh& m) {
  std::ofstream o(p);
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<GIFTI Version=\"1.0\" NumberOfDataArrays=\"2\">\n"
    << "<DataArray Intent=\"NIFTI_INTENT_POINTSET\" DataType=\"NIFTI_TYPE_FLOAT32\" ArrayIndexingOrder=\"RowMajorOrder\" "
       "Dimensionality=\"2\" Dim0=\"" << m.vertices.size() << "\" Dim1=\"3\" Encoding=\"ASCII\" Endian=\"LittleEndian\" "
       "ExternalFileName=\"\" ExternalFileOffset=\"\">\n<Data>";
  o.precision(9);
  for (const auto& v : m.vertices) o << v.x() << " " << v.y() << " " << v.z() << "\n";
  o << "</Data>\n</DataArray>\n<DataArray Intent=\"NIFTI_INTENT_TRIANGLE\" DataType=\"NIFTI_TYPE_INT32\" "
       "ArrayIndexingOrder=\"RowMajorOrder\" Dimensionality=\"2\" Dim0=\"" << m.triangles.size()
    << "\" Dim1=\"3\" Encoding=\"ASCII\" Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n<Data>";
  for (const auto& t : m.triangles) o << t[0] << " " << t[1] << " " << t[2] << "\n";
  o << "</Data>\n</DataArray>\n</GIFTI>\n";
}

// The table under the header; `scale` gets the '#' line above it (what the features were measured at).
std::vector<std::vector<double>> csvRows(const std::string& text, std::string& header, std::string* scale = nullptr) {
  std::istringstream in(text);
  std::getline(in, header);
  if (header.rfind("#", 0) == 0) {
    if (scale) *scale = header;
    std::getline(in, header);
  }
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(FeatureCli, CsvHasTheHeaderAndTheSphereCurvatures) {
  const auto dir = scratchDir("feature_cli_csv");
  const test::TestSurface s = test::sphereSurface(10, 24);
  ASSERT_TRUE(io::writeObjMesh((dir / "sphere.obj").string(), s.mesh));
  auto r = runCli("curvature --mesh " + q(dir / "sphere.obj") + " --smooth 0 --rings 2 --out " + q(dir / "c.csv") +
                      " --extremal-points " + q(dir / "p.csv"),
                  dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"command\":\"curvature\""), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("[curvature] principal curvatures"), std::string::npos) << r.err;  // progress on stderr
  std::string header, scale;
  const auto rows = csvRows(test::slurp(dir / "c.csv"), header, &scale);
  EXPECT_EQ(scale, "# smoothing: none; rings 2");
  EXPECT_EQ(header, "x,y,z,k1,k2,mean,gauss,curvedness,shape_index,e_max,e_min,region,d1x,d1y,d1z,d2x,d2y,d2z");
  ASSERT_EQ(rows.size(), s.mesh.vertices.size());
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 18u);
    EXPECT_GE(row[3], row[4]);                          // k1 >= k2
    EXPECT_NEAR(row[3], 0.1, 0.005);                    // 1/R, 1/mm
    EXPECT_NEAR(row[5], 0.5 * (row[3] + row[4]), 1e-8);
    EXPECT_NEAR(row[7], std::sqrt(0.5 * (row[3] * row[3] + row[4] * row[4])), 1e-8);
    EXPECT_GT(row[8], 0.9);                             // cap
    EXPECT_EQ(row[11], 1.0);                            // protrusion
    const Eigen::Vector3d p(row[0], row[1], row[2]), d1(row[12], row[13], row[14]), d2(row[15], row[16], row[17]);
    EXPECT_NEAR(d1.norm(), 1.0, 1e-6);
    EXPECT_NEAR(d2.norm(), 1.0, 1e-6);
    EXPECT_NEAR(d1.dot(d2), 0.0, 1e-6);
    EXPECT_NEAR(d1.dot(p.normalized()), 0.0, 0.02);    // tangent
  }
  EXPECT_EQ(test::slurp(dir / "p.csv").rfind("x,y,z,kind,vertex,region,curvature\n", 0), 0u);
}

// --order 4: the quartic fit (a 1-ring falls back to order 2 everywhere, 2 rings fit order 4 almost everywhere).
TEST(FeatureCli, OrderFourIsFarMoreAccurateOnTheSphere) {
  const auto dir = scratchDir("feature_cli_order");
  const test::TestSurface s = test::sphereSurface(10, 24);
  ASSERT_TRUE(io::writeObjMesh((dir / "sphere.obj").string(), s.mesh));
  auto medianError = [&](const std::string& csv) {
    std::string header;
    std::vector<double> e;
    for (const auto& row : csvRows(test::slurp(dir / csv), header)) e.push_back(std::abs(row[5] - 0.1));
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return e[e.size() / 2];
  };
  // The raw fits (the premise: the fit's own accuracy, not the millimetre scale's).
  auto r2 = runCli("curvature --quiet --smooth 0 --rings 2 --fit interpolate --mesh " + q(dir / "sphere.obj") + " --out " + q(dir / "o2.csv"), dir);
  auto r4 = runCli("curvature --quiet --smooth 0 --rings 2 --mesh " + q(dir / "sphere.obj") + " --order 4 --out " + q(dir / "o4.csv"), dir);
  ASSERT_EQ(r2.code, 0) << r2.err;
  ASSERT_EQ(r4.code, 0) << r4.err;
  EXPECT_NE(r2.out.find("\"fit_order\":2"), std::string::npos) << r2.out;
  EXPECT_NE(r4.out.find("\"fit_order\":4"), std::string::npos) << r4.out;
  EXPECT_NE(r2.out.find("\"lower_order_fits\":0"), std::string::npos) << r2.out;
  EXPECT_LT(medianError("o4.csv"), 0.01 * medianError("o2.csv"));  // H, 1/mm
  auto r1 = runCli("curvature --quiet --smooth 0 --mesh " + q(dir / "sphere.obj") + " --order 4 --rings 1 --out " + q(dir / "o1.csv"),
                   dir);
  ASSERT_EQ(r1.code, 0) << r1.err;
  EXPECT_EQ(r1.out.find("\"lower_order_fits\":0"), std::string::npos) << r1.out;
}

// --fit: on a noisy sphere approximate beats interpolate (measured, H median
// error 2x lower at 2 rings); auto, the default, chooses approximate there and
// order 4 on the clean sphere, and says so in the summary.
TEST(FeatureCli, FitApproximateAndAutoOnNoisyAndCleanSpheres) {
  const auto dir = scratchDir("feature_cli_fit");
  test::TestSurface s = test::sphereSurface(10, 24);
  ASSERT_TRUE(io::writeObjMesh((dir / "clean.obj").string(), s.mesh));
  test::addNormalNoise(s, 0.02 * test::meanEdgeLength(s.mesh), 5);
  ASSERT_TRUE(io::writeObjMesh((dir / "noisy.obj").string(), s.mesh));
  auto medianError = [&](const std::string& csv) {
    std::string header;
    std::vector<double> e;
    for (const auto& row : csvRows(test::slurp(dir / csv), header)) e.push_back(std::abs(row[5] - 0.1));
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return e[e.size() / 2];
  };
  auto run = [&](const std::string& mesh, const std::string& fit, const std::string& csv) {
    auto r = runCli("curvature --quiet --smooth 0 --rings 2 --mesh " + q(dir / mesh) + fit + " --out " + q(dir / csv), dir);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out;
  };
  run("noisy.obj", " --fit interpolate", "i.csv");
  const std::string approx = run("noisy.obj", " --fit approximate", "a.csv");
  EXPECT_NE(approx.find("\"fit\":\"approximate\""), std::string::npos) << approx;
  EXPECT_LT(medianError("a.csv"), 0.7 * medianError("i.csv"));
  const std::string noisy = run("noisy.obj", " --fit auto", "n.csv");
  EXPECT_NE(noisy.find("\"fit\":\"approximate\""), std::string::npos) << noisy;
  EXPECT_NE(noisy.find("\"fit_order\":2"), std::string::npos) << noisy;
  const std::string clean = run("clean.obj", " --fit auto", "c.csv");
  EXPECT_NE(clean.find("\"fit\":\"interpolate\""), std::string::npos) << clean;
  EXPECT_NE(clean.find("\"fit_order\":4"), std::string::npos) << clean;
  // No --fit: auto (no --order: with one, interpolate as before).
  const std::string byDefault = run("noisy.obj", "", "d.csv");
  EXPECT_NE(byDefault.find("\"fit\":\"approximate\""), std::string::npos) << byDefault;
  EXPECT_EQ(test::slurp(dir / "d.csv"), test::slurp(dir / "n.csv"));
  const std::string cleanDefault = run("clean.obj", "", "e.csv");
  EXPECT_NE(cleanDefault.find("\"fit_order\":4"), std::string::npos) << cleanDefault;
  run("clean.obj", " --fit interpolate", "ci.csv");
  EXPECT_LT(medianError("e.csv"), 0.1 * medianError("ci.csv"));  // against the sphere's 1/R, as above
}

// The default is the build's millimetre scale (features/surface_features.h): the
// CSV's '#' line and the summary say so, the rows are still the input's vertices
// (positions exactly), and --smoothed-mesh writes the copy the fit saw.  On a
// terraced sphere (10 um every 0.7 mm) the default's H is the sphere's (median
// error measured 1.9 %) where the raw 2-ring fit's is not (27 %).
TEST(FeatureCli, DefaultScaleIsTheBuildsAndSaysSo) {
  const auto dir = scratchDir("feature_cli_scale");
  test::TestSurface s = test::sphereSurface(10, 41);
  for (size_t v = 0; v < s.mesh.vertices.size(); ++v)
    s.mesh.vertices[v] += 0.01 * std::sin(2 * M_PI * s.mesh.vertices[v].y() / 0.7) * s.mesh.vertices[v].normalized();
  ASSERT_TRUE(io::writeObjMesh((dir / "terraced.obj").string(), s.mesh));
  auto r = runCli("curvature --quiet --mesh " + q(dir / "terraced.obj") + " --out " + q(dir / "d.csv") +
                      " --smoothed-mesh " + q(dir / "smoothed.obj"),
                  dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"smoothing_iterations\":100"), std::string::npos) << r.out;
  auto raw = runCli("curvature --quiet --smooth 0 --rings 2 --mesh " + q(dir / "terraced.obj") + " --out " + q(dir / "r.csv"), dir);
  ASSERT_EQ(raw.code, 0) << raw.err;
  EXPECT_NE(raw.out.find("\"smoothing_iterations\":0"), std::string::npos) << raw.out;
  auto medianError = [&](const std::string& csv, std::string* scale) {
    std::string header;
    std::vector<double> e;
    const auto rows = csvRows(test::slurp(dir / csv), header, scale);
    EXPECT_EQ(rows.size(), s.mesh.vertices.size());
    for (size_t v = 0; v < rows.size(); ++v) {
      // The obj's %.17g positions read back exactly, and the CSV's are the input's.
      EXPECT_EQ(rows[v][1], s.mesh.vertices[v].y()) << csv << " row " << v;
      e.push_back(std::abs(rows[v][5] - 0.1));
    }
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return e[e.size() / 2];
  };
  std::string scale;
  const double defaultError = medianError("d.csv", &scale), rawError = medianError("r.csv", nullptr);
  EXPECT_EQ(scale, "# smoothing: taubin iterations 100 lambda 0.5 mu -0.53; radius_mm 2");
  std::printf("terraced sphere, H median error: default %.2f %%, raw 2 rings %.2f %%\n", 1000 * defaultError,
              1000 * rawError);
  EXPECT_LT(defaultError, 0.003);
  EXPECT_GT(rawError, 0.01);
  auto smoothed = io::readMesh((dir / "smoothed.obj").string());
  ASSERT_TRUE(smoothed) << smoothed.message();
  ASSERT_EQ(smoothed->vertices.size(), s.mesh.vertices.size());
  double shift = 0;
  for (size_t v = 0; v < s.mesh.vertices.size(); ++v) shift = std::max(shift, (smoothed->vertices[v] - s.mesh.vertices[v]).norm());
  EXPECT_GT(shift, 0.0);
  EXPECT_LT(shift, 0.5);
}

TEST(FeatureCli, PlyOutputCarriesVertexProperties) {
  const auto dir = scratchDir("feature_cli_ply");
  const test::TestSurface s = test::torusSurface(10, 3, 60, 20);
  ASSERT_TRUE(io::writeObjMesh((dir / "torus.obj").string(), s.mesh));
  auto r = runCli("curvature --quiet --mesh " + q(dir / "torus.obj") + " --radius 1.5 --out " + q(dir / "t.ply"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::string bytes = test::slurp(dir / "t.ply");
  for (const char* p : {"property float k1\n", "property float shape_index\n", "property int region\n",
                        "property int region_id\n", "property float d2z\n"})
    EXPECT_NE(bytes.find(p), std::string::npos) << p;
  auto back = io::readPly((dir / "t.ply").string());
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->vertices.size(), s.mesh.vertices.size());
  EXPECT_EQ(back->triangles, s.mesh.triangles);
}

// Workbench opens the metric file, names its maps and reads the values; its own
// curvature of the same surface has our sign (its mean is biased low on
// irregular meshes, data.md: ~9 % on a sphere).
TEST(FeatureCli, WorkbenchReadsTheGiftiMetrics) {
  if (std::system("command -v wb_command > /dev/null 2>&1") != 0) GTEST_SKIP() << "wb_command not installed";
  const auto dir = scratchDir("feature_cli_gifti");
  const test::TestSurface s = test::sphereSurface(10, 24);
  writeAsciiGiftiSurface(dir / "s.surf.gii", s.mesh);
  auto r = runCli("curvature --smooth 0 --rings 2 --mesh " + q(dir / "s.surf.gii") + " --out " + q(dir / "s.func.gii"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto info = runCli("--version", dir);  // (keeps runCli's capture files fresh)
  const std::string infoCmd = "wb_command -file-information " + q(dir / "s.func.gii") + " > " + q(dir / "info.txt") + " 2>&1";
  ASSERT_EQ(std::system(infoCmd.c_str()), 0) << test::slurp(dir / "info.txt");
  const std::string infoText = test::slurp(dir / "info.txt");
  for (const char* name : {"k1", "k2", "mean", "gauss", "curvedness", "shape_index", "e_max", "region", "d1x"})
    EXPECT_NE(infoText.find(std::string(" ") + name), std::string::npos) << name << "\n" << infoText;
  const std::string statsCmd = "wb_command -metric-stats " + q(dir / "s.func.gii") + " -reduce MEAN -column k1 > " +
                               q(dir / "k1.txt") + " 2>&1";
  ASSERT_EQ(std::system(statsCmd.c_str()), 0) << test::slurp(dir / "k1.txt");
  EXPECT_NEAR(std::stod(test::slurp(dir / "k1.txt")), 0.1, 0.002);
  const std::string wbCmd = "wb_command -surface-curvature " + q(dir / "s.surf.gii") + " -mean " + q(dir / "wb.func.gii") +
                            " > /dev/null 2>&1 && wb_command -metric-stats " + q(dir / "wb.func.gii") +
                            " -reduce MEAN > " + q(dir / "wb.txt") + " 2>&1";
  ASSERT_EQ(std::system(wbCmd.c_str()), 0) << test::slurp(dir / "wb.txt");
  const double wbMean = std::stod(test::slurp(dir / "wb.txt"));
  EXPECT_GT(wbMean, 0.08);
  EXPECT_LT(wbMean, 0.11);
  (void)info;
}

struct BadCase {
  std::string args, message;
};

TEST(FeatureCli, BadInputsGiveOneClearLineAndExitOne) {
  const auto dir = scratchDir("feature_cli_bad");
  const test::TestSurface s = test::sphereSurface(5, 6);
  ASSERT_TRUE(io::writeObjMesh((dir / "ok.obj").string(), s.mesh));
  std::ofstream(dir / "broken.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                       "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n";
  std::ofstream(dir / "empty.obj") << "v 0 0 0\n";
  const std::string ok = q(dir / "ok.obj"), out = q(dir / "out.csv");
  const std::vector<BadCase> cases = {
      {"curvature --out " + out, "curvature: --mesh IN is required"},
      {"curvature --mesh " + ok, "curvature: --out OUT is required"},
      {"curvature --mesh " + q(dir / "none.ply") + " --out " + out, "none.ply: cannot open"},
      {"curvature --mesh " + q(dir / "broken.ply") + " --out " + out,
       "broken.ply: line 13: face 0: vertex index 5 out of range (3 vertices)"},
      {"curvature --mesh " + q(dir / "empty.obj") + " --out " + out, "empty.obj: no faces"},
      {"curvature --mesh " + ok + " --out " + q(dir / "out.txt"), "unknown output format (expected .csv, .ply, .func.gii or .glb)"},
      {"curvature --mesh " + ok + " --out " + out + " --rings 7", "--rings must be 1, 2, 3 or 4 (got 7)"},
      {"curvature --mesh " + ok + " --out " + out + " --rings 1.5", "--rings must be 1, 2, 3 or 4 (got 1.5)"},
      {"curvature --mesh " + ok + " --out " + out + " --rings two", "option --rings: 'two' is not a number"},
      {"curvature --mesh " + ok + " --out " + out + " --rings 2 --radius 1", "give --rings or --radius, not both"},
      {"curvature --mesh " + ok + " --out " + out + " --radius -1", "--radius must be > 0 mm (got -1)"},
      {"curvature --mesh " + ok + " --out " + out + " --flatness 0", "--flatness must be > 0"},
      {"curvature --mesh " + ok + " --out " + out + " --normals mean", "--normals must be angle or area (got 'mean')"},
      {"curvature --mesh " + ok + " --out " + out + " --refine yes", "--refine must be graph, refit or none (got 'yes')"},
      {"curvature --mesh " + ok + " --out " + out + " --order 5", "--order must be 2, 3 or 4 (got '5')"},
      {"curvature --mesh " + ok + " --out " + out + " --order 1", "--order must be 2, 3 or 4 (got '1')"},
      {"curvature --mesh " + ok + " --out " + out + " --order 4.0", "--order must be 2, 3 or 4 (got '4.0')"},
      {"curvature --mesh " + ok + " --out " + out + " --fit smooth",
       "--fit must be interpolate, approximate or auto (got 'smooth')"},
      {"curvature --mesh " + ok + " --out " + out + " --fit approximate --order 4",
       "--fit approximate fits order 2 (auto: 2 or 4 itself); leave --order out (got --order 4)"},
      {"curvature --mesh " + ok + " --out " + out + " --fit auto --order 3",
       "--fit auto fits order 2 (auto: 2 or 4 itself); leave --order out (got --order 3)"},
      {"curvature --mesh " + ok + " --out " + out + " --smooth -1", "--smooth must be a whole number of iterations 0..1000 (got -1)"},
      {"curvature --mesh " + ok + " --out " + out + " --smooth 2.5", "--smooth must be a whole number of iterations 0..1000 (got 2.5)"},
      {"curvature --mesh " + ok + " --out " + out + " --ring 2", "unknown option --ring"},
      {"curvature --mesh " + ok + " --out " + q(dir / "no/such/dir/out.csv"), "out.csv: cannot write"},
  };
  for (const auto& c : cases) {
    auto r = runCli(c.args, dir);
    EXPECT_EQ(r.code, 1) << c.args;
    // Progress lines may precede it and the usage follow it: one error line.
    std::istringstream lines(r.err);
    int errorLines = 0;
    std::string error;
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("brainforest: ", 0) == 0) ++errorLines, error = line;
    EXPECT_EQ(errorLines, 1) << r.err;
    EXPECT_EQ(error.rfind("brainforest: curvature: ", 0), 0u) << r.err;
    EXPECT_NE(error.find(c.message), std::string::npos) << "expected: " << c.message << "\ngot: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv")) << c.args;
  }
}

}  // namespace
