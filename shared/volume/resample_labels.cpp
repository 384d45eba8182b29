// Nearest-neighbour label resampling in world coordinates (see header).
#include "volume/resample_labels.h"

#include <cmath>

namespace bf {

LabelVolume resampleLabelsNearest(const LabelVolume& labels, const Eigen::Matrix4d& gridToWorld,
                                  const std::array<int, 3>& gridDims, const Eigen::Vector3d& worldShift) {
  LabelVolume out(gridDims, gridToWorld, 0);
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift.block<3, 1>(0, 3) = worldShift;
  // grid voxel -> world -> (shifted) -> source voxel, as one affine.
  const Eigen::Matrix4d toSource = labels.voxelToWorld.inverse() * shift * gridToWorld;
  for (int k = 0; k < gridDims[2]; ++k)
    for (int j = 0; j < gridDims[1]; ++j) {
      Eigen::Vector4d p = toSource * Eigen::Vector4d(0, j, k, 1);
      const Eigen::Vector4d di = toSource.col(0);
      for (int i = 0; i < gridDims[0]; ++i, p += di) {
        int si = static_cast<int>(std::lround(p.x())), sj = static_cast<int>(std::lround(p.y())),
            sk = static_cast<int>(std::lround(p.z()));
        if (labels.inside(si, sj, sk)) out.at(i, j, k) = labels.at(si, sj, sk);
      }
    }
  return out;
}

}  // namespace bf
