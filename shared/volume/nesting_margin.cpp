// Margin between nested solids by simple-point removal (see nesting_margin.h).
#include "volume/nesting_margin.h"

#include <vector>

#include "volume/digital_topology.h"

namespace bf {
namespace {

bool outerAt(const MaskVolume& outer, int i, int j, int k) { return outer.inside(i, j, k) && outer.at(i, j, k); }

// The voxel is in `outer` and so are its six face neighbours.
bool deepInside(const MaskVolume& outer, int i, int j, int k) {
  return outerAt(outer, i, j, k) && outerAt(outer, i - 1, j, k) && outerAt(outer, i + 1, j, k) &&
         outerAt(outer, i, j - 1, k) && outerAt(outer, i, j + 1, k) && outerAt(outer, i, j, k - 1) &&
         outerAt(outer, i, j, k + 1);
}

Status sameGrid(const MaskVolume& inner, const MaskVolume& outer) {
  if (inner.dims != outer.dims)
    return Status::fail("nesting margin: the inner and the outer solid lie on different grids");
  return Status::ok();
}

}  // namespace

MaskVolume nestingMarginInterior(const MaskVolume& outer) {
  MaskVolume interior = outer.like<uint8_t>(0);
  for (int k = 0; k < outer.dims[2]; ++k)
    for (int j = 0; j < outer.dims[1]; ++j)
      for (int i = 0; i < outer.dims[0]; ++i) interior.at(i, j, k) = deepInside(outer, i, j, k) ? 1 : 0;
  return interior;
}

Result<int64_t> countNestingMarginViolations(const MaskVolume& inner, const MaskVolume& outer) {
  if (auto s = sameGrid(inner, outer); !s) return Result<int64_t>::failFrom(s);
  int64_t n = 0;
  for (int k = 0; k < inner.dims[2]; ++k)
    for (int j = 0; j < inner.dims[1]; ++j)
      for (int i = 0; i < inner.dims[0]; ++i)
        if (inner.at(i, j, k) && !deepInside(outer, i, j, k)) ++n;
  return n;
}

Result<NestingMarginStats> carveNestingMargin(MaskVolume& inner, const MaskVolume& outer) {
  if (auto s = sameGrid(inner, outer); !s) return Result<NestingMarginStats>::failFrom(s);
  const auto& d = inner.dims;
  std::vector<size_t> pending;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        if (inner.at(i, j, k) && !deepInside(outer, i, j, k)) pending.push_back(inner.index(i, j, k));
  NestingMarginStats stats;
  stats.touching = static_cast<int64_t>(pending.size());
  // Sequential removal: each voxel is tested against the solid as the earlier
  // removals left it, so every step is a simple-point deletion.  A voxel that
  // is not simple now may become so once a neighbour goes: repeat.
  const size_t sy = static_cast<size_t>(d[0]), sz = sy * d[1];
  while (!pending.empty()) {
    ++stats.passes;
    std::vector<size_t> kept;
    for (size_t s : pending) {
      const int i = static_cast<int>(s % sy), j = static_cast<int>((s / sy) % d[1]), k = static_cast<int>(s / sz);
      const bool border = i < 1 || j < 1 || k < 1 || i > d[0] - 2 || j > d[1] - 2 || k > d[2] - 2;
      if (!border && isSimplePoint(neighbourhoodOf(inner, i, j, k))) {
        inner.data[s] = 0;
        ++stats.removed;
      } else {
        kept.push_back(s);
      }
    }
    if (kept.size() == pending.size()) break;
    pending.swap(kept);
  }
  stats.left = static_cast<int64_t>(pending.size());
  return stats;
}

}  // namespace bf
