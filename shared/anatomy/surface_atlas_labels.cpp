// Nearest atlas label of surface points; see surface_atlas_labels.h.
#include "anatomy/surface_atlas_labels.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"

namespace bf {

std::vector<int> nearestAtlasLabels(const std::vector<Eigen::Vector3d>& points, const LabelVolume& atlas,
                                    const Eigen::Vector3d& worldShift, const std::vector<uint8_t>& accepted,
                                    double maxDistanceMm) {
  std::vector<int> out(points.size(), 0);
  if (atlas.size() == 0 || points.empty()) return out;
  const Eigen::Matrix4d toVoxel = atlas.voxelToWorld.inverse();
  const Eigen::Matrix3d linear = atlas.voxelToWorld.block<3, 3>(0, 0);
  // Voxel offsets around the voxel nearest to the point, by distance of their centres (mm) from that voxel's
  // centre; a point is at most half a voxel diagonal from it, which bounds how far the scan must go.
  const Eigen::Vector3d spacing = atlas.spacing();
  const double halfDiagonal = 0.5 * spacing.norm();
  int reach[3];
  for (int a = 0; a < 3; ++a) reach[a] = static_cast<int>(std::ceil((maxDistanceMm + halfDiagonal) / spacing[a]));
  struct Offset {
    int di, dj, dk;
    double mm;
  };
  std::vector<Offset> offsets;
  for (int k = -reach[2]; k <= reach[2]; ++k)
    for (int j = -reach[1]; j <= reach[1]; ++j)
      for (int i = -reach[0]; i <= reach[0]; ++i) {
        const double mm = (linear * Eigen::Vector3d(i, j, k)).norm();
        if (mm <= maxDistanceMm + 2 * halfDiagonal) offsets.push_back({i, j, k, mm});
      }
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) { return a.mm < b.mm; });
  auto acceptedLabel = [&](int label) {
    if (label == 0) return false;
    if (accepted.empty()) return true;
    return label > 0 && label < static_cast<int>(accepted.size()) && accepted[label] != 0;
  };

  auto range = [&](size_t begin, size_t end) {
    for (size_t p = begin; p < end; ++p) {
      const Eigen::Vector3d w = points[p] + worldShift;
      const Eigen::Vector3d c = (toVoxel * Eigen::Vector4d(w.x(), w.y(), w.z(), 1.0)).head<3>();
      const int ci = static_cast<int>(std::lround(c.x())), cj = static_cast<int>(std::lround(c.y())),
                ck = static_cast<int>(std::lround(c.z()));
      double best = maxDistanceMm;
      int bestLabel = 0;
      for (const Offset& o : offsets) {
        // Any later voxel is at least o.mm - halfDiagonal from the point.
        if (o.mm - halfDiagonal > best) break;
        const int i = ci + o.di, j = cj + o.dj, k = ck + o.dk;
        if (!atlas.inside(i, j, k)) continue;
        const int label = atlas.at(i, j, k);
        if (!acceptedLabel(label)) continue;
        const double d = (atlas.worldOf(i, j, k) - w).norm();
        if (d <= best && (bestLabel == 0 || d < best)) {
          best = d;
          bestLabel = label;
        }
      }
      out[p] = bestLabel;
    }
  };
  const size_t half = points.size() / 2;
  parallelInvoke({[&] { range(0, half); }, [&] { range(half, points.size()); }});
  return out;
}

std::vector<int> atlasLabelsAt(const std::vector<Eigen::Vector3d>& points, const LabelVolume& atlas,
                               const Eigen::Vector3d& worldShift) {
  std::vector<int> out(points.size(), 0);
  if (atlas.size() == 0) return out;
  const Eigen::Matrix4d toVoxel = atlas.voxelToWorld.inverse();
  for (size_t p = 0; p < points.size(); ++p) {
    const Eigen::Vector3d w = points[p] + worldShift;
    const Eigen::Vector3d c = (toVoxel * Eigen::Vector4d(w.x(), w.y(), w.z(), 1.0)).head<3>();
    const long i = std::lround(c.x()), j = std::lround(c.y()), k = std::lround(c.z());
    if (atlas.inside(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)))
      out[p] = atlas.at(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k));
  }
  return out;
}

}  // namespace bf
