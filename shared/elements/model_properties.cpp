// The five properties of thesis V-B measured (header: elements/model_properties.h).
#include "elements/model_properties.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "core/parallel.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/pseudo_normal_side.h"
#include "surfaces/triangle_bvh.h"

namespace bf {

namespace {

struct Side {
  const TriangleMesh& mesh;
  TriangleBvh tree;
  MeshAdjacency adjacency;
  PseudoNormalSide side;
  explicit Side(const TriangleMesh& m) : mesh(m), tree(m), adjacency(buildMeshAdjacency(m)), side(m, adjacency) {}
  // +1 inside, -1 outside, 0 undecided (on the surface, or an open mesh's border feature)
  int of(const Eigen::Vector3d& p, ClosestPoint* c = nullptr) const {
    const ClosestPoint cp = tree.closestPoint(p);
    if (c) *c = cp;
    return side.side(p, cp);
  }
  int nearestVertex(const ClosestPoint& c) const {
    int k;
    c.barycentric.maxCoeff(&k);
    return mesh.triangles[c.triangle][k];
  }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(std::floor(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

ModelProperties measureModelProperties(const HexModel& m, const PointLocator& locator, const TriangleMesh& white,
                                       const std::vector<int>& whiteMe, const TriangleMesh& pial,
                                       const PropertyOptions& options) {
  ModelProperties r;
  const Side w(white), p(pial);
  const size_t n = m.elements.size();
  // (i) Interior samples of every element.
  std::vector<int> outside(n, 0);
  std::atomic<long long> undecided{0};
  parallelFor(n, [&](size_t i) {
    const ElementNodes nodes = elementNodes(m, m.elements[i]);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d local(k & 1 ? 0.75 : 0.25, k & 2 ? 0.75 : 0.25, k & 4 ? 0.75 : 0.25);
      const Eigen::Vector3d x = mapTricubic(nodes, local);
      const int sw = w.of(x), sp = p.of(x);
      if (sw == 0 || sp == 0) {
        ++undecided;
        continue;
      }
      if (sw > 0 || sp < 0) ++outside[i];
    }
  });
  r.elementSamples = static_cast<long long>(n) * 8;
  r.samplesUndecided = undecided;
  for (size_t i = 0; i < n; ++i) {
    r.samplesOutsideShell += outside[i];
    if (outside[i]) {
      if (!r.elementsOutsideShell) r.firstElementOutside = static_cast<int>(i) + 1;
      ++r.elementsOutsideShell;
    }
  }
  // (iii) Face kinds (connectElements made them; an inner face of an ME without neighbour would have failed there).
  for (const auto& e : m.elements)
    for (int f = 0; f < 6; ++f) {
      switch (e.faces[f]) {
        case FaceKind::Interior: ++r.interiorFaces; break;
        case FaceKind::White: ++r.whiteFaces; break;
        case FaceKind::Pial: ++r.pialFaces; break;
        case FaceKind::Border: ++r.borderFaces; break;
      }
      if (e.faces[f] == FaceKind::Interior && e.neighbours[f] == 0) ++r.unsharedInnerFaces;
    }
  r.interiorFaces /= 2;
  // (iv) Distances of the surface faces, (v) the ME beneath the white faces.
  std::vector<double> dw, dp;
  std::vector<std::array<double, 5>> whiteD(n), pialD(n);
  std::vector<std::array<int, 5>> otherMe(n), otherGyrus(n);
  std::vector<char> hasWhite(n, 0), hasPial(n, 0);
  parallelFor(n, [&](size_t i) {
    const HexElement& e = m.elements[i];
    const ElementNodes nodes = elementNodes(m, e);
    const double at[5][2] = {{0.5, 0.5}, {0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}};
    for (int s = 0; s < 2; ++s) {
      const HexFace face = s == 0 ? HexFace::White : HexFace::Pial;
      if (e.faces[static_cast<int>(face)] != (s == 0 ? FaceKind::White : FaceKind::Pial)) continue;
      (s == 0 ? hasWhite : hasPial)[i] = 1;
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d x = mapTricubic(nodes, Eigen::Vector3d(at[k][0], at[k][1], s == 0 ? 0.0 : 1.0));
        const Side& surface = s == 0 ? w : p;
        const ClosestPoint c = surface.tree.closestPoint(x);
        (s == 0 ? whiteD : pialD)[i][k] = c.distance;
        if (s == 0 && k > 0) {  // interior points of the face: the centre may sit on an inner ME side of the label
          const int me = whiteMe[w.nearestVertex(c)];
          otherMe[i][k] = me != e.macroElement;
          otherGyrus[i][k] = me == 0 || m.macroElements[me - 1].gyrus != e.gyrus;
        }
      }
    }
  });
  for (size_t i = 0; i < n; ++i) {
    if (hasWhite[i]) {
      dw.insert(dw.end(), whiteD[i].begin(), whiteD[i].end());
      r.faceSamples += 4;
      for (int k = 1; k < 5; ++k) r.faceSamplesOtherMe += otherMe[i][k], r.faceSamplesOtherGyrus += otherGyrus[i][k];
    }
    if (hasPial[i]) dp.insert(dp.end(), pialD[i].begin(), pialD[i].end());
  }
  r.whiteFaceP95Mm = percentile(dw, 0.95);
  r.pialFaceP95Mm = percentile(dp, 0.95);
  r.whiteFaceMaxMm = dw.empty() ? 0 : *std::max_element(dw.begin(), dw.end());
  r.pialFaceMaxMm = dp.empty() ? 0 : *std::max_element(dp.begin(), dp.end());
  // (ii), (iv) Random points of the neocortical shell.
  Eigen::AlignedBox3d box;
  for (const auto& x : m.nodes) box.extend(x);
  if (n == 0 || box.isEmpty()) return r;
  // A draw far from the white surface is not in the shell: the closest-point query bounded by `reach` prunes
  // the tree for it (unbounded, a point in the middle of the brain is near-equidistant from thousands of
  // triangles and costs a hundred times more).  `reach` is twice the pial's largest distance from the white
  // (over up to 20,000 pial vertices): the shell's points lie nearer the white than that save in pathological
  // folds.
  double reach = 0;
  const size_t stride = std::max<size_t>(1, pial.vertices.size() / 20000);
  for (size_t v = 0; v < pial.vertices.size(); v += stride)
    reach = std::max(reach, w.tree.closestPoint(pial.vertices[v]).distance);
  reach = 2 * reach + 1e-6;
  const int parts = 4;  // fixed, so that the samples do not depend on the machine's core count
  const long long want = options.shellSamples, perPart = (want + parts - 1) / parts;
  std::vector<long long> accepted(parts, 0), tries(parts, 0), covered(parts, 0), twice(parts, 0);
  parallelFor(parts, [&](size_t part) {
    std::mt19937_64 rng(options.seed * 7919 + part);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const long long limit = perPart * options.maxTries;
    while (accepted[part] < perPart && tries[part] < limit) {
      ++tries[part];
      const Eigen::Vector3d x = box.min() + box.sizes().cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng)));
      const ClosestPoint c = w.tree.closestPoint(x, reach);
      if (c.triangle < 0 || w.side.side(x, c) != -1 || p.of(x) != 1) continue;
      if (whiteMe[w.nearestVertex(c)] == 0) continue;
      ++accepted[part];
      const auto held = locator.locateAll(x);
      covered[part] += !held.empty();
      twice[part] += held.size() > 1;
    }
  });
  long long allTries = 0;
  for (int k = 0; k < parts; ++k) {
    r.shellPoints += accepted[k];
    r.covered += covered[k];
    r.inTwoOrMore += twice[k];
    allTries += tries[k];
  }
  if (r.shellPoints) {
    r.coverage = static_cast<double>(r.covered) / r.shellPoints;
    r.overlap = static_cast<double>(r.inTwoOrMore) / r.shellPoints;
  }
  r.shellVolumeMm3 = allTries ? box.volume() * r.shellPoints / allTries : 0;
  return r;
}

Json ModelProperties::json() const {
  return Json::object()
      .set("inside_shell", Json::object()
                               .set("element_samples", elementSamples)
                               .set("samples_outside", samplesOutsideShell)
                               .set("samples_undecided", samplesUndecided)
                               .set("elements_outside", elementsOutsideShell)
                               .set("first_element_outside", firstElementOutside))
      .set("disjoint", Json::object()
                           .set("shell_points", shellPoints)
                           .set("in_two_or_more", inTwoOrMore)
                           .set("overlap", overlap))
      .set("conforming", Json::object()
                             .set("interior_faces", interiorFaces)
                             .set("white_faces", whiteFaces)
                             .set("pial_faces", pialFaces)
                             .set("border_faces", borderFaces)
                             .set("unshared_inner_faces", unsharedInnerFaces))
      .set("similar", Json::object()
                          .set("coverage", coverage)
                          .set("covered_points", covered)
                          .set("shell_volume_mm3", shellVolumeMm3)
                          .set("white_face_distance_mm", Json::object().set("p95", whiteFaceP95Mm).set("max", whiteFaceMaxMm))
                          .set("pial_face_distance_mm", Json::object().set("p95", pialFaceP95Mm).set("max", pialFaceMaxMm)))
      .set("consistent", Json::object()
                             .set("white_face_samples", faceSamples)
                             .set("other_macro_element", faceSamplesOtherMe)
                             .set("other_gyrus", faceSamplesOtherGyrus));
}

}  // namespace bf
