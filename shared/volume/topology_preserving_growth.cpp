// Simple-point region growing with a bucket priority queue (see header).
#include "volume/topology_preserving_growth.h"

#include <algorithm>

#include "volume/digital_topology.h"

namespace bf {
namespace {

enum : uint8_t { kNone = 0, kIdle = 1, kQueued = 2, kInside = 3 };

}  // namespace

Result<GrowthStats> growPreservingTopology(MaskVolume& object, const MaskVolume& candidates,
                                           const std::vector<uint16_t>& priority, const Progress& progress) {
  if (object.dims != candidates.dims || priority.size() != object.size())
    return Result<GrowthStats>::fail("growth: object, candidates and priority differ in size");
  const int nx = object.dims[0], ny = object.dims[1], nz = object.dims[2];
  const long sx = 1, sy = nx, sz = static_cast<long>(nx) * ny;
  long offsets[27];
  for (int dz = -1, b = 0; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx, ++b) offsets[b] = dx * sx + dy * sy + dz * sz;

  GrowthStats stats;
  std::vector<uint8_t> state(object.size(), kNone);
  for (int k = 1; k + 1 < nz; ++k)
    for (int j = 1; j + 1 < ny; ++j)
      for (int i = 1; i + 1 < nx; ++i) {
        size_t s = object.index(i, j, k);
        if (candidates.data[s]) state[s] = kIdle;
      }
  for (size_t s = 0; s < object.size(); ++s)
    if (object.data[s]) {
      state[s] = kInside;
      ++stats.seedVoxels;
    }
  for (uint8_t st : state) stats.candidates += st == kIdle ? 1 : 0;

  // Bucket queue over the priority values actually used.
  uint16_t maxPriority = 0;
  for (size_t s = 0; s < state.size(); ++s)
    if (state[s] == kIdle) maxPriority = std::max(maxPriority, priority[s]);
  std::vector<std::vector<uint32_t>> buckets(static_cast<size_t>(maxPriority) + 1);
  size_t current = 0;
  auto push = [&](size_t s) {
    state[s] = kQueued;
    buckets[priority[s]].push_back(static_cast<uint32_t>(s));
    current = std::min<size_t>(current, priority[s]);
  };
  for (size_t s = 0; s < state.size(); ++s) {
    if (state[s] != kInside) continue;
    int i = static_cast<int>(s % nx), j = static_cast<int>((s / nx) % ny), k = static_cast<int>(s / sz);
    if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) continue;
    for (long off : offsets) {
      size_t w = static_cast<size_t>(static_cast<long>(s) + off);
      if (state[w] == kIdle) push(w);
    }
  }

  const int64_t reportEvery = std::max<int64_t>(1, stats.candidates / 50);
  std::vector<size_t> heads(buckets.size(), 0);  // FIFO within a bucket: grow in breadth
  while (current < buckets.size()) {
    auto& bucket = buckets[current];
    if (heads[current] >= bucket.size()) {
      bucket.clear();
      heads[current] = 0;
      ++current;
      continue;
    }
    size_t s = bucket[heads[current]++];
    if (state[s] != kQueued) continue;
    Neighbourhood n = 0;
    for (int b = 0; b < 27; ++b)
      if (state[static_cast<size_t>(static_cast<long>(s) + offsets[b])] == kInside) n |= 1u << b;
    ++stats.simpleTests;
    if (!isSimplePoint(n)) {
      state[s] = kIdle;  // re-examined when a neighbour joins
      continue;
    }
    state[s] = kInside;
    object.data[s] = 1;
    if (++stats.added % reportEvery == 0)
      progress.report("topology-preserving growth", static_cast<double>(stats.added) / stats.candidates);
    for (long off : offsets) {
      size_t w = static_cast<size_t>(static_cast<long>(s) + off);
      if (state[w] == kIdle) push(w);
    }
  }
  stats.rejected = stats.candidates - stats.added;
  return stats;
}

}  // namespace bf
