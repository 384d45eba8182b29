// Slice-wise hole detection with orientation voting (see header).
#include "volume/slice_hole_fill.h"

#include <vector>

namespace bf {

MaskVolume sliceHoles(const MaskVolume& mask, int minVotes) {
  Volume<uint8_t> votes = mask.like<uint8_t>(0);
  const int n[3] = {mask.dims[0], mask.dims[1], mask.dims[2]};
  const size_t stride[3] = {1, static_cast<size_t>(n[0]), static_cast<size_t>(n[0]) * n[1]};
  std::vector<uint8_t> outside;
  std::vector<int> stack;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // in-slice axes
    const int na = n[a], nb = n[b];
    outside.assign(static_cast<size_t>(na) * nb, 0);
    for (int c = 0; c < n[axis]; ++c) {
      std::fill(outside.begin(), outside.end(), 0);
      auto voxel = [&](int ia, int ib) { return c * stride[axis] + ia * stride[a] + ib * stride[b]; };
      auto seed = [&](int ia, int ib) {
        int p = ia + na * ib;
        if (!outside[p] && !mask.data[voxel(ia, ib)]) {
          outside[p] = 1;
          stack.push_back(p);
        }
      };
      for (int ia = 0; ia < na; ++ia) { seed(ia, 0); seed(ia, nb - 1); }
      for (int ib = 0; ib < nb; ++ib) { seed(0, ib); seed(na - 1, ib); }
      while (!stack.empty()) {
        int p = stack.back();
        stack.pop_back();
        int ia = p % na, ib = p / na;
        if (ia > 0) seed(ia - 1, ib);
        if (ia + 1 < na) seed(ia + 1, ib);
        if (ib > 0) seed(ia, ib - 1);
        if (ib + 1 < nb) seed(ia, ib + 1);
      }
      for (int ib = 0; ib < nb; ++ib)
        for (int ia = 0; ia < na; ++ia) {
          size_t v = voxel(ia, ib);
          if (!mask.data[v] && !outside[ia + na * ib]) ++votes.data[v];
        }
    }
  }
  MaskVolume holes = mask.like<uint8_t>(0);
  for (size_t s = 0; s < holes.size(); ++s) holes.data[s] = votes.data[s] >= minVotes ? 1 : 0;
  return holes;
}

}  // namespace bf
