// One-hemisphere white and pial solids from a T1 MRI and an atlas (see header).
#include "volume/hemisphere_segmentation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>

#include "core/parallel.h"
#include "volume/digital_topology.h"
#include "volume/distance_transform.h"
#include "volume/geodesic_voronoi.h"
#include "volume/infratentorial_separation.h"
#include "volume/resample_labels.h"
#include "volume/slice_hole_fill.h"
#include "volume/tissue_mixture.h"
#include "volume/topology_preserving_growth.h"
#include "volume/ventricle_fill.h"
#include "volume/well_composed_repair.h"

namespace bf {
namespace {

// Region classes of the Voronoi partition (seed "labels" are atlas indices;
// the class of an index follows from its code).
enum Region : int { kNoRegion = 0, kLeft = 1, kRight = 2, kInfratentorial = 3 };

// Less cerebellum than this labelled in the brain: the atlas does not label it (AAL's is ~150 ml on Colin27;
// a misregistered cortical label may touch the cerebellum by a few voxels, far below).
constexpr double kMinCerebellarLabelMl = 5.0;

int regionOfCode(int code) {
  if (code / 1000 == 9) return kInfratentorial;  // cerebellum and vermis
  int side = code % 10;
  if (side == 1) return kLeft;
  if (side == 2) return kRight;
  return kInfratentorial;  // unsided labels are midline structures below the cerebrum
}

template <class T>
Volume<T> crop(const Volume<T>& v, const std::array<int, 3>& lo, const std::array<int, 3>& dims) {
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift.block<3, 1>(0, 3) = Eigen::Vector3d(lo[0], lo[1], lo[2]);
  Volume<T> out(dims, v.voxelToWorld * shift, T());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) out.at(i, j, k) = v.at(i + lo[0], j + lo[1], k + lo[2]);
  return out;
}

Json topologyJson(const VolumeTopology& t, double voxelVolume) {
  Json j = Json::object();
  j.set("voxels", t.voxels);
  j.set("volume_ml", t.voxels * voxelVolume / 1000.0);
  j.set("components", t.components);
  j.set("cavities", t.cavities);
  j.set("euler", t.euler);
  j.set("genus", t.tunnels);
  j.set("is_ball", t.isBall());
  return j;
}

double percentile(std::vector<float>& v, double p) {
  if (v.empty()) return 0;
  size_t k = static_cast<size_t>(std::clamp(p, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

Result<HemisphereSegmentation> segmentHemisphere(const ScalarVolume& t1, const LabelVolume& atlas,
                                                 const LabelTable& table, const SegmentationOptions& options,
                                                 const Progress& progress) {
  using Fail = Result<HemisphereSegmentation>;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  Json timings = Json::object();
  auto lap = [&, last = start](const char* name) mutable {
    auto now = Clock::now();
    timings.set(name, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  const int hemi = options.hemisphere == Hemisphere::Left ? kLeft : kRight;

  // 1. Brain voxels: the T1 must be brain-extracted (background zero).
  MaskVolume brain = t1.like<uint8_t>(0);
  int64_t brainVoxels = 0;
  for (size_t s = 0; s < t1.size(); ++s)
    if (t1.data[s] > 0) { brain.data[s] = 1; ++brainVoxels; }
  if (brainVoxels == 0) return Fail::fail("T1 has no voxel above zero");
  if (brainVoxels > static_cast<int64_t>(0.9 * t1.size()))
    return Fail::fail("T1 is not brain-extracted: " + std::to_string(100 * brainVoxels / t1.size()) +
                      "% of voxels are nonzero (expected zero outside the brain, as in ch2better/ch2bet)");

  // 2. Atlas on the T1 grid, seeds of the Voronoi partition.
  progress.report("atlas", 0.0);
  LabelVolume atlasOnGrid = resampleLabelsNearest(atlas, t1.voxelToWorld, t1.dims, options.atlasShift);
  std::map<int, int> regionOfIndex;
  for (const auto& [index, label] : table.labels) regionOfIndex[index] = regionOfCode(label.code);
  const Eigen::Vector4d zRow = t1.voxelToWorld.row(2).transpose();
  auto worldZ = [&](int i, int j, int k) { return zRow[0] * i + zRow[1] * j + zRow[2] * k + zRow[3]; };
  double cerebralFloorZ = INFINITY;  // lowest world z of any cerebral label
  int64_t unknownLabelVoxels = 0, labelledVoxels = 0;
  LabelVolume seeds = atlasOnGrid.like<int32_t>(0);
  for (int k = 0; k < t1.dims[2]; ++k)
    for (int j = 0; j < t1.dims[1]; ++j)
      for (int i = 0; i < t1.dims[0]; ++i) {
        size_t s = t1.index(i, j, k);
        int32_t l = atlasOnGrid.data[s];
        if (!l) continue;
        auto it = regionOfIndex.find(l);
        if (it == regionOfIndex.end()) { ++unknownLabelVoxels; continue; }
        ++labelledVoxels;
        seeds.data[s] = l;
        if (it->second != kInfratentorial && brain.data[s]) cerebralFloorZ = std::min(cerebralFloorZ, worldZ(i, j, k));
      }
  if (labelledVoxels == 0) return Fail::fail("atlas does not overlap the T1 (no labelled voxel on its grid)");
  if (!std::isfinite(cerebralFloorZ)) return Fail::fail("atlas has no cerebral label inside the brain");
  // Tissue below the lowest cerebral label is brainstem or cerebellum: seed it
  // as infratentorial so the brainstem is not claimed by the cerebrum.
  constexpr int32_t kBelowCerebrumSeed = -1;
  for (int k = 0; k < t1.dims[2]; ++k)
    for (int j = 0; j < t1.dims[1]; ++j)
      for (int i = 0; i < t1.dims[0]; ++i) {
        size_t s = t1.index(i, j, k);
        if (brain.data[s] && !seeds.data[s] && worldZ(i, j, k) < cerebralFloorZ) seeds.data[s] = kBelowCerebrumSeed;
      }
  // An atlas without cerebellar labels cannot tell the cerebellum from the cortex above it; the image does.
  int64_t cerebellarVoxels = 0;
  for (size_t s = 0; s < seeds.size(); ++s)
    if (seeds.data[s] > 0 && brain.data[s]) {
      const AtlasLabel* a = table.find(seeds.data[s]);
      cerebellarVoxels += a && a->code / 1000 == 9;
    }
  const double voxelMl = std::abs(t1.voxelToWorld.block<3, 3>(0, 0).determinant()) / 1000.0;
  Json infratentorial = Json::object();
  if (cerebellarVoxels * voxelMl >= kMinCerebellarLabelMl) {
    infratentorial.set("method", "atlas").set("cerebellar_label_ml", cerebellarVoxels * voxelMl);
  } else {
    progress.report("infratentorial separation", 0.0);
    // The lobes that rest on the tentorium: occipital and temporal (AAL's groups 5 and 8).
    MaskVolume roof = brain.like<uint8_t>(0);
    for (size_t s = 0; s < seeds.size(); ++s) {
      const AtlasLabel* a = seeds.data[s] > 0 ? table.find(seeds.data[s]) : nullptr;
      roof.data[s] = a && (a->code / 1000 == 5 || a->code / 1000 == 8);
    }
    auto separated = seedInfratentorialFromImage(t1, brain, roof, seeds, kBelowCerebrumSeed);
    if (!separated) return Fail::fail(separated.message());
    infratentorial = separated->report;
    infratentorial.set("cerebellar_label_ml", cerebellarVoxels * voxelMl)
        .set("warning", "the atlas labels no cerebellum (codes 9xxx): cerebrum and cerebellum were told apart by the "
                        "image (the tentorium's dark gap), not by the atlas");
  }
  lap("atlas_s");

  // Fluid the brain encloses slice by slice (ventricles, some cisterns) joins
  // the partition so that each pocket is given the side of the tissue around it.
  progress.report("enclosed fluid", 0.0);
  // One orientation suffices: which pockets are ventricles is decided by
  // their lining below, and a ventricle may open to the cisterns in two.
  MaskVolume enclosedFluid = sliceHoles(brain, 1);
  MaskVolume partitionDomain = brain;
  for (size_t s = 0; s < brain.size(); ++s) partitionDomain.data[s] |= enclosedFluid.data[s];
  lap("enclosed_fluid_s");

  progress.report("voronoi", 0.0);
  VoronoiPartition voronoi = geodesicVoronoi(seeds, partitionDomain);
  partitionDomain = MaskVolume();
  seeds = LabelVolume();
  auto regionAt = [&](size_t s) {
    int32_t l = voronoi.label.data[s];
    if (l == kBelowCerebrumSeed) return static_cast<int>(kInfratentorial);
    auto it = regionOfIndex.find(l);
    return it == regionOfIndex.end() ? static_cast<int>(kNoRegion) : it->second;
  };
  lap("voronoi_s");

  // 3. Crop to the hemisphere (+ margin for neighbourhoods and hole filling).
  std::array<int, 3> lo{t1.dims[0], t1.dims[1], t1.dims[2]}, hi{-1, -1, -1};
  int64_t hemiVoxels = 0;
  for (int k = 0; k < t1.dims[2]; ++k)
    for (int j = 0; j < t1.dims[1]; ++j)
      for (int i = 0; i < t1.dims[0]; ++i) {
        if (regionAt(t1.index(i, j, k)) != hemi) continue;
        ++hemiVoxels;
        lo = {std::min(lo[0], i), std::min(lo[1], j), std::min(lo[2], k)};
        hi = {std::max(hi[0], i), std::max(hi[1], j), std::max(hi[2], k)};
      }
  if (hemiVoxels == 0) return Fail::fail("no brain voxel is closest to an atlas label of that hemisphere");
  constexpr int kMargin = 3;
  std::array<int, 3> dims;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, lo[a] - kMargin);
    hi[a] = std::min(t1.dims[a] - 1, hi[a] + kMargin);
    dims[a] = hi[a] - lo[a] + 1;
  }
  ScalarVolume t = crop(t1, lo, dims);
  LabelVolume nearest = crop(voronoi.label, lo, dims);
  LabelVolume direct = crop(atlasOnGrid, lo, dims);
  Volume<uint16_t> steps = crop(voronoi.steps, lo, dims);
  MaskVolume fluid = crop(enclosedFluid, lo, dims);
  enclosedFluid = MaskVolume();
  voronoi = VoronoiPartition();
  atlasOnGrid = LabelVolume();
  MaskVolume hemisphere = t.like<uint8_t>(0);
  for (size_t s = 0; s < t.size(); ++s) {
    int32_t l = nearest.data[s];
    auto it = regionOfIndex.find(l);
    hemisphere.data[s] = (t.data[s] > 0 && it != regionOfIndex.end() && it->second == hemi) ? 1 : 0;
  }
  auto groupOf = [&](int32_t index) {
    const AtlasLabel* a = table.find(index);
    return a ? a->code / 1000 : 0;
  };

  // 4. Thresholds from a two-class mixture of the hemisphere's intensities.
  progress.report("tissue mixture", 0.0);
  std::vector<float> samples;
  samples.reserve(static_cast<size_t>(hemiVoxels));
  for (size_t s = 0; s < t.size(); ++s)
    if (hemisphere.data[s]) samples.push_back(t.data[s]);
  auto mixture = fitTissueMixture(samples, 2);
  if (!mixture) return Fail::fail("tissue mixture: " + mixture.message());
  const GaussianClass grey = mixture->classes[0], whiteClass = mixture->classes[1];
  if (whiteClass.mean - grey.mean < grey.sigma)
    return Fail::fail("no grey/white contrast in the T1 (class means " + formatNumber(grey.mean) + " and " +
                      formatNumber(whiteClass.mean) + ")");
  // Boundaries sit where a voxel is half one tissue and half the other: at
  // the midpoint of the pure-tissue means (partial-volume model).  The Bayes
  // boundary of the mixture would sit next to the narrow white peak instead.
  const double greyWhite = 0.5 * (grey.mean + whiteClass.mean);
  const double darkest = *std::min_element(samples.begin(), samples.end());
  const double greyBackground = std::max(darkest, 0.5 * grey.mean);  // background is zero
  samples = {};
  lap("mixture_s");

  // 5. White candidates: bright voxels and deep grey nuclei of the hemisphere,
  //    plus ventricles (slice-wise holes of that set in two or more orientations).
  MaskVolume whiteCore = t.like<uint8_t>(0);
  for (size_t s = 0; s < t.size(); ++s) {
    if (!hemisphere.data[s]) continue;
    bool deepGrey = direct.data[s] && groupOf(direct.data[s]) == 7;
    whiteCore.data[s] = (t.data[s] >= greyWhite || deepGrey) ? 1 : 0;
  }
  // Ventricles: this hemisphere's enclosed fluid nearest to white matter, and
  // anything the white matter itself encloses slice-wise.
  progress.report("ventricle fill", 0.0);
  MaskVolume tissue = t.like<uint8_t>(0);
  for (size_t s = 0; s < t.size(); ++s) {
    tissue.data[s] = t.data[s] > 0 ? 1 : 0;
    fluid.data[s] = (fluid.data[s] && regionOfIndex.count(nearest.data[s]) && regionOfIndex[nearest.data[s]] == hemi) ? 1 : 0;
  }
  MaskVolume ventricles = ventriclesNearestToWhite(fluid, whiteCore, tissue);
  // Holes of white matter + ventricles: also takes in tissue floating in the
  // ventricles (choroid plexus), which reads as grey.
  MaskVolume whiteAndVentricles = whiteCore;
  for (size_t s = 0; s < t.size(); ++s) whiteAndVentricles.data[s] |= ventricles.data[s];
  MaskVolume holes = sliceHoles(whiteAndVentricles, 2);
  whiteAndVentricles = MaskVolume();
  MaskVolume whiteCandidates = whiteCore;
  int64_t filledVoxels = 0;
  for (size_t s = 0; s < t.size(); ++s)
    if ((holes.data[s] || ventricles.data[s]) && !whiteCore.data[s]) { whiteCandidates.data[s] = 1; ++filledVoxels; }
  holes = ventricles = fluid = tissue = MaskVolume();
  lap("candidates_s");

  // Priority: brightest first, so topological cuts fall on the darkest,
  // least certain voxels; fill voxels (ventricles) come last.
  double tMax = 0;
  for (float v : t.data) tMax = std::max<double>(tMax, v);
  constexpr int kLevels = 1024;
  std::vector<uint16_t> priority(t.size(), kLevels);
  for (size_t s = 0; s < t.size(); ++s) {
    if (!whiteCandidates.data[s]) continue;
    double v = whiteCore.data[s] ? t.data[s] : 0.0;
    priority[s] = static_cast<uint16_t>(std::clamp((1.0 - v / tMax) * (kLevels - 1), 0.0, kLevels - 1.0));
  }

  // 6. White solid: grow from the deepest white voxel.
  progress.report("white solid", 0.0);
  size_t seed = 0;
  {
    Volume<float> depth = squaredDistanceTo(whiteCandidates, 0);
    float best = -1;
    for (size_t s = 0; s < depth.size(); ++s)
      if (whiteCandidates.data[s] && depth.data[s] > best) { best = depth.data[s]; seed = s; }
    if (best < 0) return Fail::fail("no white matter found in the hemisphere");
  }
  MaskVolume white = t.like<uint8_t>(0);
  white.data[seed] = 1;
  auto whiteGrowth = growPreservingTopology(white, whiteCandidates, priority, progress);
  if (!whiteGrowth) return Fail::failFrom(whiteGrowth);
  // Well-composed, so that its iso-surface (the contours' source) is a
  // sphere like the digital solid; the flips are simple points, anywhere in
  // the grid (held to the hemisphere, contacts at its cut plane stay).
  auto whiteComposed = makeWellComposed(white, {nullptr, nullptr});
  if (!whiteComposed) return Fail::failFrom(whiteComposed);
  lap("white_growth_s");

  // 7. Pial solid: grow from the white solid into all hemisphere tissue above
  //    the grey/background threshold.
  progress.report("pial solid", 0.0);
  MaskVolume pialCandidates = t.like<uint8_t>(0);
  for (size_t s = 0; s < t.size(); ++s) {
    pialCandidates.data[s] = (white.data[s] || (hemisphere.data[s] && t.data[s] >= greyBackground)) ? 1 : 0;
    if (pialCandidates.data[s])
      priority[s] = static_cast<uint16_t>(std::clamp((1.0 - t.data[s] / tMax) * (kLevels - 1), 0.0, kLevels - 1.0));
  }
  MaskVolume pial = white;
  auto pialGrowth = growPreservingTopology(pial, pialCandidates, priority, progress);
  if (!pialGrowth) return Fail::failFrom(pialGrowth);
  auto pialComposed = makeWellComposed(pial, {nullptr, &white});
  if (!pialComposed) return Fail::failFrom(pialComposed);
  priority = {};
  lap("pial_growth_s");

  MaskVolume ribbon = t.like<uint8_t>(0);
  for (size_t s = 0; s < t.size(); ++s) ribbon.data[s] = (pial.data[s] && !white.data[s]) ? 1 : 0;

  // 8. Report: topology checked independently of the construction.
  progress.report("report", 0.0);
  const double voxelVolume = t.voxelVolume();
  // The four counts are independent: the solids, and what a plain threshold
  // would have given (the candidate sets themselves).
  VolumeTopology whiteTopology, pialTopology, naiveWhite, naivePial;
  parallelInvoke({[&] { whiteTopology = topologyOf(white); }, [&] { pialTopology = topologyOf(pial); }});
  parallelInvoke({[&] { naiveWhite = topologyOf(whiteCore); }, [&] { naivePial = topologyOf(pialCandidates); }});
  lap("topology_s");

  // Thickness, two voxel estimates: (a) at each pial boundary voxel (a ribbon
  // voxel 6-adjacent to the exterior), the distance to the nearest white voxel
  // (closest-point thickness); (b) at every ribbon voxel, distance to white +
  // distance to the exterior (exact for a flat slab; overestimates where
  // sulcal banks touch without visible CSF).  Voxel-centre distances
  // overshoot each face by half a voxel.
  std::vector<float> thickness, slabThickness;
  int64_t ribbonVoxelCount = 0;
  {
    Volume<float> toWhite, toOutside;
    parallelInvoke({[&] { toWhite = squaredDistanceTo(white, 1); }, [&] { toOutside = squaredDistanceTo(pial, 0); }});
    const double h = t.spacing().minCoeff();
    const long sy = dims[0], sz = static_cast<long>(dims[0]) * dims[1];
    for (int k = 1; k + 1 < dims[2]; ++k)
      for (int j = 1; j + 1 < dims[1]; ++j)
        for (int i = 1; i + 1 < dims[0]; ++i) {
          size_t s = t.index(i, j, k);
          if (!ribbon.data[s]) continue;
          ++ribbonVoxelCount;
          double dw = std::sqrt(toWhite.data[s]);
          slabThickness.push_back(static_cast<float>(dw + std::sqrt(toOutside.data[s]) - h));
          bool boundary = !pial.data[s - 1] || !pial.data[s + 1] || !pial.data[s - sy] || !pial.data[s + sy] ||
                          !pial.data[s - sz] || !pial.data[s + sz];
          if (boundary) thickness.push_back(static_cast<float>(dw));
        }
  }
  const int64_t ribbonVoxels = ribbonVoxelCount;
  lap("thickness_s");

  std::map<int, int64_t> ribbonByGroup;
  int64_t covered = 0, coveredNear = 0;
  const double h = t.spacing().minCoeff();
  const uint16_t nearSteps = static_cast<uint16_t>(std::ceil(3.0 / h));  // within ~3 mm (city-block)
  for (size_t s = 0; s < t.size(); ++s) {
    if (!ribbon.data[s]) continue;
    ++ribbonByGroup[groupOf(nearest.data[s])];
    if (direct.data[s] && table.find(direct.data[s])) ++covered;
    if (table.find(nearest.data[s]) && steps.data[s] <= nearSteps) ++coveredNear;
  }
  Json lobes = Json::object();
  for (const auto& [group, count] : ribbonByGroup) {
    Json l = Json::object();
    l.set("aal_group", group * 1000);
    l.set("voxels", count);
    l.set("volume_ml", count * voxelVolume / 1000.0);
    lobes.set(lobeGroupName(group), l);
  }

  double yMin = INFINITY, yMax = -INFINITY;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        if (pial.at(i, j, k)) {
          double y = t.worldOf(i, j, k).y();
          yMin = std::min(yMin, y);
          yMax = std::max(yMax, y);
        }

  Json report = Json::object();
  report.set("hemisphere", hemi == kLeft ? "left" : "right");
  Json thresholds = Json::object();
  thresholds.set("grey_white", greyWhite);
  thresholds.set("grey_background", greyBackground);
  thresholds.set("method", "2-class Gaussian mixture (EM) on hemisphere brain voxels; boundaries at the "
                           "partial-volume midpoints: grey/white = (grey mean + white mean) / 2, "
                           "grey/background = grey mean / 2 (background is zero)");
  thresholds.set("bayes_grey_white", mixture->boundary(0, 1));
  Json classes = Json::array();
  for (const auto& c : mixture->classes) {
    Json cj = Json::object();
    cj.set("weight", c.weight);
    cj.set("mean", c.mean);
    cj.set("sigma", c.sigma);
    classes.push(cj);
  }
  thresholds.set("classes", classes);
  report.set("thresholds", thresholds);
  report.set("infratentorial", infratentorial);
  Json grid = Json::object();
  grid.set("dims", Json::numbers(dims.begin(), dims.end()));
  grid.set("crop_origin_voxel", Json::numbers(lo.begin(), lo.end()));
  grid.set("voxel_volume_mm3", voxelVolume);
  grid.set("atlas_shift_mm", Json::numbers(options.atlasShift.data(), options.atlasShift.data() + 3));
  report.set("grid", grid);
  Json white_j = topologyJson(whiteTopology, voxelVolume);
  white_j.set("candidates", whiteGrowth->candidates + whiteGrowth->seedVoxels);
  white_j.set("rejected_for_topology", whiteGrowth->rejected);
  white_j.set("ventricle_fill_voxels", filledVoxels);
  white_j.set("ventricle_fill_ml", filledVoxels * voxelVolume / 1000.0);
  white_j.set("well_composed", Json::object()
                                  .set("added", static_cast<double>(whiteComposed->added))
                                  .set("removed", static_cast<double>(whiteComposed->removed))
                                  .set("critical_left", static_cast<double>(whiteComposed->remaining))
                                  .set("passes", whiteComposed->passes));

  white_j.set("naive_threshold", topologyJson(naiveWhite, voxelVolume));
  report.set("white", white_j);
  Json pial_j = topologyJson(pialTopology, voxelVolume);
  pial_j.set("candidates", pialGrowth->candidates + pialGrowth->seedVoxels);
  pial_j.set("rejected_for_topology", pialGrowth->rejected);
  pial_j.set("well_composed", Json::object()
                                 .set("added", static_cast<double>(pialComposed->added))
                                 .set("removed", static_cast<double>(pialComposed->removed))
                                 .set("critical_left", static_cast<double>(pialComposed->remaining))
                                 .set("passes", pialComposed->passes));
  pial_j.set("naive_threshold", topologyJson(naivePial, voxelVolume));
  report.set("pial", pial_j);
  Json ribbon_j = Json::object();
  ribbon_j.set("voxels", ribbonVoxels);
  ribbon_j.set("volume_ml", ribbonVoxels * voxelVolume / 1000.0);
  ribbon_j.set("by_lobe", lobes);
  report.set("ribbon", ribbon_j);
  Json thick = Json::object();
  thick.set("median_mm", percentile(thickness, 0.5));
  thick.set("p10_mm", percentile(thickness, 0.1));
  thick.set("p90_mm", percentile(thickness, 0.9));
  thick.set("samples", static_cast<int64_t>(thickness.size()));
  thick.set("method", "closest-point: at pial boundary voxels, distance to the nearest white voxel");
  Json slab = Json::object();
  slab.set("median_mm", percentile(slabThickness, 0.5));
  slab.set("p10_mm", percentile(slabThickness, 0.1));
  slab.set("p90_mm", percentile(slabThickness, 0.9));
  slab.set("method", "every ribbon voxel: distance to white + distance to exterior - one voxel");
  thick.set("slab_estimate", slab);
  report.set("thickness", thick);
  Json coverage = Json::object();
  coverage.set("direct", ribbonVoxels ? static_cast<double>(covered) / ribbonVoxels : 0.0);
  coverage.set("nearest_within_3mm", ribbonVoxels ? static_cast<double>(coveredNear) / ribbonVoxels : 0.0);
  coverage.set("unknown_label_voxels", unknownLabelVoxels);
  report.set("atlas_coverage", coverage);
  Json extent = Json::object();
  extent.set("y_min_mm", yMin);
  extent.set("y_max_mm", yMax);
  report.set("pial_extent", extent);
  report.set("timings_s", timings);
  report.set("total_s", std::chrono::duration<double>(Clock::now() - start).count());

  HemisphereSegmentation out;
  out.white = std::move(white);
  out.pial = std::move(pial);
  out.ribbon = std::move(ribbon);
  out.report = std::move(report);
  return out;
}

}  // namespace bf
