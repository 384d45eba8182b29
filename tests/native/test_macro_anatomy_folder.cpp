// readAnatomyFolder (native/macro/anatomy_folder.h), the macro-element stage's input: a small anatomy folder
// written directly with the native writers (two concentric icospheres, two hemispherical gyri and a medial
// cap of key 0; columns ending on pial vertices), read back whole, and each corrupted file refused with one
// line naming the file and the problem.  Written rather than produced by `brainforest anatomy` on the
// phantom: it is milliseconds instead of seconds, and every count is known.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "../support/anatomy_phantom.h"
#include "anatomy/anatomy_json.h"
#include "cli_runner.h"
#include "column_meshes.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "io/nifti_io.h"
#include "macro/anatomy_folder.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

// What the folder's six files are written from; a test changes one part, so one file, before writing.
struct FolderParts {
  TriangleMesh white, pial;
  std::vector<int> whiteKeys, pialKeys;
  std::vector<io::GiftiLabel> whiteTable, pialTable;
  std::vector<io::NamedVertexArray> columns, pialColumns;
  GyralAnatomy anatomy;
};

// Gyrus 1 the upper hemisphere, gyrus 2 the lower, key 0 a cap round -x (the medial wall): both gyri disks.
std::vector<int> hemisphereKeys(const TriangleMesh& mesh, double radius) {
  std::vector<int> keys;
  for (const auto& p : mesh.vertices) keys.push_back(p.x() < -0.8 * radius ? 0 : p.z() > 0 ? 1 : 2);
  return keys;
}

// White r = 10 mm, pial r = 12 mm, the pial `pialLevels` subdivisions (3: the white's connectivity).
FolderParts validParts(int pialLevels = 3) {
  FolderParts f;
  f.white = test::icosphere(10, 3);
  f.pial = test::icosphere(12, pialLevels);
  f.whiteKeys = hemisphereKeys(f.white, 10);
  f.pialKeys = hemisphereKeys(f.pial, 12);
  // Columns along the radius, ended at the closest pial point (the pial vertex itself on shared
  // connectivity).
  const TriangleBvh pialTree(f.pial);
  std::vector<double> x, y, z;
  for (const auto& p : f.white.vertices) {
    const Eigen::Vector3d end = pialTree.closestPoint(1.2 * p).point;
    x.push_back(end.x()), y.push_back(end.y()), z.push_back(end.z());
  }
  f.columns = {{"x", x}, {"y", y}, {"z", z}};
  // And back: each pial vertex's column ends at the closest white point to its radial foot.
  const TriangleBvh whiteTree(f.white);
  x.clear(), y.clear(), z.clear();
  for (const auto& p : f.pial.vertices) {
    const Eigen::Vector3d end = whiteTree.closestPoint(p / 1.2).point;
    x.push_back(end.x()), y.push_back(end.y()), z.push_back(end.z());
  }
  f.pialColumns = {{"x", x}, {"y", y}, {"z", z}};

  GyralAnatomy& a = f.anatomy;
  a.lobes = {{1, "frontal", 2, {1, 2}}};
  for (int id : {1, 2}) {
    Gyrus g;
    g.id = id;
    g.name = "Test_G" + std::to_string(id) + "_R";
    g.atlasIndex = 2 * id;
    g.atlasCode = 2002 + 10 * id;
    g.lobe = 1;
    g.neighbours = {3 - id};
    g.areaPialMm2 = 900, g.areaWhiteMm2 = 600;
    a.gyri.push_back(g);
  }
  // Lines of the white on its edges (midpoints of the first triangle of each gyrus), as the anatomy traces
  // them.
  for (const auto& t : f.white.triangles) {
    const int k = f.whiteKeys[t[0]];
    if (k > 0 && f.whiteKeys[t[1]] == k && a.gyri[k - 1].symmetryWhite.empty()) {
      const Eigen::Vector3d mid = 0.5 * (f.white.vertices[t[0]] + f.white.vertices[t[1]]);
      a.gyri[k - 1].symmetryWhite = {mid, 0.5 * (f.white.vertices[t[1]] + f.white.vertices[t[2]])};
      a.gyri[k - 1].symmetryPial = {1.2 * mid};
      a.gyri[k - 1].ribs = {{{1.2 * mid}, {mid}, 40}};
    }
  }
  a.boundaries = {{1, 2, true, 60, 50, {}, {}}};
  f.whiteTable = f.pialTable = io::gyralLabelTable(a);
  return f;
}

void writeFolder(const fs::path& dir, const FolderParts& f) {
  const std::string d = dir.string() + "/";
  ASSERT_TRUE(io::writeGiftiSurface(d + "white.surf.gii", f.white, "CortexRight"));
  ASSERT_TRUE(io::writeGiftiSurface(d + "pial.surf.gii", f.pial, "CortexRight"));
  ASSERT_TRUE(io::writeGiftiLabels(d + "white.gyri.label.gii", f.whiteKeys, f.whiteTable, "CortexRight"));
  ASSERT_TRUE(io::writeGiftiLabels(d + "pial.gyri.label.gii", f.pialKeys, f.pialTable, "CortexRight"));
  ASSERT_TRUE(io::writeGiftiMetrics(d + "white.columns.func.gii", f.columns));
  ASSERT_TRUE(io::writeGiftiMetrics(d + "pial.columns.func.gii", f.pialColumns));
  ASSERT_TRUE(
      io::writeFileAtomic(d + "anatomy.json", anatomyJson(f.anatomy, "right", Json::object()).dump(2)));
}

// Writes the parts changed by `corrupt` to a fresh folder and expects readAnatomyFolder to refuse it with
// one line containing every one of `expected` (with DIR standing for the folder).
void expectRefused(const std::string& name, const std::function<void(FolderParts&)>& corrupt,
                   const std::vector<std::string>& expected,
                   const std::function<void(const fs::path&)>& after = {}) {
  const fs::path dir = test::scratchDir("macro_anatomy_folder_" + name);
  FolderParts f = validParts();
  corrupt(f);
  writeFolder(dir, f);
  if (after) after(dir);
  const auto r = readAnatomyFolder(dir.string());
  ASSERT_FALSE(r.isOk()) << name;
  EXPECT_EQ(r.message().find('\n'), std::string::npos) << r.message();
  for (std::string e : expected) {
    for (auto at = e.find("DIR"); at != std::string::npos; at = e.find("DIR", at + dir.string().size()))
      e.replace(at, 3, dir.string());
    EXPECT_NE(r.message().find(e), std::string::npos) << "expected \"" << e << "\" in: " << r.message();
  }
}

TEST(MacroAnatomyFolder, AValidFolderReadsBackWithItsCounts) {
  const fs::path dir = test::scratchDir("macro_anatomy_folder_valid");
  const FolderParts f = validParts();
  writeFolder(dir, f);
  const auto r = readAnatomyFolder(dir.string());
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->hemisphere, "right");
  EXPECT_EQ(r->white.vertices.size(), 642u);
  EXPECT_EQ(r->pial.vertices.size(), 642u);
  EXPECT_EQ(r->white.triangles.size(), f.white.triangles.size());
  EXPECT_EQ(r->anatomy.whiteLabels, f.whiteKeys);
  EXPECT_EQ(r->anatomy.pialLabels, f.pialKeys);
  ASSERT_EQ(r->anatomy.columnEnds.size(), 642u);
  for (size_t v = 0; v < 642; ++v)  // float32 in the file
    EXPECT_LT((r->anatomy.columnEnds[v] - r->pial.vertices[v]).norm(), 1e-5) << v;
  ASSERT_EQ(r->anatomy.gyri.size(), 2u);
  EXPECT_EQ(r->anatomy.gyri[1].name, "Test_G2_R");
  EXPECT_EQ(r->anatomy.boundaries.size(), 1u);
  int medial = 0;
  for (int k : r->anatomy.whiteLabels) medial += k == 0;
  EXPECT_GT(medial, 0);
}

TEST(MacroAnatomyFolder, TheAnatomyStagesOwnFolderPassesEveryCheck) {
  // The tolerances hold for what `brainforest anatomy` writes (columns traced by Laplace streamlines, lines
  // on the white's edges, float32 surfaces), not only for the hand-made folder: the phantom's, about 6 s.
  const test::AnatomyPhantom ph = test::makeAnatomyPhantom();
  ASSERT_TRUE(ph.status.isOk()) << ph.status.message();
  const fs::path dir = test::scratchDir("macro_anatomy_folder_phantom");
  ASSERT_TRUE(io::writeSurfaceByExtension((dir / "white.ply").string(), ph.white));
  ASSERT_TRUE(io::writeSurfaceByExtension((dir / "pial.ply").string(), ph.pial));
  ASSERT_TRUE(io::writeLabelVolume((dir / "atlas.nii.gz").string(), ph.atlas));
  ASSERT_TRUE(io::writeFileAtomic((dir / "atlas.txt").string(), ph.tableText));
  const test::CliRun run = test::runCli(
      "anatomy --quiet --pial '" + (dir / "pial.ply").string() + "' --white '" +
          (dir / "white.ply").string() + "' --atlas '" + (dir / "atlas.nii.gz").string() +
          "' --atlas-table '" + (dir / "atlas.txt").string() + "' --out '" + (dir / "out").string() + "'",
      dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const auto r = readAnatomyFolder((dir / "out").string());
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->white.vertices.size(), ph.white.vertices.size());
  EXPECT_EQ(r->pial.vertices.size(), ph.pial.vertices.size());
  EXPECT_EQ(r->anatomy.whiteLabels.size(), ph.white.vertices.size());
  EXPECT_EQ(r->anatomy.columnEnds.size(), ph.white.vertices.size());
  EXPECT_EQ(r->anatomy.gyri.size(), 6u);  // N + 1 at the phantom's defaults
}

TEST(MacroAnatomyFolder, SurfacesOfDifferentVertexCountsAreAllowed) {
  // The anatomy stage keeps each input's vertices; each per-vertex file is indexed by its own surface.
  const fs::path dir = test::scratchDir("macro_anatomy_folder_counts");
  writeFolder(dir, validParts(4));
  const auto r = readAnatomyFolder(dir.string());
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->white.vertices.size(), 642u);
  EXPECT_EQ(r->pial.vertices.size(), 2562u);
  EXPECT_EQ(r->anatomy.pialLabels.size(), 2562u);
  EXPECT_EQ(r->anatomy.columnEnds.size(), 642u);
}

TEST(MacroAnatomyFolder, RefusesAMissingFile) {
  expectRefused(
      "missing", [](FolderParts&) {}, {"DIR: missing white.columns.func.gii (not an anatomy folder)"},
      [](const fs::path& dir) { fs::remove(dir / "white.columns.func.gii"); });
  expectRefused(
      "missing_pial_columns", [](FolderParts&) {}, {"DIR: missing pial.columns.func.gii (not an anatomy folder)"},
      [](const fs::path& dir) { fs::remove(dir / "pial.columns.func.gii"); });
}

TEST(MacroAnatomyFolder, RefusesAnUnreadableFileWithItsReadersMessage) {
  expectRefused(
      "unreadable", [](FolderParts&) {}, {"DIR/pial.surf.gii"},
      [](const fs::path& dir) {
        ASSERT_TRUE(io::writeFileAtomic((dir / "pial.surf.gii").string(), "<GIFTI> not really"));
      });
}

TEST(MacroAnatomyFolder, RefusesASurfaceThatIsNotClosed) {
  expectRefused("open", [](FolderParts& f) { f.pial.triangles.pop_back(); },
                {"DIR/pial.surf.gii: not a closed surface (3 boundary edges)"});
}

TEST(MacroAnatomyFolder, RefusesAnInvalidAnatomyJsonWithItsReadersMessage) {
  expectRefused(
      "json", [](FolderParts& f) { f.anatomy.gyri[1].neighbours = {}; },
      {"DIR/anatomy.json: invalid anatomy: ", "gyrus 2 does not list gyrus 1 among its neighbours"});
  // A boundary naming a gyrus anatomy.json does not have: its reader checks that too.
  expectRefused("json_boundary",
                [](FolderParts& f) {
                  f.anatomy.boundaries.push_back({2, 3, false, 1, 1, {}, {}});
                },
                {"DIR/anatomy.json: invalid anatomy: sulcal_boundaries[1]", "3"});
}

TEST(MacroAnatomyFolder, RefusesTruncatedLabels) {
  expectRefused("truncated", [](FolderParts& f) { f.whiteKeys.pop_back(); },
                {"DIR/white.gyri.label.gii: 641 labels, but DIR/white.surf.gii has 642 vertices"});
}

TEST(MacroAnatomyFolder, RefusesAKeyThatIsNotAGyrus) {
  expectRefused(
      "unknown_key",
      [](FolderParts& f) {
        f.pialTable.push_back(io::labelWithColour(3, "Stray_R"));  // in the file's table, so the GIFTI reads
        f.pialKeys[5] = 3;
      },
      {"DIR/pial.gyri.label.gii: key 3 is not a gyrus of anatomy.json (vertex 5"});
}

TEST(MacroAnatomyFolder, RefusesAGyrusThatIsNotADisk) {
  expectRefused("two_components",
                [](FolderParts& f) {
                  // The lowest white vertex, deep inside gyrus 2, given to gyrus 1: gyrus 1 in two pieces.
                  int low = 0;
                  for (int v = 0; v < static_cast<int>(f.white.vertices.size()); ++v)
                    if (f.white.vertices[v].z() < f.white.vertices[low].z()) low = v;
                  f.whiteKeys[low] = 1;
                },
                {"DIR/white.gyri.label.gii: gyrus 1 (Test_G1_R) is not a disk (2 components, 0 holes)"});
}

TEST(MacroAnatomyFolder, RefusesColumnsOfTheWrongCountOrWithoutAnAxis) {
  expectRefused("column_count",
                [](FolderParts& f) {
                  for (auto& a : f.columns) a.values.pop_back();
                },
                {"DIR/white.columns.func.gii: 3 arrays of 641 values, but white.surf.gii has 642 vertices"});
  expectRefused("column_axis", [](FolderParts& f) { f.columns.pop_back(); },
                {"DIR/white.columns.func.gii: no array \"z\" (its arrays: x, y)"});
  expectRefused("pial_column_count",
                [](FolderParts& f) {
                  for (auto& a : f.pialColumns) a.values.pop_back();
                },
                {"DIR/pial.columns.func.gii: 3 arrays of 641 values, but pial.surf.gii has 642 vertices"});
}

TEST(MacroAnatomyFolder, RefusesAColumnEndOffThePialSurface) {
  expectRefused(
      "column_off",
      [](FolderParts& f) {
        // 1 mm outward along the radius: the pial vertex stays the closest point, so 1 mm off.
        for (int c = 0; c < 3; ++c) f.columns[c].values[7] *= 13.0 / 12.0;
      },
      {"DIR/white.columns.func.gii: vertex 7: column end 1 mm from the pial surface (tolerance 0.01 mm)"});
}

TEST(MacroAnatomyFolder, RefusesAnInwardColumnEndOffTheWhiteSurface) {
  expectRefused(
      "pial_column_off",
      [](FolderParts& f) {
        // 1 mm inward along the radius, inside the white's chords near vertex 7 (so a little under 1 mm off).
        for (int c = 0; c < 3; ++c) f.pialColumns[c].values[7] *= 0.9;
      },
      {"DIR/pial.columns.func.gii: vertex 7: column end 0.9", " mm from the white surface (tolerance 0.01 mm)"});
}

TEST(MacroAnatomyFolder, RefusesALineOfSymmetryOffTheWhiteSurface) {
  expectRefused("line_off",
                [](FolderParts& f) {
                  Eigen::Vector3d& p = f.anatomy.gyri[1].symmetryWhite[1];
                  p += 0.8 * p.normalized();  // the midpoint of an edge of the sphere's mesh: 0.8 mm out
                },
                {"DIR/anatomy.json: gyri[1].line_of_symmetry.white[1]: 0.8 mm from the white surface"});
  expectRefused("rib_off", [](FolderParts& f) { f.anatomy.gyri[0].ribs[0].white[0] *= 0.9; },
                {"DIR/anatomy.json: gyri[0].ribs[0].white[0]: ", "mm from the white surface"});
}

}  // namespace
}  // namespace bf
