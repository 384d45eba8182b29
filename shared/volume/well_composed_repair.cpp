// Well-composedness repair by simple points (see well_composed_repair.h).
#include "volume/well_composed_repair.h"

#include <array>

#include "volume/digital_topology.h"

namespace bf {
namespace {

// Corner c of the 2x2x2 block at (i, j, k): offset (c & 1, c >> 1 & 1, c >> 2).
constexpr int kSquares[3][4] = {{0, 1, 2, 3}, {0, 1, 4, 5}, {0, 2, 4, 6}};  // xy, xz, yz; [0],[3] diagonal

inline bool checkerboard(const std::array<int, 8>& v, const int* s) {
  return v[s[0]] == v[s[3]] && v[s[1]] == v[s[2]] && v[s[0]] != v[s[1]];
}

inline bool antipodal(const std::array<int, 8>& v, int p) {
  const int q = 7 - p;
  if (v[p] != v[q]) return false;
  for (int c = 0; c < 8; ++c)
    if (c != p && c != q && v[c] == v[p]) return false;
  return true;
}

std::array<int, 8> block(const MaskVolume& m, int i, int j, int k) {
  std::array<int, 8> v;
  for (int c = 0; c < 8; ++c) {
    const int x = i + (c & 1), y = j + (c >> 1 & 1), z = k + (c >> 2);
    v[c] = m.inside(x, y, z) && m.at(x, y, z) ? 1 : 0;
  }
  return v;
}

}  // namespace

int64_t countCriticalConfigurations(const MaskVolume& mask) {
  int64_t n = 0;
  for (int k = -1; k < mask.dims[2]; ++k)
    for (int j = -1; j < mask.dims[1]; ++j)
      for (int i = -1; i < mask.dims[0]; ++i) {
        const auto v = block(mask, i, j, k);
        if (v[0] == v[1] && v[0] == v[2] && v[0] == v[3] && v[0] == v[4] && v[0] == v[5] && v[0] == v[6] &&
            v[0] == v[7])
          continue;
        for (const auto& s : kSquares) n += checkerboard(v, s);
        for (int p = 0; p < 4; ++p) n += antipodal(v, p);
      }
  return n;
}

Result<WellComposedStats> makeWellComposed(MaskVolume& mask, const WellComposedOptions& options) {
  for (const MaskVolume* c : {options.mayAdd, options.mustKeep})
    if (c && c->dims != mask.dims)
      return Result<WellComposedStats>::fail("well-composed repair: a constraint volume has another grid than the mask");
  WellComposedStats stats;
  const auto& d = mask.dims;
  // Voxels on the grid border stay as they are (incomplete neighbourhood),
  // as in the growth.
  auto flippable = [&](int x, int y, int z) {
    if (x < 1 || y < 1 || z < 1 || x > d[0] - 2 || y > d[1] - 2 || z > d[2] - 2) return false;
    const size_t s = mask.index(x, y, z);
    if (mask.data[s]) {
      if (options.mustKeep && options.mustKeep->data[s]) return false;
    } else if (options.mayAdd && !options.mayAdd->data[s]) {
      return false;
    }
    return isSimplePoint(neighbourhoodOf(mask, x, y, z));
  };
  // Flips the first flippable corner of `corners`; true if one flipped.
  auto flipOne = [&](int i, int j, int k, const int* corners, int count) {
    for (int t = 0; t < count; ++t) {
      const int c = corners[t];
      const int x = i + (c & 1), y = j + (c >> 1 & 1), z = k + (c >> 2);
      if (!flippable(x, y, z)) continue;
      uint8_t& voxel = mask.at(x, y, z);
      voxel = voxel ? 0 : 1;
      ++(voxel ? stats.added : stats.removed);
      return true;
    }
    return false;
  };
  // Passes that only add until nothing changes; then one that may also
  // remove, and again.  Stops when a removing pass changes nothing.
  bool removing = false;
  for (stats.passes = 1; stats.passes <= options.maxPasses; ++stats.passes) {
    bool changed = false;
    for (int k = -1; k < d[2]; ++k)
      for (int j = -1; j < d[1]; ++j)
        for (int i = -1; i < d[0]; ++i) {
          auto v = block(mask, i, j, k);
          if (v[0] == v[1] && v[0] == v[2] && v[0] == v[3] && v[0] == v[4] && v[0] == v[5] && v[0] == v[6] &&
              v[0] == v[7])
            continue;
          // Background corners: the repair fills (a solid that only grows
          // cannot cycle); in a removing pass, then the solid's corners.
          auto resolve = [&](const int* corners, int count) {
            int order[8], n = 0;
            for (int t = 0; t < count; ++t)
              if (!v[corners[t]]) order[n++] = corners[t];
            if (removing)
              for (int t = 0; t < count; ++t)
                if (v[corners[t]]) order[n++] = corners[t];
            if (!flipOne(i, j, k, order, n)) return;
            changed = true;
            v = block(mask, i, j, k);
          };
          for (const auto& s : kSquares)
            if (checkerboard(v, s)) resolve(s, 4);
          static constexpr int kAll[8] = {0, 1, 2, 3, 4, 5, 6, 7};
          for (int p = 0; p < 4; ++p)
            if (antipodal(v, p)) resolve(kAll, 8);
        }
    if (!changed && removing) break;
    removing = !changed;
  }
  stats.remaining = countCriticalConfigurations(mask);
  return stats;
}

}  // namespace bf
