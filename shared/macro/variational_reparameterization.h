// Reparameterization of a macro element's patch so that its iso-parametric
// lines follow the principal curvature directions (the gyral ribs): the
// variational grid generation proposed, and never implemented, in the
// thesis's Chapter VI-C (Chow 1998: the length, area and orthogonality
// functionals of planar variational grid generation, VI-C.2, after its
// reference [37], and an alignment functional to the principal directions).
// Step 6 of the macro-element stage (docs/architecture.md).
//
// The result is a map xi: r in [0,1]^2 -> (u, v) in [0,1]^2, the patch S is
// left as it is: the caller resamples its data on S o xi and fits again.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/result.h"
#include "splines/bspline_surface.h"

namespace bf {

struct ReparameterizationOptions {
  int lattice = 9;  // n: n x n nodes, n >= 2 (n = 2 has no free node: the identity)
  // Weights of the normalised terms (see reparameterizeAlongPrincipalDirections).
  double wLength = 1, wArea = 1, wOrthogonality = 1, wAlignment = 1;
  int maxSweeps = 50;  // Gauss-Seidel sweeps over the interior nodes
  // The principal-direction field, first form and anisotropy are sampled on a
  // fieldGrid x fieldGrid grid of the patch and interpolated bilinearly (>= 3).
  int fieldGrid = 33;
  // A move is refused when a lattice cell's corner Jacobian det(d xi / d r)
  // would drop to this fraction of the identity's (1) or below.
  double minJacobianFraction = 0.05;
  // Stop when a sweep lowers the energy by less than this fraction of it.
  double tolerance = 1e-6;
};

// A piecewise bilinear map of the unit square onto itself.
struct GridMap {
  int n = 0;  // nodes per side; 0 = the identity
  std::vector<Eigen::Vector2d>
      nodes;  // n * n, u-major: node (i, j) = nodes[i * n + j] is xi(i/(n-1), j/(n-1))
  // xi(u, v): bilinear in the lattice cell containing (u, v) (clamped to [0,1]^2); the identity if
  // n < 2 or nodes.size() != n * n.
  Eigen::Vector2d operator()(double u, double v) const;
};

struct ReparameterizationResult {
  GridMap map;
  double alignmentBeforeDeg = 0, alignmentAfterDeg = 0;  // principalAlignmentDegrees of S and of S o map
  double minJacobianRatio = 1;  // smallest cell-corner det(d xi / d r) over their mean (> 0: one-to-one)
  int sweeps = 0;               // Gauss-Seidel sweeps done
  // The normalised energy (sum of the weighted terms) at the identity and at the result.
  double energyBefore = 0, energyAfter = 0;
};

// patch: dim 3, not periodic, domain exactly [0,1]^2, u x v pointing outward
// (the curvature sign does not matter here: only the directions and
// (k1 - k2) / (|k1| + |k2|) are used, both unchanged by flipping the normal).
//
// Minimises over the interior nodes of an options.lattice^2 lattice (the
// border nodes stay at xi = r, so neighbouring patches keep agreeing along
// their shared sides) the thesis's w_L I_L + w_A I_A + w_O I_O + w_N I_N on
// X = S o xi, g its first form, A the patch's area (which xi does not change):
//   I_L / A   = 1/(2A)   integral (g11 + g22) dr   >= 1   (1: conformal)
//   I_A / A^2 = 1/(2A^2) integral det g dr         >= 1/2 (1/2: cells of equal area)
//   I_O / A^2 = 1/(2A^2) integral g12^2 dr         >= 0   (0: orthogonal)
//   I_N / A   = 1/(2A)   integral a (sin^2 2t_r + sin^2 2t_s) sqrt(det g) dr   in [0, 1]
// t_r, t_s the angles of X_r, X_s to the principal direction d1 (2t: either
// principal direction is as good), a = (k1 - k2) / (|k1| + |k2|) the
// anisotropy (0 where both vanish) so that umbilic and flat parts are left to
// the regularity terms.  The integrals are 2 x 2 Gauss points per lattice cell.
// Never folds: every cell keeps its 4 corner Jacobians above
// options.minJacobianFraction.
//
// Fails on a patch that is not as above, that is singular (s_u x s_v = 0) or
// not finite at a field sample, or on a lattice < 2, fieldGrid < 3, weights
// negative or not finite, maxSweeps < 0, minJacobianFraction not in (0, 1).
[[nodiscard]] Result<ReparameterizationResult> reparameterizeAlongPrincipalDirections(
    const BSplineSurface& patch, const ReparameterizationOptions& options = {});

// Mean angle (degrees, in [0, 45]) between the iso-line tangents d/du, d/dv of
// S o map and the nearest principal direction (projected into the tangent
// plane), weighted by anisotropy x area, over a samples x samples grid of cell
// centres of [0,1]^2.  map = identity measures the patch as it is.  0 when
// the weights sum to 0 (an umbilic or flat patch); NaN on a patch that is not
// dim 3 or is singular at a sample.
double principalAlignmentDegrees(const BSplineSurface& patch, const GridMap& map = {}, int samples = 24);

}  // namespace bf
