// Per-vertex principal curvatures and directions of a triangle mesh by
// Hamann's osculating paraboloid (B. Hamann 1993, "Curvature approximation for
// triangulated surfaces", Computing Suppl. 8; thesis Chapter III-B).
//
// At each vertex p with unit normal n and an orthonormal tangent frame
// (b1, b2), the neighbours y_j give u_j = (y_j - p).b1, v_j = (y_j - p).b2,
// d_j = (y_j - p).n, and a least-squares fit of
//     d = 1/2 (c20 u^2 + 2 c11 uv + c02 v^2)
// whose coefficient matrix C = [[c20, c11], [c11, c02]] has the principal
// curvatures and directions as eigen-pairs.
//
// Normal refinement (default kGraph): the vertex normal from the faces is off
// by O(h) on irregular meshes, and a tilted frame leaks the slope into the
// quadratic coefficients when the neighbours are not symmetric about p.  So the
// fit first includes the linear terms, d = a u + b v + (quadratic), and the
// curvatures are those of the fitted graph with its slope: shape operator
// I^-1 II with I = [[1 + a^2, ab], [ab, 1 + b^2]], II = C / sqrt(1 + a^2 + b^2),
// evaluated in an orthonormal basis of the graph's tangent plane; the graph's
// normal replaces n.  kRefit instead rotates the frame to the graph's normal and
// fits the pure quadratic again; kNone is Hamann's fit as printed.  Measured
// errors of the three: tests/native/test_features_curvature.cpp.
//
// Higher orders (CurvatureOptions::fitOrder 3, 4): the quadratic cannot
// absorb the cubic and quartic terms of the true height function (a sphere's
// is r^2/2R + r^4/8R^3 + ...), so on asymmetric neighbourhoods they bias
// (c20, c11, c02) by O(h) (cubic) and O(h^2) (quartic).  Order 3 adds
// e30 u^3 + e21 u^2 v + e12 u v^2 + e03 v^3, order 4 also the five quartic
// monomials; the fit still passes through p (no constant term: unlike a
// jet fit, Cazals & Pouget 2005, the vertex is taken as on the surface) and
// the curvatures are still those of the fitted graph at p, from (a, b, c20,
// c11, c02) as above: the higher terms only take up the bias.  Neighbours are
// weighted by the inverse square of the truncation residual (see the .cpp).
// A vertex with fewer neighbours than the order needs (kMinNeighboursOrder3 /
// 4), or whose higher-order fit is rank deficient or steeper than 45 degrees,
// falls back to the next lower order and is flagged kCurvatureLowerOrder.
// The higher terms also fit noise: with noise of a few percent of the edge
// length order 2 is the more accurate (measured in tools/bench/curvature.py
// and the tests).  Passing through p has a price with noise too: p's own
// noise goes straight into the fit, and CGAL's degree-2 jet, which fits a
// constant term, is then about 2x more accurate at 2 rings (noise 1-5 % of
// the edge length; noise-free, ours is).  A constant term plus p as a data
// point reproduces the jet's errors there: CurvatureFit::kApproximate below
// (it costs 20-60 % noise-free, so it is an option, and kAuto decides).
//
// Approximation (CurvatureOptions::fit = kApproximate, order 2): the fit gets
// a constant term and p becomes one data point at (0, 0, 0) like the
// neighbours, d = c0 + a u + b v + 1/2 (c20 u^2 + 2 c11 uv + c02 v^2), as in
// Cazals & Pouget's jet (2005); the curvatures are those of the fitted graph
// at (0, 0), so p's own noise is averaged like everyone else's instead of
// being taken as exact.  Flagged kCurvatureApproximated.  Its frame is that
// of the neighbourhood's least-squares plane (p and the neighbours), as the
// jet's, not the face normal's: the quadratic's truncation bias is smaller
// there (noise-free, 2 rings, H p95: sphere 3.5e-3 -> 3.2e-3 %, torus 1.39 ->
// 1.34 %), and on the same points the fit is then CGAL's degree-2 jet at every
// vertex (within 5e-8 of the curvature scale).  Measured (2 rings, noise 1 %
// of the edge length, H p95): 2x more accurate than interpolating.  With
// noise it attains the Cramér-Rao bound of its neighbourhood
// (tests/native/curvature_bound.h; mean squared error of H 0.99-1.02 of the
// bound, noise 1 and 5 %, sphere and torus): no unbiased estimator from the
// same points does better, linear or not.  Tried and not kept (no gain or a
// loss, 1 and 5 % noise, sphere and torus): Gaussian distance weights (scale
// 1 and 1.5 x the RMS neighbour distance: +1-4 %), the truncation weights of
// the higher orders (they trade variance for a bias that noise swamps),
// refitting in the fitted normal's frame (kRefit: +0-4 %; and a second pass
// in it with the slope terms kept: +0.1-0.2 % in H's mean squared error),
// no slope terms (kNone: 2-3x worse).
// With 5 neighbours (the default minimum) it has as many points as unknowns
// and interpolates them all: use 2 rings or more.
//
// kAuto fits, per mesh, both the interpolating order-4 fit and the
// approximating order-2 fit, and keeps the one whose mean curvature field is
// the smoother: the smaller mean square pseudo-residual, H at a vertex minus
// the plane fitted to H over its 1-ring in its tangent plane (the
// difference-based estimate of a regression's error variance, Gasser, Sroka
// & Jennen-Steinmetz 1986, "Residual variance and residual pattern in
// nonlinear regression", Biometrika 73; Rice 1984).  The true H is smooth and
// the same under both fits, so it cancels from the comparison (predicted to
// O(h^2) by the plane); what is left is each fit's own error as far as it
// varies from vertex to vertex, which is what a fit that follows its points'
// errors (noise, a marching-cubes mesh's interpolation error) shows and a
// fit's truncation bias on an irregular mesh shows too.  The criterion is on
// the curvature itself, the quantity wanted, not on the heights: the
// heights' raw residual always favours the bigger model; their
// leave-one-out residual (PRESS, Allen 1974) and the focused information
// criterion on H with a pooled white-noise variance (Claeskens & Hjort 2003,
// the rule this replaces) were tried: PRESS chose order 4 on the
// marching-cubes torus and ellipsoid at 3-4 rings, the old rule on all three
// marching-cubes meshes at 4 rings, where it is 2.5-7x less accurate (the
// interpolation error is structured, not white; order 4 fits the heights
// better and differentiates them worse).  Measured (tools/bench/
// curvature_accuracy fits; clean and marching-cubes tori 15/5, ellipsoids
// 12-8-5, spheres R 10, rings 1-4): auto's p95 errors equal those of the
// better candidate in 23 of the 24 cases; the exception is the clean sphere at
// 1 ring (7-point neighbourhoods, where the interpolating fit is order 2 or 3),
// H p95 0.095 % against 0.079 % (the old rule chose right there): the
// approximation's error there is a smooth bias that a roughness cannot see.
// Per mesh, not per vertex: the error level is a property of the
// acquisition, and one vertex's pseudo-residual is mostly chance.  Costs both
// fits (about 2.5x one fit).
// PrincipalCurvatures::chosenFit / noiseSigma / roughness* say what it found.
//
// Sign convention: curvatures are measured against the outward normal
// (counter-clockwise triangles) with k > 0 where the surface bends away from
// the normal, i.e. k = eigenvalues of -C.  A protrusion (gyral crown, a sphere
// seen from outside) has k1, k2 > 0; a depression (sulcal fundus) k1, k2 < 0.
// The thesis's Table 1 measures the opposite way (t'.n, concave positive):
// thesis kappa = -k.  FreeSurfer's ?h.curv (positive in sulci) has the sign of
// -(k1 + k2) / 2; Connectome Workbench's HCP convention has our sign.
//
// Robustness: a fit steeper than 45 degrees in the face-normal frame (a cap
// triangle, nearly 180 degrees at p and standing on edge, outweighs the others
// in the angle-weighted normal) is made once more in the fitted graph's normal
// frame, and only given up if still that steep (the noisy test meshes had
// 1-7 such vertices, with errors of 7-155 bound standard deviations);
// neighbourhoods smaller than 5 vertices grow (vertex_neighbourhood.h);
// the normal equations carry a tiny ridge, so collinear or coincident
// neighbours give 0 curvature in the unobserved direction instead of a
// singular solve; a vertex with no usable neighbour gets k1 = k2 = 0 and the
// face normal frame.  No output is ever NaN (flags say what happened).
#pragma once

#include <cstdint>
#include <vector>

#include "core/result.h"
#include "features/vertex_neighbourhood.h"
#include "features/vertex_normals.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

enum class NormalRefinement { kNone, kGraph, kRefit };

// kInterpolate: the height function passes through p (Hamann, the thesis);
// kApproximate: a constant term, p one data point (order 2 only);
// kAuto: per mesh, interpolating order 4 or approximating order 2, whichever
// gives the smoother mean curvature (fitOrder must be left at 2).
enum class CurvatureFit { kInterpolate, kApproximate, kAuto };

struct CurvatureOptions {
  NeighbourhoodOptions neighbourhood;  // default 2 rings
  NormalWeighting normalWeighting = NormalWeighting::kAngle;
  NormalRefinement normalRefinement = NormalRefinement::kGraph;
  int fitOrder = 2;  // 2 (Hamann's paraboloid), 3 or 4: degree of the height function fitted
  CurvatureFit fit = CurvatureFit::kInterpolate;
};

// Fewest neighbours for a fit of order 3 (9 unknowns) and 4 (14 unknowns).
// No margin: measured on irregular 2-rings (sphere 10K, torus 17K, order 4),
// the fallback to a lower order costs far more than a just-determined fit
// (H p95 5.0e-4 % with 14, 5.5e-4 % with 15, 4e-2 % with 16, 9e-2 % with 17:
// 1 %, 2.5 %, 6 % and 14 % of the vertices fall back); degenerate
// configurations are caught by the solver's rank test instead.  Set
// NeighbourhoodOptions::minNeighbours to these to grow the neighbourhood
// rather than fall back.
constexpr int kMinNeighboursOrder3 = 9;
constexpr int kMinNeighboursOrder4 = 14;

// Per-vertex flags (bit set).
constexpr std::uint8_t kCurvatureGrownNeighbourhood = 1;  // fewer than minNeighbours: rings added
constexpr std::uint8_t kCurvatureRankDeficient = 2;       // neighbours did not span the fit; ridge decided
constexpr std::uint8_t kCurvatureNoFit = 4;               // no usable neighbour: k1 = k2 = 0
constexpr std::uint8_t kCurvatureNormalFallback = 8;      // no incident face with area: normal (0, 0, 1)
constexpr std::uint8_t kCurvatureLowerOrder = 16;         // fitOrder > 2 not possible here: a lower order was fitted
constexpr std::uint8_t kCurvatureApproximated = 32;       // approximating fit (constant term, p a data point)

struct PrincipalCurvatures {
  std::vector<double> k1, k2;        // #V, 1/mm, k1 >= k2
  std::vector<double> direction1;    // 3 #V, unit tangent direction of k1 (sign arbitrary)
  std::vector<double> direction2;    // 3 #V, unit, = normal x direction1
  std::vector<double> normal;        // 3 #V, unit normal of the fit's frame (refined unless kNone)
  std::vector<int> neighbourCount;   // #V, neighbours used in the fit
  std::vector<std::uint8_t> flags;   // #V, kCurvature* bits
  // What was fitted: options.fit, except that kAuto reports its choice
  // (kInterpolate = order 4 interpolating, kApproximate = order 2 approximating).
  CurvatureFit chosenFit = CurvatureFit::kInterpolate;
  double noiseSigma = 0.0;  // kAuto only: pooled RMS residual of the order-4 approximation (mm), else 0
  // kAuto only (else 0): the mean square pseudo-residual of H (1/mm^2) of each candidate; the smaller won.
  double roughnessInterpolate = 0.0, roughnessApproximate = 0.0;
};

// Fails only on invalid options (rings outside 1..4, negative or non-finite
// radius, minNeighbours < 3, fitOrder not 2, 3 or 4, or not 2 with
// kApproximate / kAuto).  The mesh must be valid (validateTriangleMesh).
Result<PrincipalCurvatures> principalCurvatures(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                                const CurvatureOptions& options = {}, Progress progress = {});

// The option check alone, shared with callers that validate before heavy work.
Status validateNeighbourhoodOptions(const NeighbourhoodOptions& options);

}  // namespace bf
