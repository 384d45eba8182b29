// The macro-element stage: layout, per-element maps, fits, reparameterization,
// blend, pairing and measures (see macro_element_stage.h).
#include "macro/macro_element_stage.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <unordered_map>

#include "core/parallel.h"
#include "core/report_timings.h"
#include "core/union_find.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "macro/flat_triangle_flips.h"
#include "macro/gyral_faces.h"
#include "macro/label_border_refinement.h"
#include "macro/patch_blending.h"
#include "macro/pial_parameter_correction.h"
#include "macro/polygon_parameterization.h"
#include "macro/quad_layout.h"
#include "macro/square_parameterization.h"
#include "macro/uv_locator.h"
#include "macro/variational_reparameterization.h"
#include "splines/grid_surface_fit.h"
#include "splines/point_inversion.h"
#include "splines/spline_surface_geometry.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double percentile(std::vector<double> x, double q) {
  if (x.empty()) return 0;
  const size_t k = std::min(x.size() - 1, static_cast<size_t>(std::ceil(q * x.size())) - (q > 0 ? 1 : 0));
  std::nth_element(x.begin(), x.begin() + k, x.end());
  return x[k];
}

struct Element {
  int gyrus = 0;
  std::array<int, 4> corners{};
  std::array<std::vector<int>, 4> sides;
  std::array<int, 4> neighbour{}, neighbourSide{};
  std::vector<int> triangles;
  // Its own mesh and map.
  TriangleMesh mesh;
  std::vector<int> global;  // local vertex -> layout vertex
  std::unordered_map<int, int> local;
  SquareParameterization map;
  std::array<double, 4> sideLength{};
  int nu = 0, nv = 0;  // fitting grid (chord class)
  int knotsU = 0, knotsV = 0;
  BSplineSurface first, white, pial;
  GridMap xi;
  double alignmentBefore = 0, alignmentAfter = 0, alignmentOptimized = 0, minJacobianRatio = 1;
  bool reparameterized = false;
  std::string error;
};

Json splineJson(const BSplineSurface& s) {
  Json degree = Json::array();
  degree.push(s.degreeU).push(s.degreeV);
  Json j = Json::object();
  j.set("degree", degree)
      .set("knots_u", Json::numbers(s.knotsU.begin(), s.knotsU.end()))
      .set("knots_v", Json::numbers(s.knotsV.begin(), s.knotsV.end()))
      .set("periodic_u", false)
      .set("periodic_v", false)
      .set("dim", 3)
      .set("coefficients", Json::numbers(s.coefficients.begin(), s.coefficients.end()))
      .set("residual", s.residual)
      .set("smoothing_p", std::isfinite(s.smoothingP) ? Json(s.smoothingP) : Json());
  return j;
}

Json point(const Eigen::Vector3d& p) { return Json::numbers(p.data(), p.data() + 3); }

// Inverse of the lattice map by Newton's method from r = x (the map is near the identity, one-to-one).
Eigen::Vector2d inverseMap(const GridMap& xi, const Eigen::Vector2d& x) {
  if (xi.n == 0) return x;
  Eigen::Vector2d r = x;
  for (int it = 0; it < 8; ++it) {
    const Eigen::Vector2d f = xi(r.x(), r.y()) - x;
    if (f.norm() < 1e-12) break;
    const double h = 1e-6;
    Eigen::Matrix2d J;
    J.col(0) = (xi(std::min(1.0, r.x() + h), r.y()) - xi(std::max(0.0, r.x() - h), r.y())) /
               (std::min(1.0, r.x() + h) - std::max(0.0, r.x() - h));
    J.col(1) = (xi(r.x(), std::min(1.0, r.y() + h)) - xi(r.x(), std::max(0.0, r.y() - h))) /
               (std::min(1.0, r.y() + h) - std::max(0.0, r.y() - h));
    r = (r - J.inverse() * f).cwiseMax(0.0).cwiseMin(1.0);
  }
  return r;
}

// A pial vertex this near its foot element's patch (and inside it) keeps that element without trying others.
constexpr double kSettledMm = 0.05;

std::vector<double> uniformKnots(int count) {
  std::vector<double> k(count);
  for (int i = 0; i < count; ++i) k[i] = double(i + 1) / (count + 1);
  return k;
}

}  // namespace

Result<MacroElementResult> runMacroElements(const AnatomyFolder& folder, const MacroElementOptions& options,
                                            const Progress& progress) {
  using R = Result<MacroElementResult>;
  const auto start = std::chrono::steady_clock::now();
  Json steps = Json::object();
  auto step = [&](const char* name, std::chrono::steady_clock::time_point t0) { steps.set(name, secondsSince(t0)); };
  const GyralAnatomy& anatomy = folder.anatomy;
  const int inputVertices = static_cast<int>(folder.white.vertices.size());

  // 1. The layout, cut into the white surface.
  auto t0 = std::chrono::steady_clock::now();
  progress.report("macro-elements: layout", 0.0);
  TriangleMesh white = folder.white;
  int flatLeft = 0;
  const int flatFlipped = flipFlatTriangles(white, &flatLeft);
  LayoutMesh lm = refineAlongLabelBorders(white, anatomy.whiteLabels);
  const GyralFaces faces = cutGyraIntoFaces(lm, anatomy);
  auto layoutResult = buildQuadLayout(lm, faces);
  if (!layoutResult) return R::fail(layoutResult.message());
  QuadLayout& layout = *layoutResult;
  const TriangleMesh& mesh = lm.mesh();

  step("layout", t0);

  // Ids: by gyrus, then face, then the order the flood fill met them.
  const int M = static_cast<int>(layout.elements.size());
  std::vector<int> order(M);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& ea = layout.elements[a];
    const auto& eb = layout.elements[b];
    return std::pair(ea.gyrus, ea.face) < std::pair(eb.gyrus, eb.face);
  });
  std::vector<int> newId(M);
  for (int k = 0; k < M; ++k) newId[order[k]] = k;
  std::vector<Element> el(M);
  for (int k = 0; k < M; ++k) {
    const LayoutElement& src = layout.elements[order[k]];
    Element& e = el[k];
    e.gyrus = src.gyrus;
    e.corners = src.corners;
    e.sides = src.sides;
    for (int s = 0; s < 4; ++s) {
      e.neighbour[s] = src.neighbour[s] < 0 ? -1 : newId[src.neighbour[s]];
      e.neighbourSide[s] = src.neighbourSide[s];
    }
    e.triangles = src.triangles;
  }
  std::vector<int> elementOfTriangle(mesh.triangles.size(), -1);
  for (int k = 0; k < M; ++k)
    for (int t : el[k].triangles) elementOfTriangle[t] = k;

  // The column end (pial point) of every layout vertex, by its origin on the input white surface.
  std::vector<Eigen::Vector3d> columnEnd(mesh.vertices.size());
  for (int v = 0; v < lm.vertexCount(); ++v) columnEnd[v] = lm.interpolate(anatomy.columnEnds, v);

  double meanEdge = 0;
  for (const auto& t : folder.white.triangles)
    for (int k = 0; k < 3; ++k) meanEdge += (folder.white.vertices[t[k]] - folder.white.vertices[t[(k + 1) % 3]]).norm();
  meanEdge /= std::max<size_t>(1, folder.white.triangles.size() * 3);

  // 2. Each element on the unit square; a shared side gets one spacing (its arc length walked by the
  //    element of smaller id), so neighbours agree exactly.
  t0 = std::chrono::steady_clock::now();
  progress.report("macro-elements: square maps", 0.1);
  std::atomic<int> flatFallbacks{0};
  parallelForDynamic(M, [&](size_t k) {
    Element& e = el[k];
    for (int t : e.triangles) {
      std::array<int, 3> tri;
      for (int c = 0; c < 3; ++c) {
        const int g = mesh.triangles[t][c];
        auto it = e.local.find(g);
        if (it == e.local.end()) {
          it = e.local.emplace(g, static_cast<int>(e.global.size())).first;
          e.global.push_back(g);
          e.mesh.vertices.push_back(mesh.vertices[g]);
        }
        tri[c] = it->second;
      }
      e.mesh.triangles.push_back(tri);
    }
    SquareSideParameters sides;
    for (int s = 0; s < 4; ++s) {
      const auto& side = e.sides[s];
      const bool mine = e.neighbour[s] < 0 || static_cast<int>(k) < e.neighbour[s];
      std::vector<int> walk(side.begin(), side.end());
      if (!mine) std::reverse(walk.begin(), walk.end());
      std::vector<double> t(walk.size(), 0);
      for (size_t i = 1; i < walk.size(); ++i) t[i] = t[i - 1] + (mesh.vertices[walk[i]] - mesh.vertices[walk[i - 1]]).norm();
      e.sideLength[s] = t.back();
      for (double& x : t) x /= e.sideLength[s];
      t.back() = 1;
      if (!mine) {
        std::reverse(t.begin(), t.end());
        for (double& x : t) x = 1 - x;
      }
      sides.parameters[s] = t;
    }
    std::array<int, 4> corners;
    for (int c = 0; c < 4; ++c) corners[c] = e.local.at(e.corners[c]);
    auto map = parameterizeOnSquare(e.mesh, corners, sides);
    if (!map && map.message().find("degenerate (zero area)") != std::string::npos) {
      // Exactly flat triangles of the input (float rounding; flat_triangle_flips cannot flip a fan of them):
      // mean value weights with the flat angle capped (polygon_parameterization) onto the square, which for
      // 4 corners is the regular 4-gon mapped affinely; each side at its own arc length.
      std::vector<int> border;
      std::vector<int> cornerAt;
      for (int sIdx = 0; sIdx < 4; ++sIdx) {
        cornerAt.push_back(static_cast<int>(border.size()));
        for (size_t i = 0; i + 1 < e.sides[sIdx].size(); ++i) border.push_back(e.local.at(e.sides[sIdx][i]));
      }
      std::vector<int> tris(e.mesh.triangles.size());
      std::iota(tris.begin(), tris.end(), 0);
      std::unordered_map<int, Eigen::Vector2d> diamond;
      if (Status st = parameterizeOnPolygon(e.mesh, tris, border, cornerAt, diamond); !st) {
        e.error = st.message();
        return;
      }
      SquareParameterization fallback;
      fallback.uv.resize(e.mesh.vertices.size());
      for (const auto& [v, x] : diamond)
        fallback.uv[v] = Eigen::Vector2d(std::clamp((1 - x.x() + x.y()) / 2, 0.0, 1.0), std::clamp((1 - x.x() - x.y()) / 2, 0.0, 1.0));
      double minArea = std::numeric_limits<double>::infinity();
      int flipped = 0;
      for (const auto& t : e.mesh.triangles) {
        const Eigen::Vector2d a = fallback.uv[t[0]], b = fallback.uv[t[1]], c = fallback.uv[t[2]];
        const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
        minArea = std::min(minArea, area);
        flipped += !(area > 0);
      }
      if (flipped > 0) {
        e.error = "square parameterization (flat triangles): " + std::to_string(flipped) + " flipped (u,v) triangles";
        return;
      }
      fallback.minAreaRatio = minArea * 0.5 * e.mesh.triangles.size();
      fallback.border = border;
      fallback.cornerIndex = {cornerAt[0], cornerAt[1], cornerAt[2], cornerAt[3]};
      e.map = std::move(fallback);
      ++flatFallbacks;
      return;
    }
    if (!map) e.error = map.message();
    else e.map = std::move(*map);
  });
  for (int k = 0; k < M; ++k)
    if (!el[k].error.empty())
      return R::fail("macro element " + std::to_string(k + 1) + " (" + anatomy.gyri[el[k].gyrus - 1].name + "." +
                     std::to_string(k + 1) + "), white: " + el[k].error);
  step("square_maps", t0);

  // 3. Chords: the sides along u of an element (0 and 2) and along v (1 and 3) belong to one class with
  //    the sides they are shared with; a class has one grid size and one knot vector, so shared sides
  //    have the same knots (uniform, hence also mirrored).
  UnionFind chords(2 * M);
  for (int k = 0; k < M; ++k)
    for (int s = 0; s < 4; ++s)
      if (el[k].neighbour[s] >= 0) chords.unite(2 * k + s % 2, 2 * el[k].neighbour[s] + el[k].neighbourSide[s] % 2);
  // Each element's own grid (the chord's knots may ask for more lines below).
  std::vector<int> classKnots(2 * M, 0);
  for (int k = 0; k < M; ++k)
    for (int d = 0; d < 2; ++d) {
      const double length = std::max(el[k].sideLength[d], el[k].sideLength[d + 2]);
      const int nodes = static_cast<int>(std::ceil(length * options.nodesPerEdge / meanEdge)) + 1;
      (d == 0 ? el[k].nu : el[k].nv) = std::clamp(nodes, options.minGridNodes, options.maxGridNodes);
    }

  const TriangleBvh pialTree(folder.pial);
  // Samples of the piecewise-linear element at parameters p (through its map), on both surfaces.
  auto sample = [&](const Element& e, const std::vector<Eigen::Vector2d>& params, std::vector<double>& white,
                    std::vector<double>& pial) {
    const UvLocator locator(e.map.uv, e.mesh.triangles);
    white.resize(params.size() * 3);
    pial.resize(params.size() * 3);
    for (size_t i = 0; i < params.size(); ++i) {
      const auto [t, w] = locator.locate(params[i]);
      Eigen::Vector3d pw = Eigen::Vector3d::Zero(), pp = Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c) {
        const int l = e.mesh.triangles[t][c];
        pw += w[c] * e.mesh.vertices[l];
        pp += w[c] * columnEnd[e.global[l]];
      }
      // Interpolated column ends cut across the folds of the pial surface between them: the datum is the
      // pial surface's point nearest to it.
      pp = pialTree.closestPoint(pp).point;
      for (int d = 0; d < 3; ++d) white[i * 3 + d] = pw[d], pial[i * 3 + d] = pp[d];
    }
  };
  auto gridParams = [](int nu, int nv, std::vector<double>& u, std::vector<double>& v) {
    u.resize(nu);
    v.resize(nv);
    for (int i = 0; i < nu; ++i) u[i] = double(i) / (nu - 1);
    for (int j = 0; j < nv; ++j) v[j] = double(j) / (nv - 1);
  };
  // The grid's nodes as (u, v) points, u-major (the order of the fitters' values).
  auto gridPoints = [](const std::vector<double>& u, const std::vector<double>& v) {
    std::vector<Eigen::Vector2d> points;
    points.reserve(u.size() * v.size());
    for (double x : u)
      for (double y : v) points.emplace_back(x, y);
    return points;
  };
  GridSurfaceFitOptions fitOptions;
  fitOptions.smoothing = options.relativeSmoothing;
  fitOptions.relativeSmoothing = true;

  // 4. A first fit of the white on the square map: the knots it needs and the patch whose principal
  //    directions the reparameterization follows.
  t0 = std::chrono::steady_clock::now();
  progress.report("macro-elements: first fits", 0.3);
  std::vector<double> fitSeconds(M, 0);
  std::vector<ElementGrid> grids(options.keepGrids ? M : 0);
  parallelForDynamic(M, [&](size_t k) {
    Element& e = el[k];
    std::vector<double> u, v, white, pial;
    gridParams(e.nu, e.nv, u, v);
    sample(e, gridPoints(u, v), white, pial);
    const auto f0 = std::chrono::steady_clock::now();
    auto fit = fitGridSurface(u, v, white, 3, fitOptions);
    fitSeconds[k] = secondsSince(f0);
    if (options.keepGrids) grids[k] = {u, v, white, options.relativeSmoothing * approximateGridArea(u, v, white, 3)};
    if (!fit) {
      e.error = fit.message();
      return;
    }
    e.first = std::move(*fit);
    e.knotsU = static_cast<int>(e.first.knotsU.size()) - 8;
    e.knotsV = static_cast<int>(e.first.knotsV.size()) - 8;
  });
  for (int k = 0; k < M; ++k)
    if (!el[k].error.empty()) return R::fail("macro element " + std::to_string(k + 1) + ", white: " + el[k].error);
  // A class's knot count: its members' largest, at most maxChordKnots (a chord can run through hundreds of
  // elements of all sizes; beyond that the largest would dictate every small one's size).
  for (int k = 0; k < M; ++k) {
    int& ku = classKnots[chords.find(2 * k)];
    int& kv = classKnots[chords.find(2 * k + 1)];
    ku = std::min(options.maxChordKnots, std::max(ku, el[k].knotsU));
    kv = std::min(options.maxChordKnots, std::max(kv, el[k].knotsV));
  }
  for (int k = 0; k < M; ++k) {
    el[k].nu = std::max(el[k].nu, classKnots[chords.find(2 * k)] + 8);
    el[k].nv = std::max(el[k].nv, classKnots[chords.find(2 * k + 1)] + 8);
  }
  step("first_fits", t0);

  // 5. Reparameterization along the principal directions, the data resampled through it, the final fits on
  //    the chord's knots (one fit of the data, never a fit of a fit).
  t0 = std::chrono::steady_clock::now();
  progress.report("macro-elements: reparameterization and fits", 0.5);
  std::atomic<int> reparameterizationFailures{0};
  std::vector<PialGrid> pialGrids(M);
  parallelForDynamic(M, [&](size_t k) {
    Element& e = el[k];
    const int cu = classKnots[chords.find(2 * k)], cv = classKnots[chords.find(2 * k + 1)];
    std::vector<double> u, v, white, pial;
    gridParams(e.nu, e.nv, u, v);
    {
      // `before`: the square map's patch on the same knots as the final one, so that before and after differ
      // by the reparameterization only.
      sample(e, gridPoints(u, v), white, pial);
      auto plain = fitGridSurfaceOnKnots(u, v, white, 3, fitOptions, uniformKnots(cu), uniformKnots(cv));
      e.alignmentBefore = plain ? principalAlignmentDegrees(*plain) : principalAlignmentDegrees(e.first);
      if (!std::isfinite(e.alignmentBefore)) e.alignmentBefore = 0;
    }
    auto rep = reparameterizeAlongPrincipalDirections(e.first);
    if (rep) {
      e.xi = rep->map;
      e.minJacobianRatio = rep->minJacobianRatio;
      e.alignmentOptimized = rep->alignmentAfterDeg;
      e.reparameterized = true;
    } else {
      ++reparameterizationFailures;
    }
    std::vector<Eigen::Vector2d> params;
    for (double x : u)
      for (double y : v) params.push_back(e.xi.n ? e.xi(x, y) : Eigen::Vector2d(x, y));
    sample(e, params, white, pial);
    auto w = fitGridSurfaceOnKnots(u, v, white, 3, fitOptions, uniformKnots(cu), uniformKnots(cv));
    auto p = w ? fitGridSurfaceOnKnots(u, v, pial, 3, fitOptions, uniformKnots(cu), uniformKnots(cv))
               : Result<BSplineSurface>::failFrom(w);
    if (!w || !p) {
      e.error = !w ? "white: " + w.message() : "pial: " + p.message();
      return;
    }
    e.white = std::move(*w);
    e.pial = std::move(*p);
    pialGrids[k] = {std::move(u), std::move(v), std::move(pial)};
  });
  for (int k = 0; k < M; ++k)
    if (!el[k].error.empty()) return R::fail("macro element " + std::to_string(k + 1) + ", " + el[k].error);
  step("reparameterization_and_fits", t0);

  // 5b. The pial patches refitted to the pial surface's own points (parameter correction): every pial vertex
  //     of the neocortex in the element under the foot of its own column (traced inward), its first (u, v)
  //     there, so that the pial vertices the white's columns do not reach are data too.
  t0 = std::chrono::steady_clock::now();
  const int nw = static_cast<int>(mesh.vertices.size());
  std::vector<int> whiteLabels(nw, 0);
  for (int k = M - 1; k >= 0; --k)
    for (int t : el[k].triangles)
      for (int v : mesh.triangles[t]) whiteLabels[v] = k + 1;  // the smallest id wins
  const TriangleMesh& pialMesh = folder.pial;
  const int np = static_cast<int>(pialMesh.vertices.size());
  std::vector<int> triangleElement(mesh.triangles.size(), -1);
  for (int k = 0; k < M; ++k)
    for (int t : el[k].triangles) triangleElement[t] = k;
  std::vector<int> footElement(np, -1);
  std::vector<Eigen::Vector2d> pialUv(np, Eigen::Vector2d(0.5, 0.5));
  {
    const TriangleBvh layoutTree(mesh);
    parallelFor(np, [&](size_t p) {
      if (anatomy.pialLabels[p] == 0) return;
      const ClosestPoint c = layoutTree.closestPoint(anatomy.pialColumnEnds[p]);
      if (c.triangle < 0 || triangleElement[c.triangle] < 0) return;
      const int k = triangleElement[c.triangle];
      const Element& e = el[k];
      Eigen::Vector2d uv = Eigen::Vector2d::Zero();
      for (int i = 0; i < 3; ++i) uv += c.barycentric[i] * e.map.uv[e.local.at(mesh.triangles[c.triangle][i])];
      footElement[p] = k;
      pialUv[p] = inverseMap(e.xi, uv);
    });
  }
  PialCorrectionStats pialCorrection;
  if (options.pialCorrectionRounds > 0) {
    std::vector<BSplineSurface> pials(M);
    for (int k = 0; k < M; ++k) pials[k] = std::move(el[k].pial);
    auto corrected = correctPialParameters(
        folder.pial, footElement, pialUv, true, pials, pialGrids, options.pialCorrectionRounds,
        [&](int k, const PialGrid& g) {
          const int cu = classKnots[chords.find(2 * k)], cv = classKnots[chords.find(2 * k + 1)];
          return fitGridSurfaceOnKnots(g.u, g.v, g.values, 3, fitOptions, uniformKnots(cu), uniformKnots(cv));
        });
    if (!corrected) return R::fail(corrected.message());
    pialCorrection = *corrected;
    for (int k = 0; k < M; ++k) el[k].pial = std::move(pials[k]);
  }
  step("pial_correction", t0);

  // 6. The blend: shared sides one curve, tangent planes equal across them; corners at the layout's.
  t0 = std::chrono::steady_clock::now();
  PatchLayout pl;
  pl.neighbour.resize(M);
  pl.neighbourSide.resize(M);
  pl.corner.resize(M);
  std::unordered_map<int, int> cornerIndex;
  std::vector<int> cornerVertex;
  for (int k = 0; k < M; ++k)
    for (int c = 0; c < 4; ++c) {
      pl.neighbour[k][c] = el[k].neighbour[c];
      pl.neighbourSide[k][c] = el[k].neighbourSide[c];
      auto it = cornerIndex.find(el[k].corners[c]);
      if (it == cornerIndex.end()) {
        it = cornerIndex.emplace(el[k].corners[c], static_cast<int>(cornerVertex.size())).first;
        cornerVertex.push_back(el[k].corners[c]);
      }
      pl.corner[k][c] = it->second;
    }
  std::vector<BSplineSurface> whitePatches(M), pialPatches(M);
  for (int k = 0; k < M; ++k) whitePatches[k] = el[k].white, pialPatches[k] = el[k].pial;
  PatchLayout plPial = pl;
  for (int v : cornerVertex) pl.cornerPositions.push_back(mesh.vertices[v]), plPial.cornerPositions.push_back(columnEnd[v]);
  if (Status s = blendPatches(whitePatches, pl); !s) return R::fail("blend, white: " + s.message());
  if (Status s = blendPatches(pialPatches, plPial); !s) return R::fail("blend, pial: " + s.message());
  const SeamStats seamsWhite = measureSeams(whitePatches, pl), seamsPial = measureSeams(pialPatches, plPial);
  step("blend", t0);

  // Pairing: the hexahedral element X = (1 - w) white + w pial, its Jacobian det[X_u, X_v, X_w] sampled.
  double minHexJacobian = std::numeric_limits<double>::infinity();
  int negativeHexPoints = 0;
  for (int k = 0; k < M; ++k)
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; ++j) {
        const double u = i / 8.0, v = j / 8.0;
        const SurfaceDerivatives w = evaluateSurfaceDerivatives(whitePatches[k], u, v);
        const SurfaceDerivatives p = evaluateSurfaceDerivatives(pialPatches[k], u, v);
        for (double h : {0.0, 0.5, 1.0}) {
          const Eigen::Vector3d xu = (1 - h) * w.su + h * p.su, xv = (1 - h) * w.sv + h * p.sv;
          const Eigen::Vector3d xw = Eigen::Vector3d(p.s) - Eigen::Vector3d(w.s);
          const double det = xu.cross(xv).dot(xw);
          minHexJacobian = std::min(minHexJacobian, det);
          if (!(det > 0)) ++negativeHexPoints;
        }
      }

  // 7. Labels and (u, v) of every vertex, the distance to its element's patch.
  t0 = std::chrono::steady_clock::now();
  progress.report("macro-elements: vertices", 0.8);
  MacroElementResult out;
  out.grids = std::move(grids);
  out.white = mesh;
  out.pial = &folder.pial;
  out.whiteLabels = std::move(whiteLabels);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.whiteU.assign(nw, nan);
  out.whiteV.assign(nw, nan);
  std::vector<double> whiteDistance(nw, -1);
  parallelFor(nw, [&](size_t v) {
    const int k = out.whiteLabels[v] - 1;
    if (k < 0) return;
    const Element& e = el[k];
    const Eigen::Vector2d start = inverseMap(e.xi, e.map.uv[e.local.at(static_cast<int>(v))]);
    PointInversionOptions o;
    o.maxIterations = 20;
    o.parameterTolerance = 1e-10;  // 1e-9 mm on a 10 mm side, ample next to a float32 uv
    o.hasStart = true;
    o.startU = start.x();
    o.startV = start.y();
    auto inv = invertPoint(whitePatches[k], mesh.vertices[v], o);
    if (!inv) return;
    out.whiteU[v] = static_cast<float>(inv->u);
    out.whiteV[v] = static_cast<float>(inv->v);
    whiteDistance[v] = inv->distance;
  });
  // Pial vertices: the element of the white vertex whose column ends nearest (the layout carried along
  // the columns), inverted on that element's pial patch from that vertex's parameters.
  const double cellSize = 2.0;
  std::unordered_map<std::int64_t, std::vector<int>> hash;
  auto cellKey = [&](const Eigen::Vector3d& p, int dx, int dy, int dz) {
    const std::int64_t x = static_cast<std::int64_t>(std::floor(p.x() / cellSize)) + dx;
    const std::int64_t y = static_cast<std::int64_t>(std::floor(p.y() / cellSize)) + dy;
    const std::int64_t z = static_cast<std::int64_t>(std::floor(p.z() / cellSize)) + dz;
    return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
  };
  for (int v = 0; v < inputVertices; ++v)
    if (out.whiteLabels[v] > 0) hash[cellKey(anatomy.columnEnds[v], 0, 0, 0)].push_back(v);
  out.pialLabels.assign(np, 0);
  out.pialU.assign(np, nan);
  out.pialV.assign(np, nan);
  std::vector<double> pialDistance(np, -1);
  std::atomic<int> disagreements{0};
  parallelFor(np, [&](size_t p) {
    if (anatomy.pialLabels[p] == 0) return;
    const Eigen::Vector3d x = pialMesh.vertices[p];
    int k = -1;
    Result<SurfacePointInversion> inv = Result<SurfacePointInversion>::fail("none");
    // First the element under the foot of the vertex's own column, from its corrected parameters.
    if (footElement[p] >= 0) {
      PointInversionOptions o;
      o.maxIterations = 20;
      o.parameterTolerance = 1e-10;
      o.hasStart = true;
      o.startU = pialUv[p].x();
      o.startV = pialUv[p].y();
      if (auto candidate = invertPoint(pialPatches[footElement[p]], x, o))
        inv = std::move(candidate), k = footElement[p];
    }
    // A closest point this near and inside the patch is the vertex's (the other candidates could only be
    // nearer by less than it; they cost most of this step).
    const double eps = 1e-9;
    const bool settled = inv && inv->distance <= kSettledMm && inv->u > eps && inv->u < 1 - eps && inv->v > eps &&
                         inv->v < 1 - eps;
    // Then the white vertices whose columns end nearest (of distinct elements): the two nearest ones' elements
    // are tried from those vertices' parameters, and the nearest patch point kept.
    std::array<std::pair<double, int>, 4> nearest;
    nearest.fill({std::numeric_limits<double>::infinity(), -1});
    for (int r = 1; r <= 4 && nearest[0].second < 0 && !settled; ++r)
      for (int dx = -r; dx <= r; ++dx)
        for (int dy = -r; dy <= r; ++dy)
          for (int dz = -r; dz <= r; ++dz) {
            auto it = hash.find(cellKey(x, dx, dy, dz));
            if (it == hash.end()) continue;
            for (int w : it->second) {
              const double d = (anatomy.columnEnds[w] - x).squaredNorm();
              if (d >= nearest[3].first) continue;
              // One entry per element: keep the nearer.
              int slot = 3;
              for (int q = 0; q < 4; ++q)
                if (nearest[q].second >= 0 && out.whiteLabels[nearest[q].second] == out.whiteLabels[w]) slot = q;
              if (slot != 3 && d >= nearest[slot].first) continue;
              nearest[slot] = {d, w};
              std::sort(nearest.begin(), nearest.end());
            }
          }
    for (const auto& [d2, w] : nearest) {
      if (w < 0) continue;
      const int kk = out.whiteLabels[w] - 1;
      PointInversionOptions o;
      o.maxIterations = 20;
      o.parameterTolerance = 1e-10;  // 1e-9 mm on a 10 mm side, ample next to a float32 uv
      o.hasStart = true;
      o.startU = std::isfinite(out.whiteU[w]) ? out.whiteU[w] : 0.5;
      o.startV = std::isfinite(out.whiteV[w]) ? out.whiteV[w] : 0.5;
      auto candidate = invertPoint(pialPatches[kk], x, o);
      if (candidate && (!inv || candidate->distance < inv->distance)) inv = std::move(candidate), k = kk;
      // Two candidates: a third and fourth gain 0.01 mm of p95 on Colin27 for twice the time.
      if (&d2 == &nearest[1].first) break;
    }
    if (!inv) return;
    // A closest point on a side: the vertex may lie across it; the element across is tried, twice at most.
    for (int hop = 0; hop < 2; ++hop) {
      const double eps = 1e-9;
      const int side = inv->v < eps ? 0 : inv->u > 1 - eps ? 1 : inv->v > 1 - eps ? 2 : inv->u < eps ? 3 : -1;
      if (side < 0 || el[k].neighbour[side] < 0) break;
      const int n = el[k].neighbour[side], j = el[k].neighbourSide[side];
      // The same side point in the neighbour's parameters: side i at t is side j at 1 - t.
      const double t = side == 0 ? inv->u : side == 1 ? inv->v : side == 2 ? 1 - inv->u : 1 - inv->v;
      const double tn = 1 - t;
      PointInversionOptions on;
      on.maxIterations = 20;
      on.parameterTolerance = 1e-10;
      on.hasStart = true;
      on.startU = j == 0 ? tn : j == 1 ? 1 : j == 2 ? 1 - tn : 0;
      on.startV = j == 0 ? 0 : j == 1 ? tn : j == 2 ? 1 : 1 - tn;
      auto other = invertPoint(pialPatches[n], x, on);
      if (!other || other->distance >= inv->distance) break;
      inv = std::move(other);
      k = n;
    }
    out.pialLabels[p] = k + 1;
    if (el[k].gyrus != anatomy.pialLabels[p]) ++disagreements;
    out.pialU[p] = static_cast<float>(inv->u);
    out.pialV[p] = static_cast<float>(inv->v);
    pialDistance[p] = inv->distance;
  });
  step("vertices", t0);

  // 8. The file: elements, layout, report.
  t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<double>> whiteByElement(M), pialByElement(M);
  for (int v = 0; v < nw; ++v)
    if (out.whiteLabels[v] > 0 && whiteDistance[v] >= 0) whiteByElement[out.whiteLabels[v] - 1].push_back(whiteDistance[v]);
  for (int p = 0; p < np; ++p)
    if (out.pialLabels[p] > 0 && pialDistance[p] >= 0) pialByElement[out.pialLabels[p] - 1].push_back(pialDistance[p]);
  std::vector<double> allWhite, allPial;
  for (double d : whiteDistance)
    if (d >= 0) allWhite.push_back(d);
  for (double d : pialDistance)
    if (d >= 0) allPial.push_back(d);
  std::vector<int> withinGyrus(anatomy.gyri.size() + 1, 0);
  Json elements = Json::array();
  double maxWhite = 0, maxPial = 0, areaWeighted = 0, before = 0, after = 0, optimized = 0, minJac = 1;
  int maxWhiteId = 0, maxPialId = 0;
  double smallestArea = std::numeric_limits<double>::infinity(), smallestSide = 0, minAreaRatio = 1;
  int smallestId = 0;
  for (int k = 0; k < M; ++k) {
    Element& e = el[k];
    const Gyrus& g = anatomy.gyri[e.gyrus - 1];
    const std::string name = g.name + "." + std::to_string(++withinGyrus[e.gyrus]);
    out.names.push_back(name);
    e.alignmentAfter = principalAlignmentDegrees(whitePatches[k]);
    if (!std::isfinite(e.alignmentAfter)) e.alignmentAfter = 0;
    double area = 0;
    for (const auto& t : e.mesh.triangles)
      area += 0.5 * (e.mesh.vertices[t[1]] - e.mesh.vertices[t[0]]).cross(e.mesh.vertices[t[2]] - e.mesh.vertices[t[0]]).norm();
    areaWeighted += area;
    before += area * e.alignmentBefore;
    optimized += area * (e.reparameterized ? e.alignmentOptimized : e.alignmentBefore);
    after += area * e.alignmentAfter;
    minJac = std::min(minJac, e.minJacobianRatio);
    minAreaRatio = std::min(minAreaRatio, e.map.minAreaRatio);
    if (area < smallestArea)
      smallestArea = area, smallestId = k + 1,
      smallestSide = *std::min_element(e.sideLength.begin(), e.sideLength.end());
    const double wp95 = percentile(whiteByElement[k], 0.95), pp95 = percentile(pialByElement[k], 0.95);
    const double wmax = whiteByElement[k].empty() ? 0 : *std::max_element(whiteByElement[k].begin(), whiteByElement[k].end());
    const double pmax = pialByElement[k].empty() ? 0 : *std::max_element(pialByElement[k].begin(), pialByElement[k].end());
    if (wmax > maxWhite) maxWhite = wmax, maxWhiteId = k + 1;
    if (pmax > maxPial) maxPial = pmax, maxPialId = k + 1;
    Json cw = Json::array(), cp = Json::array(), nb = Json::array();
    for (int c = 0; c < 4; ++c) {
      cw.push(point(mesh.vertices[e.corners[c]]));
      cp.push(point(columnEnd[e.corners[c]]));
      nb.push(e.neighbour[c] < 0 ? Json() : Json(e.neighbour[c] + 1));
    }
    Json j = Json::object();
    j.set("id", k + 1)
        .set("gyrus", e.gyrus)
        .set("lobe", g.lobe)
        .set("name", name)
        .set("corners", Json::object().set("pial", cp).set("white", cw))
        .set("neighbours", nb)
        .set("patch", Json::object().set("pial", splineJson(pialPatches[k])).set("white", splineJson(whitePatches[k])))
        .set("fit", Json::object()
                        .set("pial", Json::object().set("p95_mm", pp95).set("max_mm", pmax).set("vertices", static_cast<double>(pialByElement[k].size())))
                        .set("white", Json::object().set("p95_mm", wp95).set("max_mm", wmax).set("vertices", static_cast<double>(whiteByElement[k].size()))))
        .set("alignment_deg", Json::object()
                                  .set("before", e.alignmentBefore)
                                  .set("after", e.alignmentAfter)
                                  .set("optimized", e.reparameterized ? e.alignmentOptimized : e.alignmentBefore))
        .set("area_mm2", area)
        .set("grid", Json::array().push(e.nu).push(e.nv));
    elements.push(j);
  }
  // Corners: valence = elements having it; on the border when a triangle around it is not neocortex.
  std::vector<int> valence(cornerVertex.size(), 0);
  for (int k = 0; k < M; ++k)
    for (int c = 0; c < 4; ++c) ++valence[pl.corner[k][c]];
  std::vector<char> onBorder(mesh.vertices.size(), 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (elementOfTriangle[t] < 0)
      for (int v : mesh.triangles[t]) onBorder[v] = 1;
  int irregular = 0;
  Json irregularList = Json::array();
  std::map<int, int> borderCounts;
  for (size_t c = 0; c < cornerVertex.size(); ++c) {
    const int v = cornerVertex[c];
    if (onBorder[v]) {
      ++borderCounts[valence[c]];
      continue;
    }
    if (valence[c] == 4) continue;
    ++irregular;
    std::vector<int> gyri;
    for (int k = 0; k < M; ++k)
      for (int cc = 0; cc < 4; ++cc)
        if (el[k].corners[cc] == v && std::find(gyri.begin(), gyri.end(), el[k].gyrus) == gyri.end()) gyri.push_back(el[k].gyrus);
    std::sort(gyri.begin(), gyri.end());
    irregularList.push(Json::object()
                           .set("white", point(mesh.vertices[v]))
                           .set("valence", valence[c])
                           .set("gyri", Json::numbers(gyri.begin(), gyri.end())));
  }
  Json border = Json::object();
  for (const auto& [n, count] : borderCounts) border.set(std::to_string(n), count);
  Json perGyrus = Json::array();
  for (const Gyrus& g : anatomy.gyri)
    perGyrus.push(Json::object().set("gyrus", g.id).set("name", g.name).set("macro_elements", withinGyrus[g.id]));
  Json sides = Json::array();
  for (int k = 0; k < M; ++k)
    for (int s = 0; s < 4; ++s) {
      const int nb = el[k].neighbour[s];
      if (nb >= 0 && nb < k) continue;
      Json w = Json::array(), p = Json::array();
      for (int v : el[k].sides[s]) w.push(point(mesh.vertices[v])), p.push(point(columnEnd[v]));
      Json mes = Json::array();
      mes.push(k + 1).push(nb < 0 ? Json() : Json(nb + 1));
      sides.push(Json::object().set("macro_elements", mes).set("white", w).set("pial", p));
    }
  out.layout = Json::object();
  out.layout.set("macro_elements", M)
      .set("corners", static_cast<double>(cornerVertex.size()))
      .set("irregular_corners", irregular)
      .set("irregular", irregularList)
      .set("border_corners", border)
      .set("t_junctions", layout.tJunctions)
      .set("faces", layout.faces)
      .set("split_faces", layout.splitFaces)
      .set("cuts", layout.cuts)
      .set("lines", Json::object().set("kept", faces.linesKept).set("dropped", faces.linesDropped))
      .set("smallest", Json::object().set("id", smallestId).set("area_mm2", smallestArea).set("shortest_side_mm", smallestSide))
      .set("per_gyrus", perGyrus);
  Json layoutWithSides = out.layout;
  layoutWithSides.set("sides", sides);
  auto seamJson = [](const SeamStats& s) {
    return Json::object()
        .set("gap_max_mm", s.gapMaxMm)
        .set("tangent_angle_p95_deg", s.angleP95Deg)
        .set("tangent_angle_max_deg", s.angleMaxDeg)
        .set("samples", s.samples);
  };
  Json report = Json::object();
  report
      .set("fit", Json::object()
                      .set("white", Json::object().set("p95_mm", percentile(allWhite, 0.95)).set("max_mm", maxWhite).set("max_id", maxWhiteId).set("vertices", static_cast<double>(allWhite.size())))
                      .set("pial", Json::object().set("p95_mm", percentile(allPial, 0.95)).set("max_mm", maxPial).set("max_id", maxPialId).set("vertices", static_cast<double>(allPial.size()))))
      .set("seams", Json::object().set("white", seamJson(seamsWhite)).set("pial", seamJson(seamsPial)))
      .set("alignment_deg", Json::object()
                                .set("before", areaWeighted > 0 ? before / areaWeighted : 0)
                                .set("optimized", areaWeighted > 0 ? optimized / areaWeighted : 0)
                                .set("after", areaWeighted > 0 ? after / areaWeighted : 0))
      .set("parameterization", Json::object().set("min_area_ratio", minAreaRatio).set("flipped_triangles", 0).set("flat_triangle_maps", flatFallbacks.load()))
      .set("reparameterization", Json::object().set("min_jacobian_ratio", minJac).set("failed", reparameterizationFailures.load()))
      .set("pial_correction", Json::object()
                                  .set("rounds", pialCorrection.rounds)
                                  .set("resampled_nodes", static_cast<double>(pialCorrection.resampledNodes))
                                  .set("nodes", static_cast<double>(pialCorrection.nodes))
                                  .set("inside_vertices", static_cast<double>(pialCorrection.insideVertices)))
      .set("pairing", Json::object().set("min_hex_jacobian_mm3", minHexJacobian).set("negative_points", negativeHexPoints))
      .set("pial_gyrus_disagreements", disagreements.load())
      .set("first_fits", Json::object()
                             .set("count", M)
                             .set("seconds", std::accumulate(fitSeconds.begin(), fitSeconds.end(), 0.0))
                             .set("grid_nodes", [&] {
                               double n = 0;
                               for (const Element& e : el) n += double(e.nu) * e.nv;
                               return n;
                             }()))
      .set("flat_triangles", Json::object().set("flipped", flatFlipped).set("left", flatLeft))
      .set("mean_edge_mm", meanEdge)
      .set("vertices", Json::object().set("white_input", inputVertices).set("white_layout", nw));
  step("report", t0);
  steps.set("total_s", secondsSince(start));
  report.set("steps_s", steps);
  // The hierarchy's top for the element stage, which reads this file alone.
  Json lobes = Json::array();
  for (const Lobe& l : folder.anatomy.lobes) lobes.push(Json::object().set("id", l.id).set("name", l.name));
  out.json = Json::object();
  out.json.set("format", "brainforest-macro-elements")
      .set("version", 1)
      .set("hemisphere", folder.hemisphere)
      .set("relative_smoothing", options.relativeSmoothing)
      .set("lobes", lobes)
      .set("macro_elements", elements)
      .set("layout", layoutWithSides)
      .set("report", report);
  out.layout.set("time_s", secondsSince(start));
  progress.report("macro-elements: done", 1.0);
  return out;
}

Status writeMacroElements(const std::string& dir, const AnatomyFolder& folder, const MacroElementResult& result) {
  auto staged = io::StagedFiles::open(dir, "macro-elements");
  if (!staged) return staged.status();
  const char* structure = folder.hemisphere == "left" ? "CortexLeft" : "CortexRight";
  std::vector<io::GiftiLabel> table = {io::labelWithColour(0, "non-neocortex")};
  for (size_t k = 0; k < result.names.size(); ++k) table.push_back(io::labelWithColour(static_cast<int>(k + 1), result.names[k]));
  auto uvArrays = [](const std::vector<float>& u, const std::vector<float>& v) {
    std::vector<io::NamedVertexArray> a(2);
    a[0].name = "u";
    a[1].name = "v";
    a[0].values.assign(u.begin(), u.end());
    a[1].values.assign(v.begin(), v.end());
    return a;
  };
  if (auto s = io::writeGiftiSurface(staged->path("white.surf.gii"), result.white, structure); !s) return s;
  if (auto s = io::writeGiftiSurface(staged->path("pial.surf.gii"), *result.pial, structure); !s) return s;
  if (auto s = io::writeGiftiLabels(staged->path("white.macro_elements.label.gii"), result.whiteLabels, table, structure); !s) return s;
  if (auto s = io::writeGiftiLabels(staged->path("pial.macro_elements.label.gii"), result.pialLabels, table, structure); !s) return s;
  if (auto s = io::writeGiftiMetrics(staged->path("white.uv.func.gii"), uvArrays(result.whiteU, result.whiteV)); !s) return s;
  if (auto s = io::writeGiftiMetrics(staged->path("pial.uv.func.gii"), uvArrays(result.pialU, result.pialV)); !s) return s;
  if (auto s = io::writeFileAtomic(staged->path("macro_elements.json"), withoutTimings(result.json).dump() + "\n"); !s) return s;
  return staged->commit();
}

}  // namespace bf
