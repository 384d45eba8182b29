// Checks of the anatomy stage's output on Colin27 (out/anatomy/ of `brainforest
// build`), made from the files alone with code independent of the stage: the
// label files recounted into components (every gyrus one disk: connected, its
// complement connected, on genus-0 surfaces), the nesting of the white in the
// pial over the neocortex by CGAL (ray casting and triangle intersection with
// exact predicates, native/anatomy/surface_nesting.h; the stage measures with
// its own BVH and pseudo-normals),
// the atlas's cortical regions accounted for, Temporal_Mid_R's lines.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "anatomy/anatomy_json.h"
#include "anatomy/surface_nesting.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_reader.h"
#include "volume/label_table.h"

namespace bf::test {

// Components of the vertex graph restricted to `keep`.
inline int componentsWhere(const TriangleMesh& mesh, const std::vector<std::vector<int>>& neighbours,
                           const std::function<bool(int)>& keep) {
  std::vector<char> seen(mesh.vertices.size(), 0);
  int count = 0;
  std::vector<int> stack;
  for (size_t s = 0; s < mesh.vertices.size(); ++s) {
    if (seen[s] || !keep(static_cast<int>(s))) continue;
    ++count;
    seen[s] = 1;
    stack.assign(1, static_cast<int>(s));
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int u : neighbours[v])
        if (!seen[u] && keep(u)) seen[u] = 1, stack.push_back(u);
    }
  }
  return count;
}

inline void checkColin27Anatomy(const std::filesystem::path& dir) {
  auto text = io::readTextFile((dir / "anatomy.json").string());
  ASSERT_TRUE(text.isOk()) << text.message();
  auto anatomy = parseAnatomyJson(*text);
  ASSERT_TRUE(anatomy.isOk()) << anatomy.message();
  auto doc = parseJson(*text);
  const Json& report = *doc->find("report");

  // Every right-hemisphere cortical AAL region is a gyrus, or the report says why not.
  auto tableText = io::readTextFile("/usr/share/mricron/templates/aal.nii.txt");
  auto table = parseLabelTable(*tableText);
  ASSERT_TRUE(table.isOk());
  std::set<std::string> gyri, accounted;
  for (const auto& g : anatomy->gyri) gyri.insert(g.name);
  for (const char* list : {"merged", "missing"})
    for (const auto& e : report.find(list)->asArray()) accounted.insert(e.find("gyrus")->asString());
  int cortical = 0;
  for (const auto& [index, label] : table->labels) {
    const int group = label.code / 1000;
    if (label.code % 10 != 2 || !(group == 2 || group == 3 || group == 4 || group == 5 || group == 6 || group == 8))
      continue;
    if (label.name.rfind("Hippocampus", 0) == 0 || label.name.rfind("Amygdala", 0) == 0) continue;
    ++cortical;
    EXPECT_TRUE(gyri.count(label.name) || accounted.count(label.name)) << label.name << " neither a gyrus nor reported";
  }
  std::printf("colin27 anatomy: %zu gyri of %d cortical AAL regions, %zu lobes, %zu sulcal boundaries\n", gyri.size(),
              cortical, anatomy->lobes.size(), anatomy->boundaries.size());
  for (const char* list : {"merged", "missing"})
    for (const auto& e : report.find(list)->asArray()) std::printf("  %s: %s\n", list, e.dump().c_str());
  EXPECT_GE(static_cast<int>(gyri.size()), cortical - 4);

  // Both surfaces: every gyrus one disk, recounted from the files.
  std::map<std::string, TriangleMesh> meshes;
  std::map<std::string, std::vector<int>> keys;
  for (const char* name : {"white", "pial"}) {
    auto mesh = io::readMesh((dir / (std::string(name) + ".surf.gii")).string());
    ASSERT_TRUE(mesh.isOk()) << mesh.message();
    auto labels = io::readGiftiLabels((dir / (std::string(name) + ".gyri.label.gii")).string());
    ASSERT_TRUE(labels.isOk()) << labels.message();
    ASSERT_EQ(labels->keys.size(), mesh->vertices.size());
    std::vector<std::vector<int>> neighbours(mesh->vertices.size());
    for (const auto& t : mesh->triangles)
      for (int c = 0; c < 3; ++c) neighbours[t[c]].push_back(t[(c + 1) % 3]), neighbours[t[(c + 1) % 3]].push_back(t[c]);
    const std::vector<int>& k = labels->keys;
    int notDisks = 0;
    for (const auto& g : anatomy->gyri) {
      const int inside = componentsWhere(*mesh, neighbours, [&](int v) { return k[v] == g.id; });
      const int outside = componentsWhere(*mesh, neighbours, [&](int v) { return k[v] != g.id; });
      if (inside != 1 || outside != 1) {
        ++notDisks;
        ADD_FAILURE() << name << " " << g.name << ": " << inside << " components, complement " << outside;
      }
    }
    EXPECT_EQ(notDisks, 0) << name;
    meshes[name] = std::move(*mesh);
    keys[name] = labels->keys;
  }
  std::printf("colin27 anatomy: non-neocortex %.0f mm2 pial, %.0f mm2 white; fundus fraction of border length %.3f; "
              "fundus border to deepest line median %.2f p95 %.2f mm\n",
              anatomy->nonNeocortexPialMm2, anatomy->nonNeocortexWhiteMm2,
              report.find("fundus_fraction_of_border_length")->asNumber(),
              report.find("fundus_offset_to_deepest_line_mm")->find("median")->asNumber(),
              report.find("fundus_offset_to_deepest_line_mm")->find("p95")->asNumber());

  // Nesting over the neocortex, by CGAL (the stage measures with its own BVH and pseudo-normals): every labelled
  // white vertex inside the pial and off it (ray casting with exact predicates), no labelled white triangle meeting
  // a pial one (exact triangle intersection), but the nesting defects the stage reports (where the repair could
  // not clear a crossing), which must stay a small fraction of the neocortex.
  const TriangleMesh& white = meshes["white"];
  const TriangleMesh& pial = meshes["pial"];
  const Json* defectsJson = doc->find("nesting")->find("defects");
  ASSERT_NE(defectsJson, nullptr);
  std::vector<uint8_t> defect(white.vertices.size(), 0);
  for (const Json& v : defectsJson->find("white_vertices")->asArray()) defect[static_cast<size_t>(v.asNumber())] = 1;
  EXPECT_LT(defectsJson->find("fraction_of_neocortex")->asNumber(), 0.002);
  std::printf("colin27 nesting defects: %d white vertices in %d clusters, %.1f mm2 (%.3f %% of the neocortex)\n",
              static_cast<int>(defectsJson->find("vertices")->asNumber()),
              static_cast<int>(defectsJson->find("clusters")->asNumber()), defectsJson->find("area_mm2")->asNumber(),
              100 * defectsJson->find("fraction_of_neocortex")->asNumber());
  std::vector<uint8_t> neocortex(white.vertices.size(), 0);
  for (size_t v = 0; v < white.vertices.size(); ++v) neocortex[v] = keys["white"][v] != 0 && !defect[v];
  Result<SurfaceNesting> nesting = measureNesting(white, pial, neocortex);
  ASSERT_TRUE(nesting.isOk()) << nesting.message();
  EXPECT_EQ(nesting->outside, 0);
  EXPECT_EQ(nesting->on, 0);
  EXPECT_GT(nesting->minMm, 0);
  EXPECT_FALSE(nesting->surfacesIntersect) << nesting->crossingTriangles << " white triangles meet the pial surface";
  std::printf("colin27 nesting over the neocortex (CGAL): %d white vertices, %d outside, %d on, white-to-pial min %.3f "
              "p1 %.3f median %.3f mm, %d crossing triangles\n",
              nesting->vertices, nesting->outside, nesting->on, nesting->minMm, nesting->p1Mm, nesting->medianMm,
              nesting->crossingTriangles);

  // Temporal_Mid_R (the thesis's gyrus: 3 segments, i.e. 2 ribs): its line of symmetry and ribs.
  const Gyrus* mid = nullptr;
  for (const auto& g : anatomy->gyri)
    if (g.name == "Temporal_Mid_R") mid = &g;
  ASSERT_NE(mid, nullptr);
  EXPECT_GE(mid->symmetryWhite.size(), 20u);
  EXPECT_EQ(mid->symmetryPial.size(), mid->symmetryWhite.size());
  EXPECT_GE(mid->ribs.size(), 1u);
  double length = 0;
  for (size_t i = 1; i < mid->symmetryWhite.size(); ++i) length += (mid->symmetryWhite[i] - mid->symmetryWhite[i - 1]).norm();
  std::printf("colin27 Temporal_Mid_R: area %.0f / %.0f mm2 (pial / white), line of symmetry %.0f mm, %zu ribs:",
              mid->areaPialMm2, mid->areaWhiteMm2, length, mid->ribs.size());
  for (const auto& r : mid->ribs) std::printf(" %.0f deg", r.bendDeg);
  std::printf("\n");
}

}  // namespace bf::test
