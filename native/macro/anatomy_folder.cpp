// The anatomy folder read and cross-checked; see anatomy_folder.h.
#include "macro/anatomy_folder.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "anatomy/anatomy_json.h"
#include "anatomy/gyral_disk_cleaning.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_reader.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/surface_guarantees.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

// Millimetres in messages: enough digits to tell 0.011 from the 0.01 tolerance.
std::string mm(double d) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", d);
  return buffer;
}

// Components of the vertices for which `in` holds, joined by mesh edges.
template <class In>
int countComponents(const MeshAdjacency& adjacency, int vertices, In in) {
  std::vector<char> seen(vertices, 0);
  std::vector<int> stack;
  int count = 0;
  for (int s = 0; s < vertices; ++s) {
    if (seen[s] || !in(s)) continue;
    ++count;
    seen[s] = 1;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
        if (!seen[*u] && in(*u)) seen[*u] = 1, stack.push_back(*u);
    }
  }
  return count;
}

// What the anatomy stage required of its inputs and kept (its checkSurface), which the disk test below relies
// on: a closed, manifold, oriented, outward surface of one component.
Status checkSurface(const std::string& path, const TriangleMesh& mesh) {
  const SurfaceGuarantees g = checkClosedSurface(mesh);
  if (!g.closed)
    return Status::fail(path + ": not a closed surface (" + std::to_string(g.boundaryEdges) +
                        " boundary edges)");
  if (!g.manifold)
    return Status::fail(path + ": not a manifold surface (" + std::to_string(g.nonManifoldEdges) +
                        " non-manifold edges, " + std::to_string(g.nonManifoldVertices) +
                        " non-manifold vertices)");
  if (!g.oriented)
    return Status::fail(path + ": not consistently oriented (" + std::to_string(g.misorientedEdges) +
                        " edges)");
  if (!g.outward) return Status::fail(path + ": oriented inward (negative enclosed volume)");
  if (g.components != 1)
    return Status::fail(path + ": " + std::to_string(g.components) +
                        " components, expected one hemisphere surface");
  return Status::ok();
}

// Steps 3-4 of the header for one surface (its count already checked): keys, disks.
Status checkLabels(const std::string& labelPath, const TriangleMesh& mesh, const std::vector<int>& labels,
                   const GyralAnatomy& anatomy) {
  const int gyri = static_cast<int>(anatomy.gyri.size());
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] < 0 || labels[v] > gyri)
      return Status::fail(labelPath + ": key " + std::to_string(labels[v]) +
                          " is not a gyrus of anatomy.json (vertex " + std::to_string(v) +
                          "; its gyri are 1.." + std::to_string(gyri) + ")");
  const MeshAdjacency adjacency = buildMeshAdjacency(mesh);
  if (gyriAreDisks(mesh, adjacency, labels)) return Status::ok();
  // The whole-surface test is the fast path; only a failing folder pays for one pass per gyrus to name it.
  const int n = static_cast<int>(labels.size());
  std::vector<int> count(gyri + 1, 0);
  for (int l : labels) ++count[l];
  for (int g = 1; g <= gyri; ++g) {
    if (count[g] == 0) continue;  // on no vertex of this surface: no border to be a disk with
    const int parts = countComponents(adjacency, n, [&](int v) { return labels[v] == g; });
    // On a closed genus-0 surface a connected region is a disk iff its complement is connected.
    const int outside = countComponents(adjacency, n, [&](int v) { return labels[v] != g; });
    const int holes = outside > 0 ? outside - 1 : 0;
    if (parts != 1 || holes != 0)
      return Status::fail(labelPath + ": gyrus " + std::to_string(g) + " (" + anatomy.gyri[g - 1].name +
                          ") is not a disk (" + std::to_string(parts) + " component" +
                          (parts == 1 ? "" : "s") + ", " + std::to_string(holes) + " hole" +
                          (holes == 1 ? "" : "s") + ")");
  }
  // gyriAreDisks counts separating curves, which can differ from vertex components where regions touch only
  // at a vertex.
  return Status::fail(labelPath +
                      ": the gyri are not all disks (a gyrus meets itself or its complement at a "
                      "single vertex)");
}

// A columns file: arrays x, y, z of #V values of the surface the columns start on, finite.
Result<std::vector<Eigen::Vector3d>> columnEnds(const std::string& path,
                                                const std::vector<io::NamedVertexArray>& arrays,
                                                size_t whiteVertices, const char* surface) {
  const io::NamedVertexArray* axis[3] = {nullptr, nullptr, nullptr};
  std::string names;
  for (const auto& a : arrays) {
    names += (names.empty() ? "" : ", ") + a.name;
    for (int c = 0; c < 3; ++c)
      if (a.name == std::string(1, "xyz"[c]) && !axis[c]) axis[c] = &a;
  }
  for (int c = 0; c < 3; ++c)
    if (!axis[c])
      return Result<std::vector<Eigen::Vector3d>>::fail(path + ": no array \"" + std::string(1, "xyz"[c]) +
                                                        "\" (its arrays: " + names + ")");
  // readGiftiMetrics gives every array the same length.
  if (axis[0]->values.size() != whiteVertices)
    return Result<std::vector<Eigen::Vector3d>>::fail(
        path + ": " + std::to_string(arrays.size()) + " arrays of " + std::to_string(axis[0]->values.size()) +
        " values, but " + surface + " has " + std::to_string(whiteVertices) + " vertices");
  std::vector<Eigen::Vector3d> ends(whiteVertices);
  for (size_t v = 0; v < whiteVertices; ++v) {
    ends[v] = Eigen::Vector3d(axis[0]->values[v], axis[1]->values[v], axis[2]->values[v]);
    if (!ends[v].allFinite())
      return Result<std::vector<Eigen::Vector3d>>::fail(path + ": vertex " + std::to_string(v) +
                                                        ": column end is not finite");
  }
  return ends;
}

// Step 6: a white line's points on the white surface.
Status checkWhiteLine(const std::string& jsonPath, const std::string& place, const Polyline3& line,
                      const TriangleBvh& white) {
  for (size_t i = 0; i < line.size(); ++i) {
    const double d = white.closestPoint(line[i]).distance;
    if (d > kLineOnWhiteToleranceMm)
      return Status::fail(jsonPath + ": " + place + "[" + std::to_string(i) + "]: " + mm(d) +
                          " mm from the white surface (tolerance " + mm(kLineOnWhiteToleranceMm) + " mm)");
  }
  return Status::ok();
}

}  // namespace

Result<AnatomyFolder> readAnatomyFolder(const std::string& dir) {
  using R = Result<AnatomyFolder>;
  const std::string whiteSurf = "white.surf.gii", pialSurf = "pial.surf.gii",
                    whiteLabels = "white.gyri.label.gii", pialLabels = "pial.gyri.label.gii",
                    columns = "white.columns.func.gii", pialColumns = "pial.columns.func.gii",
                    json = "anatomy.json";
  // Presence first and all at once, so that a folder of something else is said to be that, not a bad GIFTI.
  for (const std::string& f : {pialSurf, whiteSurf, pialLabels, whiteLabels, columns, pialColumns, json}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(dir + "/" + f, ec))
      return R::fail(dir + ": missing " + f + " (not an anatomy folder)");
  }
  auto path = [&](const std::string& f) { return dir + "/" + f; };

  AnatomyFolder folder;
  // anatomy.json first: the other checks need its gyri.
  auto text = io::readJsonFile(path(json));
  if (!text) return R::failFrom(text);
  auto document = parseJson(*text);
  if (!document) return R::fail(path(json) + ": invalid anatomy: " + document.message());
  auto anatomy = anatomyFromJson(*document);
  if (!anatomy) return R::fail(path(json) + ": invalid anatomy: " + anatomy.message());
  folder.anatomy = std::move(*anatomy);
  folder.hemisphere = document->find("hemisphere")->asString();  // checked present by anatomyFromJson

  auto white = io::readMesh(path(whiteSurf));
  if (!white) return R::failFrom(white);
  folder.white = std::move(*white);
  auto pial = io::readMesh(path(pialSurf));
  if (!pial) return R::failFrom(pial);
  folder.pial = std::move(*pial);
  if (Status s = checkSurface(path(whiteSurf), folder.white); !s) return R::failFrom(s);
  if (Status s = checkSurface(path(pialSurf), folder.pial); !s) return R::failFrom(s);

  auto whiteKeys = io::readGiftiLabels(path(whiteLabels));
  if (!whiteKeys) return R::failFrom(whiteKeys);
  auto pialKeys = io::readGiftiLabels(path(pialLabels));
  if (!pialKeys) return R::failFrom(pialKeys);
  auto metrics = io::readGiftiMetrics(path(columns));
  if (!metrics) return R::failFrom(metrics);
  auto pialMetrics = io::readGiftiMetrics(path(pialColumns));
  if (!pialMetrics) return R::failFrom(pialMetrics);

  // Counts of all per-vertex files before the costlier checks, so a file of another surface is named as such.
  if (whiteKeys->keys.size() != folder.white.vertices.size() ||
      pialKeys->keys.size() != folder.pial.vertices.size()) {
    const bool w = whiteKeys->keys.size() != folder.white.vertices.size();
    const auto& keys = w ? whiteKeys->keys : pialKeys->keys;
    const auto& mesh = w ? folder.white : folder.pial;
    return R::fail(path(w ? whiteLabels : pialLabels) + ": " + std::to_string(keys.size()) + " labels, but " +
                   path(w ? whiteSurf : pialSurf) + " has " + std::to_string(mesh.vertices.size()) +
                   " vertices");
  }
  auto ends = columnEnds(path(columns), *metrics, folder.white.vertices.size(), "white.surf.gii");
  if (!ends) return R::failFrom(ends);
  auto pialEnds = columnEnds(path(pialColumns), *pialMetrics, folder.pial.vertices.size(), "pial.surf.gii");
  if (!pialEnds) return R::failFrom(pialEnds);

  if (Status s = checkLabels(path(whiteLabels), folder.white, whiteKeys->keys, folder.anatomy); !s)
    return R::failFrom(s);
  if (Status s = checkLabels(path(pialLabels), folder.pial, pialKeys->keys, folder.anatomy); !s)
    return R::failFrom(s);
  folder.anatomy.whiteLabels = std::move(whiteKeys->keys);
  folder.anatomy.pialLabels = std::move(pialKeys->keys);

  {
    const TriangleBvh pialTree(folder.pial);
    for (size_t v = 0; v < ends->size(); ++v) {
      // A bounded query (cheap: it prunes at once); the unbounded one only to report an end that is off.
      ClosestPoint c = pialTree.closestPoint((*ends)[v], 2 * kColumnEndToleranceMm);
      if (c.triangle >= 0 && c.distance <= kColumnEndToleranceMm) continue;
      c = pialTree.closestPoint((*ends)[v]);
      return R::fail(path(columns) + ": vertex " + std::to_string(v) + ": column end " + mm(c.distance) +
                     " mm from the pial surface (tolerance " + mm(kColumnEndToleranceMm) + " mm)");
    }
  }
  folder.anatomy.columnEnds = std::move(*ends);
  const TriangleBvh whiteTree(folder.white);
  for (size_t v = 0; v < pialEnds->size(); ++v) {
    ClosestPoint c = whiteTree.closestPoint((*pialEnds)[v], 2 * kColumnEndToleranceMm);
    if (c.triangle >= 0 && c.distance <= kColumnEndToleranceMm) continue;
    c = whiteTree.closestPoint((*pialEnds)[v]);
    return R::fail(path(pialColumns) + ": vertex " + std::to_string(v) + ": column end " + mm(c.distance) +
                   " mm from the white surface (tolerance " + mm(kColumnEndToleranceMm) + " mm)");
  }
  folder.anatomy.pialColumnEnds = std::move(*pialEnds);

  // Places name the gyrus's position in the file, as the JSON reader's messages do; parsed gyri are in id
  // order.
  std::vector<size_t> position(folder.anatomy.gyri.size() + 1, 0);
  const Json& listed = *document->find("gyri");
  for (size_t i = 0; i < listed.size(); ++i)
    position[static_cast<size_t>(listed[i].find("id")->asNumber())] = i;
  for (const Gyrus& g : folder.anatomy.gyri) {
    const std::string at = "gyri[" + std::to_string(position[g.id]) + "]";
    if (Status s = checkWhiteLine(path(json), at + ".line_of_symmetry.white", g.symmetryWhite, whiteTree); !s)
      return R::failFrom(s);
    for (size_t r = 0; r < g.ribs.size(); ++r)
      if (Status s = checkWhiteLine(path(json), at + ".ribs[" + std::to_string(r) + "].white",
                                    g.ribs[r].white, whiteTree);
          !s)
        return R::failFrom(s);
  }
  return folder;
}

}  // namespace bf
