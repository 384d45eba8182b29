// The anatomy stage's steps in order; see anatomy_stage.h.
#include "anatomy/anatomy_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include "anatomy/anatomy_json.h"
#include "anatomy/convex_hull.h"
#include "anatomy/cortical_columns.h"
#include "anatomy/gyral_labelling.h"
#include "anatomy/gyral_ribs.h"
#include "anatomy/neocortex_mask.h"
#include "anatomy/nesting_repair.h"
#include "anatomy/pial_offset_intersections.h"
#include "anatomy/sulcal_depth.h"
#include "anatomy/surface_atlas_labels.h"
#include "anatomy/surface_nesting.h"
#include "anatomy/surface_point.h"
#include "core/parallel.h"
#include "core/report_timings.h"
#include "core/union_find.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/surface_guarantees.h"
#include "surfaces/taubin_smoothing.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// AAL: Hippocampus and Amygdala are archicortex and nuclei, not neocortex (docs/formats.md).
bool excludedByName(const std::string& name) {
  return name.rfind("Hippocampus", 0) == 0 || name.rfind("Amygdala", 0) == 0;
}
bool corticalGroup(int group) { return group == 2 || group == 3 || group == 4 || group == 5 || group == 6 || group == 8; }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

Status checkSurface(const TriangleMesh& mesh, const std::string& path) {
  const SurfaceGuarantees g = checkClosedSurface(mesh);
  if (!g.closed) return Status::fail(path + ": not a closed surface (" + std::to_string(g.boundaryEdges) + " boundary edges)");
  if (!g.manifold)
    return Status::fail(path + ": not a manifold surface (" + std::to_string(g.nonManifoldEdges) + " non-manifold edges, " +
                        std::to_string(g.nonManifoldVertices) + " non-manifold vertices)");
  if (!g.oriented) return Status::fail(path + ": not consistently oriented (" + std::to_string(g.misorientedEdges) + " edges)");
  if (!g.outward) return Status::fail(path + ": oriented inward (negative enclosed volume)");
  if (g.components != 1) return Status::fail(path + ": " + std::to_string(g.components) + " components, expected one hemisphere surface");
  return Status::ok();
}

// Per pial vertex, the gyrus of the white vertex nearest to where its column lands.
std::vector<int> labelsAlongColumns(const TriangleMesh& white, const std::vector<int>& whiteLabels,
                                    const std::vector<Eigen::Vector3d>& ends, const std::vector<int>& endTriangles) {
  std::vector<int> labels(ends.size(), 0);
  for (size_t v = 0; v < ends.size(); ++v) {
    const int t = endTriangles[v];
    if (t < 0) continue;
    int best = white.triangles[t][0];
    double bestD = 1e300;
    for (int c = 0; c < 3; ++c) {
      const int w = white.triangles[t][c];
      const double d = (white.vertices[w] - ends[v]).squaredNorm();
      if (d < bestD) bestD = d, best = w;
    }
    labels[v] = whiteLabels[best];
  }
  return labels;
}

}  // namespace

Result<AnatomyResult> computeAnatomy(const AnatomyInputs& in, const AnatomyOptions& options, const Progress& progress) {
  using R = Result<AnatomyResult>;
  const auto start = Clock::now();
  Json steps = Json::object();
  auto timed = [&](const char* name, Clock::time_point t0) { steps.set(name, std::round(secondsSince(t0) * 1000) / 1000); };

  // ---- Inputs -------------------------------------------------------------
  auto t0 = Clock::now();
  Status pialChecked = Status::ok(), whiteChecked = Status::ok();
  parallelInvoke({[&] { pialChecked = checkSurface(in.pial, in.pialPath); },
                  [&] { whiteChecked = checkSurface(in.white, in.whitePath); }});
  if (!pialChecked) return R::failFrom(pialChecked);
  if (!whiteChecked) return R::failFrom(whiteChecked);
  const int side = in.rightHemisphere ? 2 : 1, otherSide = 3 - side;
  // Every label of the atlas must be in the table.
  {
    std::set<int> values(in.atlas.data.begin(), in.atlas.data.end());
    for (int l : values)
      if (l != 0 && !in.table.find(l))
        return R::fail(in.atlasPath + ": label " + std::to_string(l) + " is not in the table " + in.tablePath);
  }
  int maxLabel = 0;
  for (const auto& [index, label] : in.table.labels) maxLabel = std::max(maxLabel, index);
  std::vector<uint8_t> cortical(maxLabel + 1, 0), any(maxLabel + 1, 0);
  for (const auto& [index, label] : in.table.labels) {
    if (index <= 0) continue;
    any[index] = 1;
    if (corticalGroup(label.code / 1000) && label.code % 10 == side && !excludedByName(label.name)) cortical[index] = 1;
  }
  timed("inputs_s", t0);

  // ---- Smoothed copies, sulcal depth --------------------------------------
  t0 = Clock::now();
  progress.report("anatomy: smoothing", 0.0);
  const MeshAdjacency whiteAdjacency = buildMeshAdjacency(in.white), pialAdjacency = buildMeshAdjacency(in.pial);
  TaubinOptions taubin;
  taubin.iterations = options.smoothingIterations;
  std::vector<Eigen::Vector3d> whiteSmooth, pialSmooth;
  parallelInvoke({[&] { whiteSmooth = taubinSmoothing(in.white, whiteAdjacency, taubin); },
                  [&] { pialSmooth = taubinSmoothing(in.pial, pialAdjacency, taubin); }});
  timed("smoothing_s", t0);
  t0 = Clock::now();
  progress.report("anatomy: sulcal depth", 0.1);
  auto hull = convexHullPlanes(pialSmooth);
  if (!hull) return R::fail(in.pialPath + ": " + hull.message());
  const std::vector<double> whiteDepth = depthBelowHull(whiteSmooth, *hull);
  const std::vector<double> pialDepth = depthBelowHull(pialSmooth, *hull);
  timed("depth_s", t0);

  // ---- Atlas labels on the white surface ----------------------------------
  t0 = Clock::now();
  progress.report("anatomy: atlas labels", 0.2);
  const std::vector<int> whiteAtlas = nearestAtlasLabels(in.white.vertices, in.atlas, in.atlasShift, cortical,
                                                         options.labelRadiusMm);
  const std::vector<int> whiteAny = nearestAtlasLabels(in.white.vertices, in.atlas, in.atlasShift, any,
                                                       options.labelRadiusMm);
  {
    size_t labelled = 0, thisSide = 0, thatSide = 0;
    std::map<int, size_t> thatNames;
    for (int l : whiteAny) {
      if (l == 0) continue;
      ++labelled;
      const int s = in.table.find(l)->code % 10;
      if (s == side) ++thisSide;
      if (s == otherSide) ++thatSide, ++thatNames[l];
    }
    const double overlap = static_cast<double>(labelled) / std::max<size_t>(1, whiteAny.size());
    if (overlap < 0.2)
      return R::fail(in.atlasPath + ": the atlas does not overlap the surfaces (" +
                     std::to_string(static_cast<int>(std::round(100 * overlap))) +
                     " % of white vertices have a label within " + std::to_string(options.labelRadiusMm).substr(0, 3) +
                     " mm; check --atlas-shift and the surfaces' space)");
    if (thatSide > thisSide) {
      int common = thatNames.begin()->first;
      for (const auto& [l, c] : thatNames)
        if (c > thatNames[common]) common = l;
      return R::fail(in.atlasPath + ": the labels at the surfaces are of the " + (side == 2 ? "left" : "right") +
                     " hemisphere (e.g. " + in.table.find(common)->name + "), not the " + (side == 2 ? "right" : "left") +
                     " one given by --hemisphere");
    }
  }
  timed("atlas_labels_s", t0);

  // ---- Nesting over the neocortex, repaired where the surfaces weave ------
  t0 = Clock::now();
  progress.report("anatomy: nesting", 0.3);
  std::vector<uint8_t> neocortexMask(whiteAtlas.size());
  for (size_t v = 0; v < whiteAtlas.size(); ++v) neocortexMask[v] = whiteAtlas[v] > 0;
  AnatomyResult result;
  result.white = in.white;
  result.pial = in.pial;
  TriangleMesh& white = result.white;
  TriangleMesh& pial = result.pial;
  auto notNested = [&](const SurfaceNesting& n, const std::string& why) {
    char buf[500];
    std::snprintf(buf, sizeof buf,
                  "%s: the white surface is not inside the pial surface %s over the neocortex: %d of %d white vertices "
                  "outside (min distance %.3f mm)%s%s",
                  in.whitePath.c_str(), in.pialPath.c_str(), n.outside, n.vertices, n.minMm,
                  n.surfacesIntersect ? ", and the surfaces intersect" : "", why.c_str());
    return R::fail(buf);
  };
  auto repair = repairNesting(white, pial, neocortexMask);
  if (!repair) {
    // Most of the neocortex outside: the wrong surfaces (swapped, another subject's), not a seam to repair.
    auto before = measureNesting(in.white, in.pial, neocortexMask);
    if (!before) return R::fail("nesting check: " + before.message());
    return notNested(*before, (before->outside > 0.1 * before->vertices ? " (swapped?); " : "; ") + repair.message());
  }
  const SurfaceNesting before = restrictNesting(repair->before, in.white, neocortexMask);
  const SurfaceNesting after = restrictNesting(repair->after, white, neocortexMask);
  // What the repair could not clear over the neocortex: the nesting defects, white vertices on or outside the
  // pial surface or on a triangle crossing it.  On Colin27 they are ~0.05 % of the neocortex, where a pial
  // sulcus left a tiling spike through the white between two sections or along the medial wall's edge; they are
  // reported (anatomy.json nesting.defects), and the rest of the neocortex must be strictly nested.  More than
  // maxNestingDefectFraction of the neocortex's area is not a seam but the wrong surfaces.
  std::vector<int> defects;
  std::vector<uint8_t> nestedMask = neocortexMask;
  for (size_t v = 0; v < white.vertices.size(); ++v)
    if (neocortexMask[v] && (repair->after.signedDistanceMm[v] <= 1e-4 || repair->after.onCrossingTriangle[v]))
      defects.push_back(static_cast<int>(v)), nestedMask[v] = 0;
  const std::vector<double> whiteArea = vertexAreas(white, white.vertices);
  double defectArea = 0, neocortexArea = 0;
  for (size_t v = 0; v < white.vertices.size(); ++v)
    if (neocortexMask[v]) neocortexArea += whiteArea[v];
  for (int v : defects) defectArea += whiteArea[v];
  if (defectArea > options.maxNestingDefectFraction * neocortexArea) return notNested(after, " after the repair");
  const SurfaceNesting nested = restrictNesting(repair->after, white, nestedMask);
  if (nested.outside > 0 || nested.on > 0 || nested.surfacesIntersect)
    return notNested(nested, " after the repair, outside its defects");
  int defectClusters = 0;
  {
    UnionFind sets(static_cast<int>(white.vertices.size()));
    std::vector<uint8_t> isDefect(white.vertices.size(), 0);
    for (int v : defects) isDefect[v] = 1;
    for (int v : defects)
      for (const int* w = whiteAdjacency.neighboursBegin(v); w != whiteAdjacency.neighboursEnd(v); ++w)
        if (isDefect[*w]) sets.unite(v, *w);
    for (int v : defects) defectClusters += sets.find(v) == v;
  }
  result.nestingDefects = defects;
  Json nestingReport = Json::object();
  nestingReport.set("before", nestingJson(before))
      .set("after", nestingJson(after))
      .set("after_outside_defects", nestingJson(nested))
      .set("defects", Json::object()
                          .set("vertices", static_cast<int>(defects.size()))
                          .set("clusters", defectClusters)
                          .set("area_mm2", defectArea)
                          .set("fraction_of_neocortex", neocortexArea > 0 ? defectArea / neocortexArea : 0.0))
      .set("repair", Json::object()
                         .set("rounds", repair->rounds)
                         .set("white_vertices_moved", repair->whiteVerticesMoved)
                         .set("pial_vertices_moved", repair->pialVerticesMoved)
                         .set("max_white_displacement_mm", repair->maxWhiteDisplacementMm)
                         .set("max_pial_displacement_mm", repair->maxPialDisplacementMm)
                         .set("pial_vertices_inside_white_before", repair->pialInsideBefore)
                         .set("whole_surface_before", nestingJson(restrictNesting(repair->before, in.white)))
                         .set("whole_surface_after", nestingJson(restrictNesting(repair->after, white)))
                         .set("self_intersection_free", repair->selfIntersectionFree)
                         .set("seconds", Json::object()
                                             .set("measure", repair->measureSeconds)
                                             .set("move", repair->moveSeconds)
                                             .set("folds", repair->foldSeconds)));
  result.nesting = nestingReport;
  timed("nesting_s", t0);

  // ---- Columns ------------------------------------------------------------
  t0 = Clock::now();
  progress.report("anatomy: columns", 0.4);
  Json offsetReport;
  std::unique_ptr<TriangleBvh> offsetTree;
  Result<CorticalColumns> columns = Result<CorticalColumns>::fail("not run");
  SurfaceTrees trees{repair->whiteTree.get(), repair->pialTree.get()};  // of the repaired surfaces
  if (options.columns == AnatomyOptions::Columns::laplace) {
    columns = corticalColumns(white, pial, {}, {}, trees);
    if (!columns) return R::fail("columns: " + columns.message());
  } else {
    // The pial surface grown from the white (anatomy/pial_offset.h): one straight column per white vertex.
    auto offset = offsetPial(white, whiteAdjacency, whiteSmooth, *repair->whiteTree, *repair->pialTree, options.offset);
    if (!offset) return R::fail(in.pialPath + ": " + offset.message());
    auto crossings = removeOffsetIntersections(white, whiteAdjacency, *offset, options.offset);
    if (!crossings) return R::fail(in.pialPath + ": " + crossings.message());
    if (offset->invalidPrisms > 0)
      return R::fail(in.pialPath + ": the offset pial surface turns over above " + std::to_string(offset->invalidPrisms) +
                     " white triangles (guarantee oriented)");
    result.inputPial = pial;
    pial.vertices = offset->pialVertices(white.vertices);
    pial.triangles = white.triangles;
    offsetTree = std::make_unique<TriangleBvh>(pial);
    trees.pial = offsetTree.get();
    CorticalColumns c;
    c.whiteToPial = pial.vertices;
    c.pialToWhite = white.vertices;
    c.whiteLengthMm = offset->thicknessMm;
    c.pialLengthMm = offset->thicknessMm;
    c.whiteToPialTriangle.resize(white.vertices.size());
    for (size_t v = 0; v < white.vertices.size(); ++v)
      c.whiteToPialTriangle[v] = whiteAdjacency.vertexTriangles[whiteAdjacency.triangleOffsets[v]];
    c.pialToWhiteTriangle = c.whiteToPialTriangle;
    c.whiteFellBack.assign(white.vertices.size(), 0);
    c.pialFellBack = c.whiteFellBack;
    columns = std::move(c);
    // Over the neocortex: what set the thickness, and how far the input pial is from the grown one.
    int byLimit[6] = {0, 0, 0, 0, 0, 0};
    std::vector<double> thickness, inputDistance;
    int neocortexVertices = 0, shrunk = 0;
    for (size_t v = 0; v < white.vertices.size(); ++v) {
      if (!neocortexMask[v]) continue;
      ++neocortexVertices;
      ++byLimit[static_cast<int>(offset->limit[v])];
      shrunk += offset->shrunk[v];
      thickness.push_back(offset->thicknessMm[v]);
    }
    std::vector<double> distance(white.vertices.size(), -1);
    parallelFor(white.vertices.size(), [&](size_t v) {
      if (neocortexMask[v]) distance[v] = repair->pialTree->closestPoint(pial.vertices[v]).distance;
    });
    for (double x : distance)
      if (x >= 0) inputDistance.push_back(x);
    const char* limitNames[6] = {"pial", "midline", "white", "maximum", "minimum", "slope"};
    Json limits = Json::object();
    for (int k = 0; k < 6; ++k) limits.set(limitNames[k], byLimit[k]);
    offsetReport = Json::object();
    offsetReport.set("neocortex_vertices", neocortexVertices)
        .set("limited_by", limits)
        .set("directions_blended", offset->directionsBlended)
        .set("rays_without_pial", offset->noPialHit)
        .set("shrunk_vertices", shrunk)
        .set("shrink_rounds", offset->shrinkRounds)
        .set("intersecting_triangles_before", crossings->firstTriangles)
        .set("intersection_rounds", crossings->rounds)
        .set("thickness_mm", Json::object()
                                 .set("p5", percentile(thickness, 0.05))
                                 .set("median", percentile(thickness, 0.5))
                                 .set("p95", percentile(thickness, 0.95)))
        .set("distance_to_input_pial_mm", Json::object()
                                              .set("median", percentile(inputDistance, 0.5))
                                              .set("p95", percentile(inputDistance, 0.95)))
        .set("seconds", Json::object().set("offset", offset->seconds).set("intersections", crossings->seconds));
  }
  const ColumnCheck columnCheck = checkColumns(white, pial, *columns, trees);
  // The pial surface's own adjacency from here on: the white's when the pial was grown from it.
  const MeshAdjacency& pialMeshAdjacency = pial.triangles == in.pial.triangles ? pialAdjacency : whiteAdjacency;
  timed("columns_s", t0);

  // ---- Gyri on the white surface, carried to the pial ---------------------
  t0 = Clock::now();
  progress.report("anatomy: gyri", 0.6);
  const std::vector<double> pialArea = vertexAreas(pial, pial.vertices);
  GyralLabellingOptions labelling;
  labelling.seedErosionMm = options.seedErosionMm;
  // The atlas at the middle of each column, where the grey matter it was drawn on is; the neocortex mask
  // smoothed over the surface (anatomy/neocortex_mask.h).
  std::vector<Eigen::Vector3d> midpoints(white.vertices.size());
  for (size_t v = 0; v < midpoints.size(); ++v) midpoints[v] = 0.5 * (white.vertices[v] + columns->whiteToPial[v]);
  const std::vector<int> direct = atlasLabelsAt(midpoints, in.atlas, in.atlasShift);
  std::vector<uint8_t> inside(direct.size());
  for (size_t v = 0; v < direct.size(); ++v)
    inside[v] = direct[v] > 0 && direct[v] < static_cast<int>(cortical.size()) && cortical[direct[v]];
  const std::vector<uint8_t> neocortex = smoothedMask(whiteAdjacency, inside, options.maskSmoothingIterations);
  std::vector<int> columnAtlas = nearestAtlasLabels(midpoints, in.atlas, in.atlasShift, cortical, options.labelRadiusMm);
  for (size_t v = 0; v < columnAtlas.size(); ++v)
    if (!neocortex[v]) columnAtlas[v] = 0;
  GyralLabelling gyri = labelGyri(white, whiteAdjacency, whiteSmooth, whiteDepth, whiteArea, columnAtlas, labelling);
  std::vector<int> pialAtlasLabels = labelsAlongColumns(white, gyri.labels, columns->pialToWhite, columns->pialToWhiteTriangle);
  DiskCleaning pialCleaning = makeGyriDisks(pial, pialMeshAdjacency, pialArea, pialAtlasLabels, labelling.minExcludedAreaMm2);
  timed("gyri_s", t0);

  // Gyrus ids 1..G in atlas-index order, lobes in AAL group order.
  GyralAnatomy& a = result.anatomy;
  std::map<int, int> idOf;  // atlas index -> gyrus id
  {
    std::set<int> present;
    for (int l : gyri.labels)
      if (l > 0) present.insert(l);
    for (int l : pialAtlasLabels)
      if (l > 0) present.insert(l);
    std::map<int, int> lobeOfGroup;
    std::set<int> groups;
    for (int l : present) groups.insert(in.table.find(l)->code / 1000);
    for (int g : groups) {
      Lobe lobe;
      lobe.id = static_cast<int>(a.lobes.size()) + 1;
      lobe.group = g;
      lobe.name = lobeGroupName(g);
      lobeOfGroup[g] = lobe.id;
      a.lobes.push_back(lobe);
    }
    for (int l : present) {
      Gyrus g;
      g.id = static_cast<int>(a.gyri.size()) + 1;
      const AtlasLabel* label = in.table.find(l);
      g.name = label->name;
      g.atlasIndex = l;
      g.atlasCode = label->code;
      g.lobe = lobeOfGroup[label->code / 1000];
      a.lobes[g.lobe - 1].gyri.push_back(g.id);
      idOf[l] = g.id;
      a.gyri.push_back(g);
    }
  }
  auto idToName = [&](int id) { return a.gyri[id - 1].name; };
  auto toIds = [&](const std::vector<int>& labels) {
    std::vector<int> ids(labels.size(), 0);
    for (size_t v = 0; v < labels.size(); ++v) ids[v] = labels[v] > 0 ? idOf[labels[v]] : 0;
    return ids;
  };
  a.whiteLabels = toIds(gyri.labels);
  a.pialLabels = toIds(pialAtlasLabels);
  a.columnEnds = columns->whiteToPial;
  a.pialColumnEnds = columns->pialToWhite;
  // The nesting defects by the gyrus they fell in, for the elements stage to know where the ribbon is missing.
  if (Json* defectsJson = result.nesting.find("defects")) {
    std::map<std::string, int> byGyrus;
    for (int v : result.nestingDefects) ++byGyrus[a.whiteLabels[v] > 0 ? idToName(a.whiteLabels[v]) : "(excluded)"];
    Json counts = Json::object();
    for (const auto& [name, count] : byGyrus) counts.set(name, count);
    defectsJson->set("by_gyrus", counts)
        .set("white_vertices", Json::numbers(result.nestingDefects.begin(), result.nestingDefects.end()));
  }
  for (size_t v = 0; v < a.whiteLabels.size(); ++v) {
    if (a.whiteLabels[v] > 0) a.gyri[a.whiteLabels[v] - 1].areaWhiteMm2 += whiteArea[v];
    else a.nonNeocortexWhiteMm2 += whiteArea[v];
  }
  for (size_t v = 0; v < a.pialLabels.size(); ++v) {
    if (a.pialLabels[v] > 0) a.gyri[a.pialLabels[v] - 1].areaPialMm2 += pialArea[v];
    else a.nonNeocortexPialMm2 += pialArea[v];
  }

  // ---- Borders of both surfaces ---------------------------------------------
  t0 = Clock::now();
  progress.report("anatomy: borders", 0.7);
  std::map<std::pair<int, int>, size_t> verdictOf;  // (gyrus a, gyrus b) -> index in gyri.borders
  for (size_t i = 0; i < gyri.borders.size(); ++i) {
    const int x = idOf[gyri.borders[i].a], y = idOf[gyri.borders[i].b];
    verdictOf[{std::min(x, y), std::max(x, y)}] = i;
  }
  const std::vector<LabelBorder> whiteBorders = labelBorders(white, white.vertices, a.whiteLabels);
  const std::vector<LabelBorder> pialBorders = labelBorders(pial, pial.vertices, a.pialLabels);
  std::map<std::pair<int, int>, const LabelBorder*> pialOf;
  for (const auto& b : pialBorders) pialOf[{b.a, b.b}] = &b;
  double fundusLength = 0, borderLength = 0;
  std::vector<double> deepestOffsets;
  for (const auto& wb : whiteBorders) {
    SulcalBoundary s;
    s.gyrusA = wb.a;
    s.gyrusB = wb.b;
    s.white = wb.line;
    s.lengthWhiteMm = wb.lengthMm;
    if (auto it = pialOf.find({wb.a, wb.b}); it != pialOf.end()) {
      s.pial = it->second->line;
      s.lengthPialMm = it->second->lengthMm;
    }
    if (auto it = verdictOf.find({wb.a, wb.b}); it != verdictOf.end()) {
      s.onFundus = gyri.verdicts[it->second].onFundus;
      if (s.onFundus)
        deepestOffsets.insert(deepestOffsets.end(), gyri.verdicts[it->second].deepestOffsetMm.begin(),
                              gyri.verdicts[it->second].deepestOffsetMm.end());
    }
    borderLength += wb.lengthMm;
    if (s.onFundus) fundusLength += wb.lengthMm;
    a.gyri[wb.a - 1].neighbours.push_back(wb.b);
    a.gyri[wb.b - 1].neighbours.push_back(wb.a);
    a.boundaries.push_back(std::move(s));
  }
  for (auto& g : a.gyri) std::sort(g.neighbours.begin(), g.neighbours.end());
  timed("borders_s", t0);

  // ---- Lines of symmetry and ribs (white), carried to the pial along the columns ----
  t0 = Clock::now();
  progress.report("anatomy: lines of symmetry", 0.8);
  std::vector<Result<GyralLines>> lines(a.gyri.size(), Result<GyralLines>::fail("not run"));
  parallelForDynamic(a.gyri.size(), [&](size_t i) {
    lines[i] = gyralLines(white, whiteAdjacency, a.whiteLabels, a.gyri[i].id, whiteDepth);
  });
  Json lineProblems = Json::array(), domes = Json::array();
  int ribs = 0;
  for (size_t i = 0; i < a.gyri.size(); ++i) {
    Gyrus& g = a.gyri[i];
    if (!lines[i]) {
      lineProblems.push(g.name + ": " + lines[i].message());
      continue;
    }
    if (lines[i]->dome) domes.push(g.name);
    g.symmetryWhite = positionsOf(lines[i]->symmetry, white.vertices);
    g.symmetryPial = positionsOf(lines[i]->symmetry, columns->whiteToPial);
    for (const auto& r : lines[i]->ribs) {
      GyralRib rib;
      rib.white = positionsOf(r.line, white.vertices);
      rib.pial = positionsOf(r.line, columns->whiteToPial);
      rib.bendDeg = r.bendDeg;
      g.ribs.push_back(std::move(rib));
      ++ribs;
    }
  }
  timed("lines_s", t0);

  // ---- Report ---------------------------------------------------------------
  auto names = [&](const std::vector<std::pair<int, int>>& swallowed) {
    Json list = Json::array();
    for (const auto& [l, into] : swallowed)
      list.push(Json::object()
                    .set("gyrus", in.table.find(l)->name)
                    .set("into", into > 0 ? Json(in.table.find(into)->name) : Json("non-neocortex")));
    return list;
  };
  std::set<int> cortexLabels;
  for (size_t l = 0; l < cortical.size(); ++l)
    if (cortical[l]) cortexLabels.insert(static_cast<int>(l));
  std::set<int> onSurface(columnAtlas.begin(), columnAtlas.end());
  Json missing = Json::array();
  for (int l : cortexLabels)
    if (!idOf.count(l)) {
      const bool reached = onSurface.count(l) > 0;
      missing.push(Json::object().set("gyrus", in.table.find(l)->name).set(
          "reason", reached ? "merged into a neighbour (see merged)" : "no atlas voxel of it near the surfaces"));
    }
  Json report = Json::object();
  report.set("gyri", static_cast<double>(a.gyri.size()))
      .set("lobes", static_cast<double>(a.lobes.size()))
      .set("sulcal_boundaries", static_cast<double>(a.boundaries.size()))
      .set("border_length_mm", borderLength)
      .set("fundus_fraction_of_border_length", borderLength > 0 ? fundusLength / borderLength : 0.0)
      .set("fundus_offset_to_deepest_line_mm", Json::object()
                                                   .set("median", percentile(deepestOffsets, 0.5))
                                                   .set("p95", percentile(deepestOffsets, 0.95)))
      .set("seeds", gyri.seeds)
      .set("disks", Json::object().set("white", gyriAreDisks(white, whiteAdjacency, a.whiteLabels)).set("pial", gyriAreDisks(pial, pialMeshAdjacency, a.pialLabels)))
      .set("cleaning", Json::object()
                           .set("white", Json::object()
                                             .set("fragments_merged", gyri.cleaning.fragmentsMerged)
                                             .set("holes_filled", gyri.cleaning.holesFilled)
                                             .set("vertices_relabelled", gyri.cleaning.verticesRelabelled))
                           .set("pial", Json::object()
                                            .set("fragments_merged", pialCleaning.fragmentsMerged)
                                            .set("holes_filled", pialCleaning.holesFilled)
                                            .set("vertices_relabelled", pialCleaning.verticesRelabelled)))
      .set("merged", names(gyri.cleaning.swallowed))
      .set("missing", missing)
      .set("ribs", ribs)
      .set("domes", domes)
      .set("line_problems", lineProblems)
      .set("columns", Json::object()
                          .set("fallbacks", Json::object().set("white", columns->whiteFallbacks).set("pial", columns->pialFallbacks))
                          .set("max_end_distance_mm", columnCheck.maxEndDistanceMm)
                          .set("crossing_white", columnCheck.crossingWhite)
                          .set("crossing_pial", columnCheck.crossingPial)
                          .set("folded_triangles", columnCheck.foldedTriangles)
                          .set("length_median_mm", percentile(columns->whiteLengthMm, 0.5)))
      .set("pial_offset", offsetReport.isNull() ? Json() : offsetReport)
      .set("non_neocortex_mm2", Json::object().set("pial", a.nonNeocortexPialMm2).set("white", a.nonNeocortexWhiteMm2))
      .set("smoothing_iterations", options.smoothingIterations)
      .set("label_radius_mm", options.labelRadiusMm)
      .set("seed_erosion_mm", options.seedErosionMm)
      .set("hull_planes", static_cast<double>(hull->size()))
      .set("depth_p95_mm", Json::object().set("white", percentile(whiteDepth, 0.95)).set("pial", percentile(pialDepth, 0.95)));
  timed("total_s", start);
  report.set("steps_s", steps);
  result.report = report;
  progress.report("anatomy: done", 1.0);
  return result;
}

Status writeAnatomy(const std::string& dir, const AnatomyInputs& in, const AnatomyResult& result) {
  const GyralAnatomy& a = result.anatomy;
  auto staged = io::StagedFiles::open(dir, "anatomy");
  if (!staged) return staged.status();
  const char* structure = in.rightHemisphere ? "CortexRight" : "CortexLeft";
  // The JSON text (10 MB on Colin27) is built while the GIFTI files are written (libgiftiio is not thread-safe,
  // so those go one after the other).
  std::string jsonText;
  auto writeGifti = [&]() -> Status {
    if (auto s = io::writeGiftiSurface(staged->path("pial.surf.gii"), result.pial, structure); !s) return s;
    if (auto s = io::writeGiftiSurface(staged->path("white.surf.gii"), result.white, structure); !s) return s;
    if (!result.inputPial.vertices.empty())
      if (auto s = io::writeGiftiSurface(staged->path("pial.input.surf.gii"), result.inputPial, structure); !s) return s;
    const std::vector<io::GiftiLabel> table = io::gyralLabelTable(a);
    if (auto s = io::writeGiftiLabels(staged->path("pial.gyri.label.gii"), a.pialLabels, table, structure); !s) return s;
    if (auto s = io::writeGiftiLabels(staged->path("white.gyri.label.gii"), a.whiteLabels, table, structure); !s) return s;
    auto writeEnds = [&](const std::string& name, const std::vector<Eigen::Vector3d>& ends) {
      std::vector<io::NamedVertexArray> xyz(3);
      const char* names[3] = {"x", "y", "z"};
      for (int c = 0; c < 3; ++c) {
        xyz[c].name = names[c];
        xyz[c].values.resize(ends.size());
        for (size_t v = 0; v < ends.size(); ++v) xyz[c].values[v] = ends[v][c];
      }
      return io::writeGiftiMetrics(staged->path(name), xyz);
    };
    if (auto s = writeEnds("white.columns.func.gii", a.columnEnds); !s) return s;
    return writeEnds("pial.columns.func.gii", a.pialColumnEnds);
  };
  Status gifti = Status::ok();
  parallelInvoke({[&] { gifti = writeGifti(); },
                  [&] {
                    Json extra = Json::object();
                    extra.set("nesting", result.nesting).set("report", result.report);
                    jsonText = anatomyJson(a, in.rightHemisphere ? "right" : "left", withoutTimings(extra)).dump(1) + "\n";
                  }});
  if (!gifti) return gifti;
  if (auto s = io::writeFileAtomic(staged->path("anatomy.json"), jsonText); !s) return s;
  return staged->commit();
}

}  // namespace bf
