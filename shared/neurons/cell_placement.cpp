// Somata uniform by volume, and template cells mapped through the macro elements' (u, v, w) grids
// (neurons/cell_placement.h).  Volumes by 4 x 4 x 4 Gauss-Legendre points of det dx/dp over the part of each
// element in the layer (as tricubicVolume); inside an element a soma is drawn by rejection (uniform p in the
// layer's box, kept with probability det J(p) / bound, the bound 1.25 x the largest det J on a 5 x 5 x 5
// grid: volume-uniform as long as det J stays under it, which a valid tricubic element's smooth Jacobian
// does).  Random numbers: std::mt19937_64 (its sequence is fixed by the standard) seeded per element by
// SplitMix64, doubles from its top 53 bits: no std::*_distribution, whose output is implementation-defined.
#include "neurons/cell_placement.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/parallel.h"

namespace bf {
namespace {

uint64_t splitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The part [c0, c1] of an element's c (local w) inside the layer [w0, w1] of its ME; false when empty.
bool layerRange(const HexElement& e, double w0, double w1, double& c0, double& c1) {
  const double span = e.w[1] - e.w[0];
  c0 = std::clamp((w0 - e.w[0]) / span, 0.0, 1.0);
  c1 = std::clamp((w1 - e.w[0]) / span, 0.0, 1.0);
  return c1 > c0;
}

double subVolume(const ElementNodes& nodes, double c0, double c1) {
  static const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                              0.8611363115940526};
  static const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  double v = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d p(0.5 * (1 + x[i]), 0.5 * (1 + x[j]), c0 + (c1 - c0) * 0.5 * (1 + x[k]));
        v += w[i] * w[j] * w[k] / 8 * sampleTricubic(nodes, p).jacobian.determinant();
      }
  return v * (c1 - c0);
}

}  // namespace

CellFrame templateFrame(const SwcCell& cell) {
  CellFrame f;
  if (cell.points.empty()) return f;
  f.soma = cell.points[0].position;
  Eigen::Vector3d apical = Eigen::Vector3d::Zero(), all = Eigen::Vector3d::Zero();
  size_t na = 0, n = 0;
  for (size_t i = 1; i < cell.points.size(); ++i) {
    const Eigen::Vector3d d = cell.points[i].position - f.soma;
    all += d;
    ++n;
    if (cell.points[i].type == kSwcApical) {
      apical += d;
      ++na;
    }
  }
  Eigen::Vector3d a(0, 0, 1);
  if (na && apical.norm() > 0) {
    a = apical.normalized();
  } else if (n) {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 1; i < cell.points.size(); ++i) {
      const Eigen::Vector3d d = cell.points[i].position - f.soma;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    a = es.eigenvectors().col(2);
    if (a.dot(all) < 0) a = -a;
    if (!a.allFinite() || a.norm() == 0) a = Eigen::Vector3d(0, 0, 1);
  }
  // e1: the coordinate axis least aligned with a, made orthogonal to it.
  Eigen::Index k = 0;
  a.cwiseAbs().minCoeff(&k);
  Eigen::Vector3d e1 = Eigen::Vector3d::Unit(k);
  e1 = (e1 - e1.dot(a) * a).normalized();
  f.axes.col(0) = e1;
  f.axes.col(1) = a.cross(e1);
  f.axes.col(2) = a;
  return f;
}

Result<std::vector<Location>> sampleSomata(const HexModel& model, const PlacementOptions& o, size_t maxCells,
                                           double* volume) {
  using R = Result<std::vector<Location>>;
  if (!(o.w0 >= 0 && o.w1 <= 1 && o.w0 < o.w1)) return R::fail("layer: expected 0 <= w0 < w1 <= 1");
  const size_t E = model.elements.size();
  std::vector<double> vol(E, 0);
  parallelFor(E, [&](size_t e) {
    double c0, c1;
    if (layerRange(model.elements[e], o.w0, o.w1, c0, c1))
      vol[e] = subVolume(elementNodes(model, model.elements[e]), c0, c1);
  });
  std::vector<size_t> count(E, 0);
  double total = 0, sum = 0;
  for (double v : vol) total += v;
  if (volume) *volume = total;
  size_t cells = 0;
  double before = 0;
  for (size_t e = 0; e < E; ++e) {
    if (vol[e] <= 0) continue;
    if (o.perElement > 0) {
      count[e] = static_cast<size_t>(o.perElement);
    } else {
      sum += vol[e];
      const double after = std::floor(o.density * sum + 0.5);
      count[e] = static_cast<size_t>(after - before);
      before = after;
    }
    cells += count[e];
    if (cells > maxCells)
      return R::fail("the population would exceed " + std::to_string(maxCells) + " cells (" +
                     std::to_string(o.perElement > 0 ? o.perElement * E : o.density * total) + " asked)");
  }
  std::vector<size_t> first(E + 1, 0);
  for (size_t e = 0; e < E; ++e) first[e + 1] = first[e] + count[e];
  std::vector<Location> somata(first[E]);
  parallelForDynamic(E, [&](size_t e) {
    if (!count[e]) return;
    const HexElement& el = model.elements[e];
    const ElementNodes nodes = elementNodes(model, el);
    double c0, c1;
    layerRange(el, o.w0, o.w1, c0, c1);
    double bound = 0;
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; j <= 4; ++j)
        for (int k = 0; k <= 4; ++k)
          bound = std::max(bound,
                           sampleTricubic(nodes, Eigen::Vector3d(i / 4.0, j / 4.0, c0 + (c1 - c0) * k / 4.0))
                               .jacobian.determinant());
    bound *= 1.25;
    std::mt19937_64 rng(splitMix64(o.seed ^ splitMix64(static_cast<uint64_t>(el.id))));
    for (size_t n = 0; n < count[e]; ++n) {
      Eigen::Vector3d p;
      for (int attempt = 0;; ++attempt) {
        p = Eigen::Vector3d(uniform01(rng), uniform01(rng), c0 + (c1 - c0) * uniform01(rng));
        const double u = uniform01(rng);
        if (attempt >= 10000 || u * bound <= sampleTricubic(nodes, p).jacobian.determinant()) break;
      }
      somata[first[e] + n] = Location{el.id, p};
    }
  });
  return somata;
}

CellPlacer::CellPlacer(const HexModel& model, const SwcCell& templateCell)
    : model_(model), template_(templateCell), frame_(templateFrame(templateCell)) {
  const size_t M = model.macroElements.size();
  cutsU_.resize(M);
  cutsV_.resize(M);
  cutsW_.resize(M);
  for (size_t m = 0; m < M; ++m) {
    const ModelMacroElement& me = model.macroElements[m];
    const int nu = me.elements[0], nv = me.elements[1], nw = me.elements[2];
    auto at = [&](int i, int j, int k) -> const HexElement& {
      return model.elements[me.firstElement - 1 + i + nu * (j + nv * k)];
    };
    for (int i = 0; i < nu; ++i) cutsU_[m].push_back(at(i, 0, 0).u[0]);
    cutsU_[m].push_back(at(nu - 1, 0, 0).u[1]);
    for (int j = 0; j < nv; ++j) cutsV_[m].push_back(at(0, j, 0).v[0]);
    cutsV_[m].push_back(at(0, nv - 1, 0).v[1]);
    for (int k = 0; k < nw; ++k) cutsW_[m].push_back(at(0, 0, k).w[0]);
    cutsW_[m].push_back(at(0, 0, nw - 1).w[1]);
  }
}

Eigen::Vector3d CellPlacer::mapMe(int macroElement, Eigen::Vector3d P, bool& clamped) const {
  const ModelMacroElement& me = model_.macroElements[macroElement - 1];
  const std::vector<double>* cuts[3] = {&cutsU_[macroElement - 1], &cutsV_[macroElement - 1],
                                        &cutsW_[macroElement - 1]};
  int index[3];
  for (int c = 0; c < 3; ++c) {
    const std::vector<double>& t = *cuts[c];
    const double inside = std::clamp(P[c], t.front(), t.back());
    if (inside != P[c]) {
      clamped = true;
      P[c] = inside;
    }
    // The element whose range holds P[c] (the last one for P[c] at the far end).
    const auto it = std::upper_bound(t.begin() + 1, t.end() - 1, P[c]);
    index[c] = static_cast<int>(it - t.begin()) - 1;
  }
  const HexElement& e =
      model_
          .elements[me.firstElement - 1 + index[0] + me.elements[0] * (index[1] + me.elements[1] * index[2])];
  const Eigen::Vector3d p((P[0] - e.u[0]) / (e.u[1] - e.u[0]), (P[1] - e.v[0]) / (e.v[1] - e.v[0]),
                          (P[2] - e.w[0]) / (e.w[1] - e.w[0]));
  return mapTricubic(elementNodes(model_, e), p);
}

SwcCell CellPlacer::place(const Location& soma, double azimuth, size_t* clampedPoints) const {
  SwcCell out = template_;
  const HexElement& e = model_.elements[soma.element - 1];
  const TricubicSample s = sampleTricubic(elementNodes(model_, e), soma.local);
  const Eigen::Vector3d t3 = s.jacobian.col(2).normalized();
  Eigen::Vector3d t1 = (s.jacobian.col(0) - s.jacobian.col(0).dot(t3) * t3).normalized();
  Eigen::Vector3d t2 = t3.cross(t1);
  const double c = std::cos(azimuth), sn = std::sin(azimuth);
  const Eigen::Vector3d r1 = c * t1 + sn * t2, r2 = -sn * t1 + c * t2;
  Eigen::Matrix3d world;  // cell frame (mm) -> world offset
  world.col(0) = r1;
  world.col(1) = r2;
  world.col(2) = t3;
  // World offset -> ME parameter offset: the element's inverse Jacobian, scaled by its ranges in the ME.
  const Eigen::Vector3d widths(e.u[1] - e.u[0], e.v[1] - e.v[0], e.w[1] - e.w[0]);
  const Eigen::Matrix3d toMe =
      widths.asDiagonal() * s.jacobian.inverse() * world * frame_.axes.transpose() * 1e-3;
  const Eigen::Vector3d somaMe(e.u[0] + soma.local.x() * widths.x(), e.v[0] + soma.local.y() * widths.y(),
                               e.w[0] + soma.local.z() * widths.z());
  size_t clamped = 0;
  for (size_t i = 0; i < out.points.size(); ++i) {
    SwcPoint& p = out.points[i];
    p.radius *= 1e-3;
    bool outside = false;
    p.position =
        i == 0 ? s.x
               : mapMe(e.macroElement, somaMe + toMe * (template_.points[i].position - frame_.soma), outside);
    clamped += outside;
  }
  if (clampedPoints) *clampedPoints = clamped;
  return out;
}

}  // namespace bf
