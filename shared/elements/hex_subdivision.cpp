// Macro elements cut into tricubic hexahedral elements (header:
// elements/hex_subdivision.h).
#include "elements/hex_subdivision.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/parallel.h"
#include "elements/element_adjacency.h"
#include "elements/tricubic_map.h"

namespace bf {

std::vector<int> knotCuts(int spans, int split) {
  spans = std::max(spans, 1);
  split = std::max(split, 1);
  // Nearest count to spans / split of an allowed parity: an even count needs a cut at the middle knot.
  int n = std::max(1, static_cast<int>(std::lround(static_cast<double>(spans) / split)));
  if (spans % 2 == 1 && n % 2 == 0) n = (static_cast<double>(spans) / split > n) ? n + 1 : n - 1;
  n = std::clamp(n, 1, spans);
  std::vector<int> b(n + 1);
  for (int k = 0; 2 * k <= n; ++k) {
    b[k] = static_cast<int>(std::floor(static_cast<double>(k) * spans / n + 0.5));
    b[n - k] = spans - b[k];
  }
  if (n % 2 == 0) b[n / 2] = spans / 2;
  return b;
}

std::vector<double> layerBoundaries(const MacroElementPair& me, double u, double v, const SubdivisionOptions& o) {
  const int n = std::max(1, o.layers);
  std::vector<double> w(n + 1);
  for (int k = 0; k <= n; ++k) w[k] = static_cast<double>(k) / n;
  if (o.layering == Layering::Equidistant || n == 1) return w;
  const auto dw = evaluateSurfaceDerivatives(me.white, u, v), dp = evaluateSurfaceDerivatives(me.pial, u, v);
  const double aw = Eigen::Vector3d(dw.su.head<3>()).cross(Eigen::Vector3d(dw.sv.head<3>())).norm();
  const double ap = Eigen::Vector3d(dp.su.head<3>()).cross(Eigen::Vector3d(dp.sv.head<3>())).norm();
  // rho -> alpha as a_w -> a_p (the limit of Waehnert's formula); below that the formula loses its digits.
  if (!(std::abs(aw - ap) > 1e-6 * (aw + ap))) return w;
  for (int k = 1; k < n; ++k) {
    const double alpha = 1.0 - w[k];  // volume fraction counted from the pial
    const double rho = (std::sqrt((1 - alpha) * ap * ap + alpha * aw * aw) - ap) / (aw - ap);
    w[k] = 1.0 - rho;
  }
  return w;
}

namespace {

// Nodes on macro-element sides, welded across MEs by position.
class NodeWelder {
 public:
  explicit NodeWelder(std::vector<Eigen::Vector3d>& nodes) : nodes_(nodes) {}
  int add(const Eigen::Vector3d& p) {
    const long long cx = cell(p.x()), cy = cell(p.y()), cz = cell(p.z());
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (int id : it->second)
            if ((nodes_[id] - p).norm() <= kNodeWeldMm) return id;
        }
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(p);
    cells_[key(cx, cy, cz)].push_back(id);
    return id;
  }

 private:
  static constexpr double kCell = 1e-3;  // mm, > kNodeWeldMm so a match is in a neighbouring cell
  static long long cell(double x) { return static_cast<long long>(std::floor(x / kCell)); }
  static unsigned long long key(long long x, long long y, long long z) {
    return (static_cast<unsigned long long>(x) * 73856093ull) ^ (static_cast<unsigned long long>(y) * 19349663ull) ^
           (static_cast<unsigned long long>(z) * 83492791ull);
  }
  std::vector<Eigen::Vector3d>& nodes_;
  std::unordered_map<unsigned long long, std::vector<int>> cells_;
};

// One ME sampled on its node lattice (3 nu + 1) x (3 nv + 1) x (3 nw + 1).
struct MeLattice {
  std::array<int, 3> n{}, l{};             // element counts, lattice sizes
  std::vector<double> uCut, vCut;          // parameters of the element boundaries
  std::vector<Eigen::Vector3d> positions;  // lattice order a + l0 (b + l1 c)
};

MeLattice sampleMe(const MacroElementPair& me, const SubdivisionOptions& o) {
  MeLattice L;
  const auto cu = knotCuts(static_cast<int>(me.white.knotsU.size()) - 7, o.split);
  const auto cv = knotCuts(static_cast<int>(me.white.knotsV.size()) - 7, o.split);
  for (int b : cu) L.uCut.push_back(me.white.knotsU[3 + b]);
  for (int b : cv) L.vCut.push_back(me.white.knotsV[3 + b]);
  L.n = {static_cast<int>(cu.size()) - 1, static_cast<int>(cv.size()) - 1, std::max(1, o.layers)};
  for (int d = 0; d < 3; ++d) L.l[d] = 3 * L.n[d] + 1;
  auto param = [](const std::vector<double>& cut, int a) {
    const int e = std::min(a / 3, static_cast<int>(cut.size()) - 2), r = a - 3 * e;
    return cut[e] + (cut[e + 1] - cut[e]) * r / 3.0;
  };
  L.positions.resize(static_cast<size_t>(L.l[0]) * L.l[1] * L.l[2]);
  for (int b = 0; b < L.l[1]; ++b)
    for (int a = 0; a < L.l[0]; ++a) {
      const double u = param(L.uCut, a), v = param(L.vCut, b);
      const Eigen::Vector3d W = evaluateSurface(me.white, u, v).head<3>();
      const Eigen::Vector3d P = evaluateSurface(me.pial, u, v).head<3>();
      const auto wb = layerBoundaries(me, u, v, o);
      for (int c = 0; c < L.l[2]; ++c) {
        const double w = param(wb, c);
        L.positions[a + L.l[0] * (b + L.l[1] * static_cast<size_t>(c))] = (1 - w) * W + w * P;
      }
    }
  return L;
}

}  // namespace

Result<HexModel> subdivideMacroElements(const MacroElementSet& set, const SubdivisionOptions& options,
                                        const Progress& progress) {
  if (options.split < 1) return Result<HexModel>::fail("--split: expected an integer >= 1");
  if (options.layers < 1) return Result<HexModel>::fail("--layers: expected an integer >= 1");
  HexModel model;
  model.hemisphere = set.hemisphere;
  model.lobes = set.lobes;
  model.gyri = set.gyri;
  const size_t m = set.macroElements.size();
  std::vector<MeLattice> lattices(m);
  std::atomic<size_t> done{0};
  parallelForDynamic(m, [&](size_t i) {
    lattices[i] = sampleMe(set.macroElements[i], options);
    const size_t d = ++done;
    if (d % 64 == 0) progress.report("elements: sampling macro elements", 0.8 * d / m);
  });
  NodeWelder welder(model.nodes);
  for (size_t i = 0; i < m; ++i) {
    const auto& me = set.macroElements[i];
    MeLattice& L = lattices[i];
    ModelMacroElement out;
    out.id = me.id;
    out.gyrus = me.gyrus;
    out.lobe = me.lobe;
    out.name = me.name;
    out.neighbours = me.neighbours;
    out.elements = L.n;
    out.firstElement = static_cast<int>(model.elements.size()) + 1;
    std::vector<int> ids(L.positions.size());
    for (int c = 0; c < L.l[2]; ++c)
      for (int b = 0; b < L.l[1]; ++b)
        for (int a = 0; a < L.l[0]; ++a) {
          const size_t li = a + L.l[0] * (b + L.l[1] * static_cast<size_t>(c));
          const bool side = a == 0 || b == 0 || a == L.l[0] - 1 || b == L.l[1] - 1;
          if (side) {
            ids[li] = welder.add(L.positions[li]);
          } else {
            ids[li] = static_cast<int>(model.nodes.size());
            model.nodes.push_back(L.positions[li]);
          }
        }
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int e = 0; e < L.n[0]; ++e) {
          HexElement el;
          el.id = static_cast<int>(model.elements.size()) + 1;
          el.macroElement = me.id;
          el.gyrus = me.gyrus;
          el.lobe = me.lobe;
          el.index = {e, j, k};
          el.u = {L.uCut[e], L.uCut[e + 1]};
          el.v = {L.vCut[j], L.vCut[j + 1]};
          el.w = {static_cast<double>(k) / L.n[2], static_cast<double>(k + 1) / L.n[2]};
          for (int c = 0; c < 4; ++c)
            for (int b = 0; b < 4; ++b)
              for (int a = 0; a < 4; ++a)
                el.nodes[a + 4 * b + 16 * c] =
                    ids[(3 * e + a) + L.l[0] * ((3 * j + b) + L.l[1] * static_cast<size_t>(3 * k + c))];
          model.elements.push_back(el);
        }
    model.macroElements.push_back(out);
    L = MeLattice();  // free as we go
  }
  progress.report("elements: face adjacency", 0.9);
  auto adjacency = connectElements(model);
  if (!adjacency) return Result<HexModel>::failFrom(adjacency);
  return model;
}

}  // namespace bf
