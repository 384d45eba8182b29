// The folded anatomy phantom's atlas: the label table naming the gyri and
// the label volume whose borders are displaced a known arc from the fundi
// (the atlas only names the gyri; the sulcal boundaries follow the fundi).
//
// Atlas: a LabelVolume on a `voxelSize` grid; a voxel is labelled when its
// centre lies in the shell from `atlasInside` inside the white to
// `atlasOutside` outside the pial (measured along the white's normal) and
// outside the wedge.  Its label is the gyrus of its column's white foot, with
// every border moved `atlasShift` mm of white meridian arc past its fundus
// toward -z (inferior).  Label indices are 2 g (AAL's right-hemisphere
// labels are even), names Phantom_G<g>_R, codes AAL-like: group * 1000 +
// 10 g + 2 (group 2 frontal for the top third of the gyri, 6 parietal for
// the middle, 8 temporal for the bottom).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "anatomy_phantom_profile.h"
#include "anatomy_phantom_truth.h"
#include "volume/label_table.h"
#include "volume/volume.h"

namespace bf::test {

namespace phantom_detail {

// The gyri and the label table (tableText, table, gyri).
inline void nameGyri(AnatomyPhantom& ph) {
  const int G = ph.options.fundi + 1;
  for (int g = 1; g <= G; ++g) {
    PhantomGyrus gy;
    gy.id = g;
    gy.atlasIndex = 2 * g;
    const int third = (3 * (g - 1)) / G;  // 0 top, 1 middle, 2 bottom
    gy.group = third == 0 ? 2 : third == 1 ? 6 : 8;
    gy.atlasCode = gy.group * 1000 + 10 * g + 2;
    gy.name = "Phantom_G" + std::to_string(g) + "_R";
    ph.tableText += std::to_string(gy.atlasIndex) + " " + gy.name + " " + std::to_string(gy.atlasCode) + "\n";
    ph.table.labels[gy.atlasIndex] = AtlasLabel{gy.atlasIndex, gy.name, gy.atlasCode};
    ph.gyri.push_back(gy);
  }
}

// The label volume: each shell voxel labelled by its foot's arc against the shifted borders.
inline void fillAtlas(AnatomyPhantom& ph) {
  const PhantomOptions& options = ph.options;
  const int N = options.fundi;
  const double hOut = options.thickness + options.atlasOutside, hIn = options.atlasInside;
  const double v = options.voxelSize, extent = options.radius + options.amplitude + hOut + 2 * v;
  const Eigen::Vector3d lo = ((options.centre.array() - extent) / v).floor() * v;
  const int n = static_cast<int>(std::ceil(2 * extent / v)) + 2;
  Eigen::Matrix4d affine = Eigen::Matrix4d::Identity();
  affine.block<3, 3>(0, 0) *= v;
  affine.block<3, 1>(0, 3) = lo;
  ph.atlas = LabelVolume({n, n, n}, affine, 0);
  std::vector<double> borderArc(N);
  for (int j = 0; j < N; ++j) borderArc[j] = ph.arc(ph.fundusTheta(j)) + options.atlasShift;
  // Rays from the centre cross the shell within these radii (normals tilt
  // at most atan(max|r'| / min r) from the ray).
  const double tilt = std::atan(2.0 * N * options.amplitude / (options.radius - options.amplitude));
  const double below = hIn / std::cos(tilt) + 2 * v, above = hOut / std::cos(tilt) + 2 * v;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p = ph.atlas.worldOf(i, j, k), q = p - options.centre;
        const double rq = q.norm();
        const double rw = ph.r(std::atan2(std::hypot(q.x(), q.y()), q.z()));
        if (rq < rw - below || rq > rw + above || ph.inMedialWall(p)) continue;
        const PhantomFoot f = ph.footOf(p, -hIn, hOut);
        if (!f.found) continue;
        const double s = ph.arc(f.theta);
        int g = 1;
        for (int b = 0; b < N; ++b)
          if (s > borderArc[b]) ++g;
        ph.atlas.at(i, j, k) = 2 * g;
      }
}

}  // namespace phantom_detail

}  // namespace bf::test
