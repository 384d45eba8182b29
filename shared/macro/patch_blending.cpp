// Cubic Hermite blending of a quadrilateral patch layout in the shared
// B-spline basis (thesis "Finite Element Decomposition of the Human
// Neocortex", Chapter IV-E; the blend of Filkins et al.).
//
// Why in the patches' basis: the thesis blends two patches with a strip
// B(s,t) = H1 C1 + H2 C2 + H3 T1 + H4 T2 whose Hermite data are the common
// boundary curve C and the two cross tangents T.  A bicubic B-spline patch
// carries exactly those data in its first two coefficient rows along a side:
// the boundary curve is sum_k row0[k] N_k(tau) and the inward cross
// derivative (3/h) sum_k (row1[k] - row0[k]) N_k(tau), h the first knot
// interval across the side.  Neighbours share the knots along the side
// (mirrored), so making row0 common and the cross derivative coefficients
// opposite makes the patches meet with opposite cross derivatives at every
// tau: C^1 in the seam's parameters, hence GC^1, with no extra strip.
//
// Corners: the first two coefficients of each row (edge and twist
// coefficients, the 2x2 block at each patch corner) belong to the two sides
// meeting there, so all seams at a layout corner constrain them together:
// across a seam the two patches' other edge derivatives must be opposite and
// so must their twists.  Around an inner corner of valence 4 (and along a
// border chain of at most two patches) each condition links a pair that no
// other condition touches consistently, so the mean satisfies them all.
// At other valences they only have the degenerate solution (all edges zero)
// for bicubics (the classic vertex-enclosure obstruction), so there the edge
// derivatives are projected into the mean tangent plane (the normals agree at
// the corner point), twists and the boundary curves' curvature follow one
// second fundamental form (the normals agree to first order along the
// seams), and the next coefficients of each seam keep part of the patches'
// own tangential cross components (see blendPatches): approximate GC^1 over
// a few knot intervals, exact beyond.
#include "macro/patch_blending.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace bf {
namespace {

constexpr int kDegree = 3;
constexpr double kKnotTolerance = 1e-12;

struct Index {
  int i, j;
};

int coefU(const BSplineSurface& s) { return s.coefficientsU(); }
int coefV(const BSplineSurface& s) { return s.coefficientsV(); }
int sideLength(const BSplineSurface& s, int side) { return side % 2 == 0 ? coefU(s) : coefV(s); }

// Coefficient k (in walking order) of row r (0 = boundary, 1 = the next one inward) of a side.
Index sideCoefficient(const BSplineSurface& s, int side, int row, int k) {
  const int nu = coefU(s), nv = coefV(s);
  switch (side) {
    case 0:
      return {k, row};
    case 1:
      return {nu - 1 - row, k};
    case 2:
      return {nu - 1 - k, nv - 1 - row};
    default:
      return {row, nv - 1 - k};
  }
}

Eigen::Vector3d get(const BSplineSurface& s, Index x) {
  const double* c = &s.coefficients[(static_cast<size_t>(x.i) * coefV(s) + x.j) * 3];
  return {c[0], c[1], c[2]};
}
void set(BSplineSurface& s, Index x, const Eigen::Vector3d& p) {
  double* c = &s.coefficients[(static_cast<size_t>(x.i) * coefV(s) + x.j) * 3];
  c[0] = p[0], c[1] = p[1], c[2] = p[2];
}

// First (end = false) or last knot interval of a direction's knot vector.
double endInterval(const std::vector<double>& t, bool end) {
  const size_t n = t.size();
  return end ? t[n - kDegree - 1] - t[n - kDegree - 2] : t[kDegree + 1] - t[kDegree];
}

// The knot interval across a side next to it: the scale of its cross derivative.
double crossInterval(const BSplineSurface& s, int side) {
  switch (side) {
    case 0:
      return endInterval(s.knotsV, false);
    case 1:
      return endInterval(s.knotsU, true);
    case 2:
      return endInterval(s.knotsV, true);
    default:
      return endInterval(s.knotsU, false);
  }
}

// The knot vector along a side in its walking direction.
std::vector<double> alongKnots(const BSplineSurface& s, int side) {
  std::vector<double> t = side % 2 == 0 ? s.knotsU : s.knotsV;
  if (side >= 2) {
    std::reverse(t.begin(), t.end());
    for (double& x : t) x = 1.0 - x;
  }
  return t;
}

// Parameters of side `side` at tau in [0, 1] (walking direction).
Eigen::Vector2d sideParameter(int side, double tau) {
  switch (side) {
    case 0:
      return {tau, 0.0};
    case 1:
      return {1.0, tau};
    case 2:
      return {1.0 - tau, 1.0};
    default:
      return {0.0, 1.0 - tau};
  }
}

// The 2x2 block at patch corner c: the corner, the edge coefficients along
// u and v, the twist, and the knot intervals along u and v there.
struct CornerBlock {
  Index corner, edgeU, edgeV, twist;
  double hU, hV;
  int sideU, sideV;  // the u side (0 or 2) and v side (1 or 3) meeting at c
};
CornerBlock cornerBlock(const BSplineSurface& s, int c) {
  const int nu = coefU(s), nv = coefV(s);
  const bool uEnd = c == 1 || c == 2, vEnd = c == 2 || c == 3;
  const int i0 = uEnd ? nu - 1 : 0, j0 = vEnd ? nv - 1 : 0, du = uEnd ? -1 : 1, dv = vEnd ? -1 : 1;
  CornerBlock b;
  b.corner = {i0, j0};
  b.edgeU = {i0 + du, j0};
  b.edgeV = {i0, j0 + dv};
  b.twist = {i0 + du, j0 + dv};
  b.hU = endInterval(s.knotsU, uEnd);
  b.hV = endInterval(s.knotsV, vEnd);
  b.sideU = (c == 0 || c == 1) ? 0 : 2;
  b.sideV = (c == 1 || c == 2) ? 1 : 3;
  return b;
}

// Coefficient index along `side` counted from its end at patch corner c.
int fromCorner(const BSplineSurface& s, int side, int c, int k) {
  return side == c ? k : sideLength(s, side) - 1 - k;
}

// The knots along `side` walked away from patch corner c.
std::vector<double> knotsFromCorner(const BSplineSurface& s, int side, int c) {
  std::vector<double> t = alongKnots(s, side);
  if (side != c) {
    std::reverse(t.begin(), t.end());
    for (double& x : t) x = 1.0 - x;
  }
  return t;
}

// Second derivative of the boundary curve along `side` at patch corner c,
// walking away from it: S'' = 6/t4 ((c2 - c1)/t5 - (c1 - c0)/t4) for
// the open cubic knots 0,0,0,0,t4,t5,...
Eigen::Vector3d secondDerivativeAlong(const BSplineSurface& s, int side, int c) {
  const std::vector<double> t = knotsFromCorner(s, side, c);
  const Eigen::Vector3d c0 = get(s, sideCoefficient(s, side, 0, fromCorner(s, side, c, 0)));
  const Eigen::Vector3d c1 = get(s, sideCoefficient(s, side, 0, fromCorner(s, side, c, 1)));
  const Eigen::Vector3d c2 = get(s, sideCoefficient(s, side, 0, fromCorner(s, side, c, 2)));
  return 6.0 / t[4] * ((c2 - c1) / t[5] - (c1 - c0) / t[4]);
}

std::string sideName(int p, int i) { return "patch " + std::to_string(p) + " side " + std::to_string(i); }

Status validate(const std::vector<BSplineSurface>& patches, const PatchLayout& layout) {
  const size_t m = patches.size();
  if (layout.neighbour.size() != m || layout.neighbourSide.size() != m || layout.corner.size() != m)
    return Status::fail("layout describes " + std::to_string(layout.neighbour.size()) + " / " +
                        std::to_string(layout.neighbourSide.size()) + " / " +
                        std::to_string(layout.corner.size()) +
                        " patches (neighbour / neighbourSide / corner), expected " + std::to_string(m));
  for (size_t p = 0; p < m; ++p) {
    const BSplineSurface& s = patches[p];
    const std::string name = "patch " + std::to_string(p);
    if (s.dim != 3 || s.degreeU != kDegree || s.degreeV != kDegree || s.periodicU || s.periodicV)
      return Status::fail(name + " is not an open bicubic patch in R^3");
    if (s.knotsU.size() < 2 * kDegree + 2 || s.knotsV.size() < 2 * kDegree + 2 ||
        s.coefficients.size() != static_cast<size_t>(coefU(s)) * coefV(s) * 3)
      return Status::fail(name + ": knots and coefficients do not match");
    if (coefU(s) < 4 || coefV(s) < 4)
      return Status::fail(name + " has " + std::to_string(coefU(s)) + " x " + std::to_string(coefV(s)) +
                          " coefficients, at least 4 per direction are needed");
    if (std::abs(s.uBegin()) > kKnotTolerance || std::abs(s.uEnd() - 1.0) > kKnotTolerance ||
        std::abs(s.vBegin()) > kKnotTolerance || std::abs(s.vEnd() - 1.0) > kKnotTolerance)
      return Status::fail(name + " is not defined over [0,1]^2");
    for (double c : s.coefficients)
      if (!std::isfinite(c)) return Status::fail(name + " has a coefficient that is not finite");
    for (int c = 0; c < 4; ++c) {
      const int id = layout.corner[p][c];
      if (id < 0 || id >= static_cast<int>(layout.cornerPositions.size()))
        return Status::fail(name + " corner " + std::to_string(c) + ": layout corner " + std::to_string(id) +
                            " out of range (" + std::to_string(layout.cornerPositions.size()) +
                            " positions)");
      if (!layout.cornerPositions[id].allFinite())
        return Status::fail("layout corner " + std::to_string(id) + " position is not finite");
    }
  }
  for (size_t p = 0; p < m; ++p)
    for (int i = 0; i < 4; ++i) {
      const int q = layout.neighbour[p][i], j = layout.neighbourSide[p][i];
      const std::string name = sideName(static_cast<int>(p), i);
      if (q < 0 && j < 0) continue;
      if (q < 0 || j < 0 || q >= static_cast<int>(m) || j > 3)
        return Status::fail(name + ": neighbour " + std::to_string(q) + " side " + std::to_string(j) +
                            " is not a patch side (nor -1 / -1 for the border)");
      if (q == static_cast<int>(p) && j == i) return Status::fail(name + " is its own neighbour");
      if (layout.neighbour[q][j] != static_cast<int>(p) || layout.neighbourSide[q][j] != i)
        return Status::fail(name + " meets " + sideName(q, j) + ", but that side meets patch " +
                            std::to_string(layout.neighbour[q][j]) + " side " +
                            std::to_string(layout.neighbourSide[q][j]) + " (the relation must be symmetric)");
      if (layout.corner[p][i] != layout.corner[q][(j + 1) % 4] ||
          layout.corner[p][(i + 1) % 4] != layout.corner[q][j])
        return Status::fail(
            name + " and " + sideName(q, j) +
            " do not share their end corners (A's corner i must be B's corner j+1, A's corner i+1 "
            "B's corner j)");
      std::vector<double> a = alongKnots(patches[p], i), b = alongKnots(patches[q], j);
      std::reverse(a.begin(), a.end());
      for (double& x : a) x = 1.0 - x;
      bool same = a.size() == b.size();
      for (size_t k = 0; same && k < a.size(); ++k) same = std::abs(a[k] - b[k]) <= kKnotTolerance;
      if (!same)
        return Status::fail(
            name + " and " + sideName(q, j) +
            ": the knots along the shared side differ (mirrored, to 1e-12); the seam needs one "
            "knot vector");
    }
  return Status::ok();
}

// Signed components of "x = -y" conditions: sign[x] such that every
// condition holds for V_x = sign[x] * M within a component; false when a
// component holds an odd cycle (no such signs).
bool signedComponents(int n, const std::vector<std::pair<int, int>>& opposite, std::vector<int>& component,
                      std::vector<int>& sign) {
  std::vector<std::vector<int>> adjacent(n);
  for (const auto& [a, b] : opposite) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  component.assign(n, -1);
  sign.assign(n, 0);
  bool consistent = true;
  int count = 0;
  for (int start = 0; start < n; ++start) {
    if (component[start] >= 0) continue;
    std::vector<int> stack = {start};
    component[start] = count;
    sign[start] = 1;
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (int y : adjacent[x]) {
        if (component[y] < 0) {
          component[y] = count;
          sign[y] = -sign[x];
          stack.push_back(y);
        } else if (sign[y] != -sign[x]) {
          consistent = false;
        }
      }
    }
    ++count;
  }
  return consistent;
}

// Set every value of a component to sign * (mean of sign * value): the
// nearest values (least squares) that meet all its conditions.
void signedMean(std::vector<Eigen::Vector3d>& value, const std::vector<int>& component,
                const std::vector<int>& sign) {
  const int count = component.empty() ? 0 : *std::max_element(component.begin(), component.end()) + 1;
  std::vector<Eigen::Vector3d> sum(count, Eigen::Vector3d::Zero());
  std::vector<int> members(count, 0);
  for (size_t x = 0; x < value.size(); ++x) {
    sum[component[x]] += sign[x] * value[x];
    ++members[component[x]];
  }
  for (size_t x = 0; x < value.size(); ++x) value[x] = sign[x] * sum[component[x]] / members[component[x]];
}

// The corner blocks at one layout corner, see the file comment.  `original`
// holds the patches before blending: edge and twist derivatives are taken
// from there so that a corner moved to its layout position carries its
// block along rather than stretching it.
void blendCorner(std::vector<BSplineSurface>& patches, const std::vector<BSplineSurface>& original,
                 const PatchLayout& layout, const Eigen::Vector3d& position, bool regular,
                 const std::vector<std::pair<int, int>>& patchCorners) {
  std::map<int, int> cornerOf;  // patch * 4 + corner -> index in patchCorners
  for (size_t x = 0; x < patchCorners.size(); ++x)
    cornerOf[patchCorners[x].first * 4 + patchCorners[x].second] = static_cast<int>(x);
  // Edge nodes: one per side meeting here, shared by the two patches of a seam.
  std::map<int, int> edgeOf;
  std::vector<Eigen::Vector3d> edge;
  std::vector<int> edgeContributions;
  struct Occurrence {
    int patch, side, corner;
  };
  std::vector<std::vector<Occurrence>> occurrences;  // per edge node: (patch, side, patch corner)
  auto edgeNode = [&](int p, int side) {
    int key = p * 4 + side;
    const int q = layout.neighbour[p][side];
    if (q >= 0) key = std::min(key, q * 4 + layout.neighbourSide[p][side]);
    auto [it, added] = edgeOf.emplace(key, static_cast<int>(edge.size()));
    if (added) {
      edge.push_back(Eigen::Vector3d::Zero());
      edgeContributions.push_back(0);
      occurrences.emplace_back();
    }
    return it->second;
  };
  struct Local {
    int edgeU, edgeV;
  };
  std::vector<Local> local(patchCorners.size());
  std::vector<Eigen::Vector3d> twist(patchCorners.size());
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (size_t x = 0; x < patchCorners.size(); ++x) {
    const auto [p, c] = patchCorners[x];
    const BSplineSurface& s = original[p];
    const CornerBlock b = cornerBlock(s, c);
    local[x] = {edgeNode(p, b.sideU), edgeNode(p, b.sideV)};
    occurrences[local[x].edgeU].push_back({p, b.sideU, c});
    occurrences[local[x].edgeV].push_back({p, b.sideV, c});
    const Eigen::Vector3d corner = get(s, b.corner), qu = get(s, b.edgeU), qv = get(s, b.edgeV);
    // Derivatives along the edges away from the corner, and the twist in
    // that frame: S_a = (3/h_a)(Q_a - P), S_ab = 9/(h_a h_b)(T - Q_a - Q_b + P).
    edge[local[x].edgeU] += 3.0 / b.hU * (qu - corner);
    edge[local[x].edgeV] += 3.0 / b.hV * (qv - corner);
    ++edgeContributions[local[x].edgeU];
    ++edgeContributions[local[x].edgeV];
    twist[x] = 9.0 / (b.hU * b.hV) * (get(s, b.twist) - qu - qv + corner);
    // u x v outward: at corners 1 and 3 exactly one edge runs against its parameter.
    const Eigen::Vector3d n = (c == 1 || c == 3 ? -1.0 : 1.0) * (qu - corner).cross(qv - corner);
    if (n.norm() > 0.0) normal += n.normalized();
  }
  for (size_t e = 0; e < edge.size(); ++e) edge[e] /= edgeContributions[e];

  // Seam conditions at this corner: across each seam the two patches' other
  // edges are opposite, and so are their twists.
  std::vector<std::pair<int, int>> oppositeEdges, oppositeTwists;
  for (size_t x = 0; x < patchCorners.size(); ++x) {
    const auto [p, c] = patchCorners[x];
    for (int side : {c, (c + 3) % 4}) {
      const int q = layout.neighbour[p][side];
      if (q < 0) continue;
      const int t = layout.neighbourSide[p][side];
      const int cq = side == c ? (t + 1) % 4 : t;
      auto it = cornerOf.find(q * 4 + cq);
      if (it == cornerOf.end()) continue;  // validated: cannot happen
      const int y = it->second;
      const int otherP = side % 2 == 0 ? local[x].edgeV : local[x].edgeU;
      const int otherQ = t % 2 == 0 ? local[y].edgeV : local[y].edgeU;
      oppositeEdges.push_back({otherP, otherQ});
      oppositeTwists.push_back({static_cast<int>(x), y});
    }
  }
  std::vector<int> component, sign;
  const bool edgesConsistent =
      signedComponents(static_cast<int>(edge.size()), oppositeEdges, component, sign);
  if (regular && edgesConsistent) {
    signedMean(edge, component, sign);
    if (signedComponents(static_cast<int>(twist.size()), oppositeTwists, component, sign))
      signedMean(twist, component, sign);
  }
  // Irregular corner: one second fundamental form II for all patches (least
  // squares on their own second derivatives), so that the normals also
  // agree to first order along every seam leaving the corner (dn/dtau is
  // -shape operator (S_tau), the same for both patches when II is).
  Eigen::Matrix2d form = Eigen::Matrix2d::Zero();
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero(), e2 = e1;
  const bool irregular = !(regular && edgesConsistent) && normal.norm() > 0.0;
  if (irregular) {
    // No common solution: the edge derivatives into the mean tangent plane.
    normal.normalize();
    for (Eigen::Vector3d& e : edge) e -= e.dot(normal) * normal;
    e1 = normal.unitOrthogonal();
    e2 = normal.cross(e1);
    auto plane = [&](const Eigen::Vector3d& e) { return Eigen::Vector2d(e.dot(e1), e.dot(e2)); };
    // Rows of a^T II b for II = [f11 f12; f12 f22].
    auto row = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return Eigen::RowVector3d(a[0] * b[0], a[0] * b[1] + a[1] * b[0], a[1] * b[1]);
    };
    Eigen::MatrixXd rows(3 * patchCorners.size(), 3);
    Eigen::VectorXd rhs(3 * patchCorners.size());
    for (size_t x = 0; x < patchCorners.size(); ++x) {
      const auto [p, c] = patchCorners[x];
      const CornerBlock b = cornerBlock(original[p], c);
      const Eigen::Vector2d a2 = plane(edge[local[x].edgeU]), b2 = plane(edge[local[x].edgeV]);
      rows.row(3 * x) = row(a2, a2);
      rhs[3 * x] = normal.dot(secondDerivativeAlong(original[p], b.sideU, c));
      rows.row(3 * x + 1) = row(b2, b2);
      rhs[3 * x + 1] = normal.dot(secondDerivativeAlong(original[p], b.sideV, c));
      rows.row(3 * x + 2) = row(a2, b2);
      rhs[3 * x + 2] = normal.dot(twist[x]);
    }
    const Eigen::Vector3d f = rows.colPivHouseholderQr().solve(rhs);
    form << f[0], f[1], f[1], f[2];
    for (size_t x = 0; x < patchCorners.size(); ++x) {
      const Eigen::Vector2d a2 = plane(edge[local[x].edgeU]), b2 = plane(edge[local[x].edgeV]);
      twist[x] += (a2.dot(form * b2) - normal.dot(twist[x])) * normal;
    }
  }

  for (size_t x = 0; x < patchCorners.size(); ++x) {
    const auto [p, c] = patchCorners[x];
    BSplineSurface& s = patches[p];
    const CornerBlock b = cornerBlock(s, c);
    const Eigen::Vector3d qu = position + b.hU / 3.0 * edge[local[x].edgeU];
    const Eigen::Vector3d qv = position + b.hV / 3.0 * edge[local[x].edgeV];
    set(s, b.corner, position);
    set(s, b.edgeU, qu);
    set(s, b.edgeV, qv);
    set(s, b.twist, qu + qv - position + b.hU * b.hV / 9.0 * twist[x]);
  }
  if (!irregular) return;
  // The boundary curves' normal curvature at the corner to II as well, through
  // their third coefficient (moved with the row beside it, so the side's cross
  // derivatives stay opposite).  Needs 6 coefficients along the side, so that
  // the third one belongs to neither corner block; shorter sides keep theirs.
  for (size_t e = 0; e < edge.size(); ++e) {
    const Occurrence& first = occurrences[e].front();
    const BSplineSurface& s = patches[first.patch];
    if (sideLength(s, first.side) < 6) continue;
    const std::vector<double> t = knotsFromCorner(s, first.side, first.corner);
    const Eigen::Vector3d c1 =
        get(s, sideCoefficient(s, first.side, 0, fromCorner(s, first.side, first.corner, 1)));
    const Eigen::Vector3d c2 =
        get(s, sideCoefficient(s, first.side, 0, fromCorner(s, first.side, first.corner, 2)));
    const Eigen::Vector2d e2d(edge[e].dot(e1), edge[e].dot(e2));
    const double curvature = e2d.dot(form * e2d);  // wanted normal . S''
    const double wanted = normal.dot(c1) + t[5] * (t[4] * curvature / 6.0 + normal.dot(c1 - position) / t[4]);
    const Eigen::Vector3d shift = (wanted - normal.dot(c2)) * normal;
    for (const Occurrence& o : occurrences[e]) {
      BSplineSurface& q = patches[o.patch];
      for (int row = 0; row < 2; ++row) {
        const Index at = sideCoefficient(q, o.side, row, fromCorner(q, o.side, o.corner, 2));
        set(q, at, get(q, at) + shift);
      }
    }
  }
}

double angleDegrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 keeps small angles accurate (acos of a dot product near 1 does not).
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

Eigen::Vector3d unitNormal(const BSplineSurface& s, const Eigen::Vector2d& uv) {
  const Eigen::Vector3d su = evaluateSurface(s, uv[0], uv[1], 1, 0),
                        sv = evaluateSurface(s, uv[0], uv[1], 0, 1);
  return su.cross(sv).normalized();
}

}  // namespace

Status blendPatches(std::vector<BSplineSurface>& patches, const PatchLayout& layout) {
  if (Status st = validate(patches, layout); !st) return st;
  const std::vector<BSplineSurface> original = patches;
  const int m = static_cast<int>(patches.size());

  // Corners where the seam conditions have a common solution (see the file comment).
  std::vector<std::vector<std::pair<int, int>>> at(layout.cornerPositions.size());
  for (int p = 0; p < m; ++p)
    for (int c = 0; c < 4; ++c) at[layout.corner[p][c]].push_back({p, c});
  std::vector<char> regular(at.size(), 0);
  for (size_t id = 0; id < at.size(); ++id) {
    bool border = false;
    for (const auto& [p, c] : at[id])
      border = border || layout.neighbour[p][c] < 0 || layout.neighbour[p][(c + 3) % 4] < 0;
    regular[id] = border ? at[id].size() <= 2 : at[id].size() == 4;
  }

  // Shared boundary curves and opposite cross derivatives, away from the corner blocks.
  for (int a = 0; a < m; ++a)
    for (int i = 0; i < 4; ++i) {
      const int b = layout.neighbour[a][i], j = layout.neighbourSide[a][i];
      if (b < 0 || b < a || (b == a && j < i)) continue;  // border, or done from the other side
      const BSplineSurface &oa = original[a], &ob = original[b];
      const int n = sideLength(oa, i);
      const double alphaA = 3.0 / crossInterval(oa, i), alphaB = 3.0 / crossInterval(ob, j);
      const bool startIrregular = !regular[layout.corner[a][i]],
                 endIrregular = !regular[layout.corner[a][(i + 1) % 4]];
      for (int k = 1; k + 1 < n; ++k) {
        const int kb = n - 1 - k;
        const Eigen::Vector3d a0 = get(oa, sideCoefficient(oa, i, 0, k)),
                              b0 = get(ob, sideCoefficient(ob, j, 0, kb));
        const Eigen::Vector3d row0 = 0.5 * (a0 + b0);
        set(patches[a], sideCoefficient(oa, i, 0, k), row0);
        set(patches[b], sideCoefficient(ob, j, 0, kb), row0);
      }
      for (int k = 2; k + 2 < n; ++k) {  // the rest (edge and twist coefficients) is the corners'
        const int kb = n - 1 - k;
        const Eigen::Vector3d row0 = get(patches[a], sideCoefficient(oa, i, 0, k));
        // Hermite data: each patch's own cross derivative, averaged as derivatives.
        const Eigen::Vector3d ta =
            alphaA * (get(oa, sideCoefficient(oa, i, 1, k)) - get(oa, sideCoefficient(oa, i, 0, k)));
        const Eigen::Vector3d tb =
            alphaB * (get(ob, sideCoefficient(ob, j, 1, kb)) - get(ob, sideCoefficient(ob, j, 0, kb)));
        Eigen::Vector3d crossA = 0.5 * (ta - tb), crossB = -crossA;
        // Towards an irregular corner the patches' cross derivatives are far
        // from opposite (e.g. 120 degrees apart at valence 3), and forcing them
        // opposite here, next to a corner block that cannot be, kinks the seam.
        // There only the components across the boundary tangent are averaged;
        // each patch keeps (a tapered share of) its component along the
        // tangent, which tilts no tangent plane: GC^1 rather than C^1.
        // The share tapers from 1 at the first coefficient past the corner
        // block to 0 three coefficients on (coefficient 5 from the corner),
        // so the seam is C^1 again beyond the support of the tapered ones,
        // five knot intervals from the corner.  A shorter taper kinks more
        // (0.9 instead of 0.7 degrees in the cube-sphere test).
        const auto taper = [](int fromCorner) { return std::clamp(1.0 - (fromCorner - 2) / 3.0, 0.0, 1.0); };
        const double keep = std::max(startIrregular ? taper(k) : 0.0, endIrregular ? taper(n - 1 - k) : 0.0);
        const Eigen::Vector3d along = get(patches[a], sideCoefficient(oa, i, 0, k + 1)) -
                                      get(patches[a], sideCoefficient(oa, i, 0, k - 1));
        if (keep > 0.0 && along.norm() > 0.0) {
          const Eigen::Vector3d t = along.normalized();
          crossA += keep * (ta.dot(t) - crossA.dot(t)) * t;
          crossB += keep * (tb.dot(t) - crossB.dot(t)) * t;
        }
        set(patches[a], sideCoefficient(oa, i, 1, k), row0 + crossA / alphaA);
        set(patches[b], sideCoefficient(ob, j, 1, kb), row0 + crossB / alphaB);
      }
    }

  // Corner positions and the corner blocks, one layout corner at a time.
  for (size_t id = 0; id < at.size(); ++id)
    if (!at[id].empty())
      blendCorner(patches, original, layout, layout.cornerPositions[id], regular[id], at[id]);
  return Status::ok();
}

SeamStats measureSeams(const std::vector<BSplineSurface>& patches, const PatchLayout& layout,
                       int samplesPerSide) {
  SeamStats stats;
  std::vector<double> angles;
  const int samples = std::max(samplesPerSide, 2);
  for (int a = 0; a < static_cast<int>(patches.size()); ++a)
    for (int i = 0; i < 4; ++i) {
      const int b = layout.neighbour[a][i], j = layout.neighbourSide[a][i];
      if (b < 0 || b < a || (b == a && j < i)) continue;
      for (int s = 0; s < samples; ++s) {
        const double tau = static_cast<double>(s) / (samples - 1);
        const Eigen::Vector2d pa = sideParameter(i, tau), pb = sideParameter(j, 1.0 - tau);
        const Eigen::Vector3d xa = evaluateSurface(patches[a], pa[0], pa[1]);
        const Eigen::Vector3d xb = evaluateSurface(patches[b], pb[0], pb[1]);
        stats.gapMaxMm = std::max(stats.gapMaxMm, (xa - xb).norm());
        angles.push_back(angleDegrees(unitNormal(patches[a], pa), unitNormal(patches[b], pb)));
      }
    }
  stats.samples = static_cast<int>(angles.size());
  if (angles.empty()) return stats;
  std::sort(angles.begin(), angles.end());
  stats.angleMaxDeg = angles.back();
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * angles.size()));
  stats.angleP95Deg = angles[std::max<size_t>(rank, 1) - 1];
  return stats;
}

}  // namespace bf
