// Infratentorial seeds from the image (see infratentorial_separation.h).
#include "volume/infratentorial_separation.h"

#include <array>
#include <cmath>

#include "volume/geodesic_voronoi.h"
#include "volume/tissue_mixture.h"

namespace bf {

namespace {

// Sets unlabelled brain voxels more than kMarginMm below the floor of their column to `infra`; the floor of
// a column is the lowest `roof` voxel among the columns within kReachMm (a square window).  Only the lobes
// over the tentorium make floors: under the cingulate or the thalamus lies cerebrum (corpus callosum,
// fornix, hypothalamus), under the occipital and temporal lobes only the cerebellum.
int64_t seedBelowColumnFloors(const ScalarVolume& t1, const MaskVolume& roof, LabelVolume& seeds,
                              int32_t infra) {
  constexpr double kMarginMm = 3.0, kReachMm = 5.0;
  // The voxel axis nearest to world z is the column axis; world z along it decides "below".
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(t1.voxelToWorld(2, a)) > std::abs(t1.voxelToWorld(2, axis))) axis = a;
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const int n1 = t1.dims[a1], n2 = t1.dims[a2], nc = t1.dims[axis];
  auto worldZ = [&](const std::array<int, 3>& ijk) {
    return t1.voxelToWorld(2, 0) * ijk[0] + t1.voxelToWorld(2, 1) * ijk[1] + t1.voxelToWorld(2, 2) * ijk[2] +
           t1.voxelToWorld(2, 3);
  };
  std::vector<double> floorZ(static_cast<size_t>(n1) * n2, INFINITY);
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j)
      for (int c = 0; c < nc; ++c) {
        std::array<int, 3> ijk{};
        ijk[a1] = i, ijk[a2] = j, ijk[axis] = c;
        if (roof.at(ijk[0], ijk[1], ijk[2]))
          floorZ[static_cast<size_t>(i) * n2 + j] =
              std::min(floorZ[static_cast<size_t>(i) * n2 + j], worldZ(ijk));
      }
  // Lowest over the window, separably (rows then columns).
  const double spacing1 = t1.voxelToWorld.block<3, 1>(0, a1).norm(),
               spacing2 = t1.voxelToWorld.block<3, 1>(0, a2).norm();
  const int r1 = static_cast<int>(std::ceil(kReachMm / spacing1)),
            r2 = static_cast<int>(std::ceil(kReachMm / spacing2));
  std::vector<double> tmp(floorZ.size(), INFINITY);
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j)
      for (int d = std::max(0, i - r1); d <= std::min(n1 - 1, i + r1); ++d)
        tmp[static_cast<size_t>(i) * n2 + j] =
            std::min(tmp[static_cast<size_t>(i) * n2 + j], floorZ[static_cast<size_t>(d) * n2 + j]);
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j) {
      double z = INFINITY;
      for (int d = std::max(0, j - r2); d <= std::min(n2 - 1, j + r2); ++d)
        z = std::min(z, tmp[static_cast<size_t>(i) * n2 + d]);
      floorZ[static_cast<size_t>(i) * n2 + j] = z;
    }
  int64_t added = 0;
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j) {
      const double floor = floorZ[static_cast<size_t>(i) * n2 + j];
      if (!std::isfinite(floor)) continue;
      for (int c = 0; c < nc; ++c) {
        std::array<int, 3> ijk{};
        ijk[a1] = i, ijk[a2] = j, ijk[axis] = c;
        const size_t s = t1.index(ijk[0], ijk[1], ijk[2]);
        if (t1.data[s] > 0 && !seeds.data[s] && worldZ(ijk) < floor - kMarginMm) {
          seeds.data[s] = infra;
          ++added;
        }
      }
    }
  return added;
}

}  // namespace

Result<InfratentorialSeeds> seedInfratentorialFromImage(const ScalarVolume& t1, const MaskVolume& domain,
                                                        const MaskVolume& roof, LabelVolume& seeds,
                                                        int32_t infratentorialSeed) {
  using Fail = Result<InfratentorialSeeds>;
  // The brain's intensities, every 5th voxel: the mixture needs the histogram's shape, not each voxel.
  std::vector<float> samples;
  for (size_t s = 0; s < t1.size(); s += 5)
    if (t1.data[s] > 0) samples.push_back(t1.data[s]);
  auto mixture = fitTissueMixture(samples, 2);
  if (!mixture) return Fail::fail("infratentorial separation: tissue mixture: " + mixture.message());
  InfratentorialSeeds out;
  out.tissueThreshold = 0.5 * mixture->classes[0].mean;

  // Tissue well below the occipital and temporal labels of its vertical column (and of the columns around it,
  // so that a hole in the labels does not lower the cerebrum's floor) lies under the tentorium: seed it
  // first, so that the cerebellum's top competes from there and not only from below the whole cerebrum.
  out.columnSeedVoxels = seedBelowColumnFloors(t1, roof, seeds, infratentorialSeed);

  MaskVolume tissue = domain;
  for (size_t s = 0; s < tissue.size(); ++s)
    tissue.data[s] = domain.data[s] && t1.data[s] > out.tissueThreshold;
  const VoronoiPartition v = geodesicVoronoi(seeds, tissue);
  for (size_t s = 0; s < seeds.size(); ++s)
    if (!seeds.data[s] && v.label.data[s] == infratentorialSeed) {
      seeds.data[s] = infratentorialSeed;
      ++out.addedVoxels;
    }
  const double voxelMl = std::abs(t1.voxelToWorld.block<3, 3>(0, 0).determinant()) / 1000.0;
  out.report = Json::object();
  out.report.set("method", "image")
      .set("tissue_threshold", out.tissueThreshold)
      .set("below_column_floor_ml", out.columnSeedVoxels * voxelMl)
      .set("seed_ml", (out.columnSeedVoxels + out.addedVoxels) * voxelMl);
  return out;
}

}  // namespace bf
