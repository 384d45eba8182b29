// Simple points and topological invariants of binary volumes (see header).
#include "volume/digital_topology.h"

#include <array>
#include <vector>

namespace bf {
namespace {

constexpr int kCentre = 13;

struct Tables {
  std::array<uint32_t, 27> adj26{};  // 26-neighbours of each cube position inside the cube
  std::array<uint32_t, 27> adj6{};   // 6-neighbours of each cube position inside the cube
  uint32_t n6 = 0;                   // face neighbours of the centre
  uint32_t n18 = 0;                  // 18-neighbourhood of the centre, centre excluded
  uint32_t n26 = 0;                  // 26-neighbourhood, centre excluded
  Tables() {
    auto pos = [](int x, int y, int z) { return (z + 1) * 9 + (y + 1) * 3 + (x + 1); };
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          int p = pos(x, y, z);
          int manhattan = std::abs(x) + std::abs(y) + std::abs(z);
          if (p != kCentre) n26 |= 1u << p;
          if (manhattan == 1) n6 |= 1u << p;
          if (manhattan >= 1 && manhattan <= 2) n18 |= 1u << p;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                int qx = x + dx, qy = y + dy, qz = z + dz;
                if ((dx | dy | dz) == 0) continue;
                if (qx < -1 || qx > 1 || qy < -1 || qy > 1 || qz < -1 || qz > 1) continue;
                int q = pos(qx, qy, qz);
                adj26[p] |= 1u << q;
                if (std::abs(dx) + std::abs(dy) + std::abs(dz) == 1) adj6[p] |= 1u << q;
              }
        }
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

// Grow the component of `set` containing `seed` under `adj`.
inline uint32_t flood(uint32_t seed, uint32_t set, const std::array<uint32_t, 27>& adj) {
  uint32_t comp = seed, frontier = seed;
  while (frontier) {
    uint32_t next = 0;
    for (uint32_t f = frontier; f; f &= f - 1) next |= adj[__builtin_ctz(f)];
    next &= set & ~comp;
    comp |= next;
    frontier = next;
  }
  return comp;
}

}  // namespace

bool isSimplePoint(Neighbourhood n) {
  const Tables& t = tables();
  // Object: exactly one 26-component among the 26 neighbours.
  uint32_t object = n & t.n26;
  if (!object) return false;
  uint32_t comp = flood(object & (~object + 1), object, t.adj26);
  if (comp != object) return false;
  // Background: exactly one 6-component in N18 that touches a face neighbour;
  // 6-paths are restricted to N18 (corners never join 6-paths around the centre).
  uint32_t background = ~n & t.n18;
  uint32_t faces = background & t.n6;
  if (!faces) return false;
  uint32_t bcomp = flood(faces & (~faces + 1), background, t.adj6);
  return (faces & ~bcomp) == 0;
}

Neighbourhood neighbourhoodOf(const MaskVolume& mask, int i, int j, int k) {
  Neighbourhood n = 0;
  int bit = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx, ++bit) {
        int x = i + dx, y = j + dy, z = k + dz;
        if (mask.inside(x, y, z) && mask.at(x, y, z)) n |= 1u << bit;
      }
  return n;
}

namespace {

// The mask copied into a grid padded by two voxels: layer 0 is marked
// blocked so that floods never step out of range, layer 1 is background
// that connects the whole outside.  Neighbour offsets then need no bounds checks.
struct PaddedGrid {
  int nx, ny, nz;
  long sy, sz;
  std::vector<uint8_t> cells;  // 0 background, 1 object, 2 blocked (outer layer)
  explicit PaddedGrid(const MaskVolume& mask)
      : nx(mask.dims[0] + 4), ny(mask.dims[1] + 4), nz(mask.dims[2] + 4), sy(nx), sz(static_cast<long>(nx) * ny),
        cells(static_cast<size_t>(nx) * ny * nz, 0) {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) cells[index(i, j, k)] = 2;
    for (int k = 0; k < mask.dims[2]; ++k)
      for (int j = 0; j < mask.dims[1]; ++j) {
        const uint8_t* row = &mask.data[mask.index(0, j, k)];
        uint8_t* out = &cells[index(2, j + 2, k + 2)];
        for (int i = 0; i < mask.dims[0]; ++i) out[i] = row[i] ? 1 : 0;
      }
  }
  size_t index(int i, int j, int k) const { return static_cast<size_t>(i) + sy * j + sz * k; }
};

// Flood-fill count of the components of cells equal to `value` under the given
// neighbour offsets; `label` (optional, padded layout) receives 1..n.
int countComponents(const PaddedGrid& g, uint8_t value, const std::vector<long>& offsets, std::vector<int32_t>* label) {
  std::vector<uint8_t> seen(g.cells.size(), 0);
  std::vector<size_t> stack;
  int count = 0;
  for (size_t s = 0; s < g.cells.size(); ++s) {
    if (g.cells[s] != value || seen[s]) continue;
    ++count;
    seen[s] = 1;
    stack.push_back(s);
    while (!stack.empty()) {
      size_t v = stack.back();
      stack.pop_back();
      if (label) (*label)[v] = count;
      for (long off : offsets) {
        size_t w = static_cast<size_t>(static_cast<long>(v) + off);
        if (g.cells[w] == value && !seen[w]) {
          seen[w] = 1;
          stack.push_back(w);
        }
      }
    }
  }
  return count;
}

std::vector<long> offsets26(const PaddedGrid& g) {
  std::vector<long> o;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx | dy | dz) o.push_back(dx + g.sy * dy + g.sz * dz);
  return o;
}

std::vector<long> offsets6(const PaddedGrid& g) { return {1, -1, g.sy, -g.sy, g.sz, -g.sz}; }

// Euler characteristic of the union of closed unit cubes: V - E + F - C,
// counting each lattice vertex, edge and face once if any incident voxel is set.
// Lattice point p (padded index of voxel (i, j, k)) is the corner shared by the
// voxels p - {0,1}^3 offsets, so each neighbourhood below is a 2x2x2 block.
int64_t eulerCharacteristic(const PaddedGrid& g) {
  auto on = [&](size_t s) -> bool { return g.cells[s] == 1; };
  int64_t v = 0, e = 0, f = 0, c = 0;
  const long sy = g.sy, sz = g.sz;
  for (int k = 1; k < g.nz; ++k)
    for (int j = 1; j < g.ny; ++j)
      for (int i = 1; i < g.nx; ++i) {
        size_t p = g.index(i, j, k);
        bool b111 = on(p), b011 = on(p - 1), b101 = on(p - sy), b001 = on(p - 1 - sy), b110 = on(p - sz),
             b010 = on(p - 1 - sz), b100 = on(p - sy - sz), b000 = on(p - 1 - sy - sz);
        if (b000 | b100 | b010 | b110 | b001 | b101 | b011 | b111) ++v;
        if (b100 | b110 | b101 | b111) ++e;  // edge along +x
        if (b010 | b110 | b011 | b111) ++e;  // edge along +y
        if (b001 | b101 | b011 | b111) ++e;  // edge along +z
        if (b110 | b111) ++f;                // face normal to z
        if (b101 | b111) ++f;                // face normal to y
        if (b011 | b111) ++f;                // face normal to x
        if (b111) ++c;
      }
  return v - e + f - c;
}

}  // namespace

int labelComponents26(const MaskVolume& mask, Volume<int32_t>& labels) {
  PaddedGrid g(mask);
  std::vector<int32_t> padded(g.cells.size(), 0);
  int n = countComponents(g, 1, offsets26(g), &padded);
  labels = mask.like<int32_t>(0);
  for (int k = 0; k < mask.dims[2]; ++k)
    for (int j = 0; j < mask.dims[1]; ++j)
      for (int i = 0; i < mask.dims[0]; ++i) labels.at(i, j, k) = padded[g.index(i + 2, j + 2, k + 2)];
  return n;
}

VolumeTopology topologyOf(const MaskVolume& mask) {
  VolumeTopology t;
  for (uint8_t b : mask.data) t.voxels += b ? 1 : 0;
  PaddedGrid g(mask);
  t.components = countComponents(g, 1, offsets26(g), nullptr);
  t.cavities = countComponents(g, 0, offsets6(g), nullptr) - 1;  // all but the outside
  t.euler = eulerCharacteristic(g);
  t.tunnels = t.components + t.cavities - t.euler;
  return t;
}

}  // namespace bf
