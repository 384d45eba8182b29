// `brainforest reconstruct`: bad inputs (each message checked), and a sphere
// stack written to PLY, OBJ, GIFTI (opened by Connectome Workbench when
// installed) and VTU, read back by independent readers.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "analytic_stacks.h"
#include "cli_runner.h"
#include "contours/contour_stack_io.h"
#include "io/gifti_io.h"
#include "io/obj_io.h"
#include "io/ply_io.h"

namespace bf {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::scratchDir;

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string sphereStack() {
  test::AnalyticSolid s{[](const Eigen::Vector3d& p) { return test::sphereSdf(p, Eigen::Vector3d(0.03, -0.07, 0.11), 4.0); },
                        Eigen::Vector3d(-4.5, -4.5, -4.5), Eigen::Vector3d(4.5, 4.5, 4.5), 1, 0};
  ContourStack stack = test::stackFromSolid(s, 0.7, 0.25);
  stack.name = "sphere";
  return writeContourStack(stack);
}

TEST(ReconstructCli, RequiresContoursAndOut) {
  const auto dir = scratchDir("reconstruct_cli_args");
  auto r = runCli("reconstruct --out x.ply", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("reconstruct: --contours STACK.json is required"), std::string::npos) << r.err;
  r = runCli("reconstruct --contours a.json", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("reconstruct: --out SURFACE.ply|.obj|.surf.gii is required"), std::string::npos) << r.err;
  r = runCli("reconstruct --contours a.json --out x.stl", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--out x.stl: unknown surface format (expected .ply, .obj or .surf.gii)"), std::string::npos)
      << r.err;
  r = runCli("reconstruct --contours a.json --out x.ply --solid s.vtk", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--solid s.vtk: the solid is written as VTK XML (.vtu)"), std::string::npos) << r.err;
  r = runCli("reconstruct --contours a.json --out x.ply --bogus 1", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("reconstruct: unknown option --bogus"), std::string::npos) << r.err;
}

TEST(ReconstructCli, BadStacksRejectedByTheReaderWithTheFileName) {
  const auto dir = scratchDir("reconstruct_cli_bad");
  const fs::path missing = dir / "missing.json";
  auto r = runCli("reconstruct --contours '" + missing.string() + "' --out '" + (dir / "x.ply").string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(missing.string() + ": "), std::string::npos) << r.err;

  const fs::path notJson = dir / "not.json";
  writeText(notJson, "{\"format\": ");
  r = runCli("reconstruct --contours '" + notJson.string() + "' --out '" + (dir / "x.ply").string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(notJson.string() + ": not JSON: line 1"), std::string::npos) << r.err;

  const fs::path crossing = dir / "crossing.json";
  writeText(crossing,
            R"({"format": "brainforest-contours", "version": 1, "units": "mm",
 "frame": {"origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "normal": [0, 0, 1]},
 "sections": [{"offset": 0, "contours": [[[0, 0], [2, 2], [2, 0], [0, 2]]]}, {"offset": 1, "contours": []}]})");
  r = runCli("reconstruct --contours '" + crossing.string() + "' --out '" + (dir / "x.ply").string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(crossing.string() + ": section 0, contour 0: self-intersecting contour"), std::string::npos)
      << r.err;

  const fs::path single = dir / "single.json";
  writeText(single,
            R"({"format": "brainforest-contours", "version": 1, "units": "mm",
 "frame": {"origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "normal": [0, 0, 1]},
 "sections": [{"offset": 0, "contours": [[[0, 0], [2, 0], [2, 2], [0, 2]]]}]})");
  r = runCli("reconstruct --contours '" + single.string() + "' --out '" + (dir / "x.ply").string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(single.string() + ": the stack has fewer than 2 sections: nothing to reconstruct"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.ply"));
}

TEST(ReconstructCli, SphereToEveryFormat) {
  const auto dir = scratchDir("reconstruct_cli_sphere");
  const fs::path stack = dir / "sphere.json";
  writeText(stack, sphereStack());
  const std::string base = "reconstruct --quiet --contours '" + stack.string() + "'";
  auto r = runCli(base + " --out '" + (dir / "s.ply").string() + "' --solid '" + (dir / "s.vtu").string() +
                      "' --report '" + (dir / "report.json").string() + "'",
                  dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"guarantees_met\":true"), std::string::npos) << r.out;
  auto ply = io::readPly((dir / "s.ply").string());
  ASSERT_TRUE(ply.isOk()) << ply.message();
  const std::string report = test::slurp(dir / "report.json");
  EXPECT_NE(report.find("\"vertices\": " + std::to_string(ply->vertices.size())), std::string::npos) << report;
  EXPECT_NE(report.find("\"all_met\": true"), std::string::npos);
  // The enclosed volume is near the sphere's, 4/3 pi r^3 = 268.08 mm3, less
  // the polar caps cut off between the last sections and the poles.
  double volume = 0;
  for (const auto& t : ply->triangles)
    volume += ply->vertices[t[0]].dot(ply->vertices[t[1]].cross(ply->vertices[t[2]])) / 6.0;
  EXPECT_GT(volume, 0.9 * 268.08);
  EXPECT_LT(volume, 268.08);
  const std::string vtu = test::slurp(dir / "s.vtu");
  EXPECT_NE(vtu.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"types\""), std::string::npos);

  r = runCli(base + " --out '" + (dir / "s.obj").string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto obj = io::readObj((dir / "s.obj").string());
  ASSERT_TRUE(obj.isOk()) << obj.message();
  EXPECT_EQ(obj->triangles.size(), ply->triangles.size());

  r = runCli(base + " --structure CortexRight --out '" + (dir / "s.surf.gii").string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto gii = io::readGiftiSurface((dir / "s.surf.gii").string());
  ASSERT_TRUE(gii.isOk()) << gii.message();
  EXPECT_EQ(gii->vertices.size(), ply->vertices.size());
  EXPECT_EQ(gii->triangles, ply->triangles);
  if (std::system("command -v wb_command > /dev/null 2>&1") == 0) {
    const fs::path info = dir / "wb.txt";
    const std::string cmd = "wb_command -surface-information '" + (dir / "s.surf.gii").string() + "' > '" +
                            info.string() + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << test::slurp(info);
    EXPECT_NE(test::slurp(info).find(std::to_string(ply->vertices.size())), std::string::npos) << test::slurp(info);
  }
}

TEST(ReconstructCli, SameBytesAtAnyThreadCount) {
  // The slabs are built, cut and checked on threads: the surface and the solid must not depend on how many.
  const auto dir = scratchDir("reconstruct_cli_threads");
  const fs::path stack = dir / "sphere.json";
  writeText(stack, sphereStack());
  std::string files[2];
  for (int t : {1, 8}) {
    const std::string tag = std::to_string(t);
    auto r = runCli("reconstruct --quiet --open-cavities --cut-tunnels --contours '" + stack.string() + "' --out '" +
                        (dir / (tag + ".ply")).string() + "' --solid '" + (dir / (tag + ".vtu")).string() + "'",
                    dir, "BRAINFOREST_THREADS=" + tag + " ");
    ASSERT_EQ(r.code, 0) << r.err;
    files[t == 8] = test::slurp(dir / (tag + ".ply")) + test::slurp(dir / (tag + ".vtu"));
  }
  EXPECT_GT(files[0].size(), 1000u);
  EXPECT_TRUE(files[0] == files[1]);
}

TEST(ReconstructCli, RefusesABadThreadCount) {
  const auto dir = scratchDir("reconstruct_cli_bad_threads");
  for (const char* bad : {"0", "two", "-3", "1e3", "9999"}) {
    auto r = runCli("--help", dir, std::string("BRAINFOREST_THREADS=") + bad + " ");
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find(std::string("BRAINFOREST_THREADS=") + bad + ": expected a whole number of threads"),
              std::string::npos)
        << r.err;
  }
}

// A solid torus around the section axis: every section an annulus, genus 1
// (analytic).  Declared a ball it must fail the solid-topology guarantee and
// write nothing; declared a torus it passes.
TEST(ReconstructCli, SolidTopologyIsAGuaranteeWhenKnown) {
  const auto dir = scratchDir("reconstruct_cli_solid_topology");
  test::AnalyticSolid torus{[](const Eigen::Vector3d& p) {
                              return test::torusSdf(p, Eigen::Vector3d(0.02, -0.03, 0.05), Eigen::Vector3d(0, 0, 1), 5.0, 2.2);
                            },
                            Eigen::Vector3d(-7.5, -7.5, -2.5), Eigen::Vector3d(7.5, 7.5, 2.5), 1, 1};
  ContourStack stack = test::stackFromSolid(torus, 0.7, 0.25);
  stack.name = "torus";
  const fs::path stackPath = dir / "torus.json";
  writeText(stackPath, writeContourStack(stack));
  const std::string base = "reconstruct --quiet --contours '" + stackPath.string() + "' --out '" +
                           (dir / "t.ply").string() + "'";
  auto r = runCli(base + " --solid-topology 1,0,0", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(stackPath.string() + ": guarantee not met: solid-topology (surface has 1 component, genus 1, "
                       "0 cavities; the object has 1 component, genus 0, 0 cavities); no surface written"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "t.ply"));

  r = runCli(base + " --solid-topology 1,1,0", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"genus\":1"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "t.ply"));

  for (const char* bad : {"1,0", "0,0,0", "1,-1,0", "a,b,c", "1,0,0,2"}) {
    fs::remove(dir / "t.ply");
    r = runCli(base + " --solid-topology " + bad, dir);
    EXPECT_EQ(r.code, 1) << bad;
    EXPECT_NE(r.err.find(std::string("reconstruct: --solid-topology ") + bad + ": expected COMPONENTS,GENUS,CAVITIES"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "t.ply"));
  }
}

}  // namespace
}  // namespace bf
