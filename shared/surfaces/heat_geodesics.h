// Geodesic distance on a triangle mesh by the heat method (Crane, Weischedel
// & Wardetzky 2013, "Geodesics in heat", ACM TOG 32(5)): a short heat flow
// from the sources, its normalised gradient, and the Poisson equation whose
// solution has that gradient field.  Both linear systems (M + t L and L, the
// cotangent Laplacian) are factored once, so each query is two sparse
// back-substitutions: the anatomy stage asks ~10 distances per gyrus.  Unlike
// edge Dijkstra the result converges to the smooth distance and has no bias
// along the mesh's edge directions, which matters where a line is defined as
// a set of points equidistant from two curves.
//
// On a mesh with obtuse triangles the cotangent heat operator is no
// M-matrix and the heat step's tiny far values are round-off; there, by
// default, it takes the direction from a heat step without the negative
// weights (HeatGeodesicsOptions::monotoneHeat), which keeps the distance
// right across a whole gyrus of a white surface.
//
// Boundary: natural (Neumann) conditions in both solves; the discrete
// divergence sums to zero by construction, so the Neumann Poisson problem is
// consistent.  Sources may be any vertex set (a point, a border arc).
#pragma once

#include <memory>
#include <vector>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct HeatGeodesicsOptions {
  // Heat time t = timeFactor · h², h = mean edge length (Crane et al. §3.2.4
  // recommend m = 1; larger smooths the distance more).
  double timeFactor = 1.0;
  // Far from the sources (where the cotangent heat solution is round-off),
  // the heat step with the negative (obtuse-angle) cotangent weights set to
  // 0: an M-matrix whose solution stays positive and accurate there
  // (heat_geodesics.cpp).  A second factorisation, only on a mesh with
  // obtuse angles.
  bool monotoneHeat = true;
};

class HeatGeodesics {
 public:
  // Fails when the mesh is invalid, empty, or a factorisation fails (the
  // message names the mesh size).  Zero-area triangles are skipped.
  static Result<HeatGeodesics> build(const TriangleMesh& mesh, const HeatGeodesicsOptions& options = {});

  // Distance from the source vertices to every vertex (#V, mm), shifted so
  // that its mean over the sources is 0.  Vertices in another connected
  // component than all sources get meaningless values.  Thread-safe (const).
  std::vector<double> distance(const std::vector<int>& sources) const;

  int vertexCount() const;
  double meanEdgeLength() const;
  ~HeatGeodesics();
  HeatGeodesics(HeatGeodesics&&) noexcept;
  HeatGeodesics& operator=(HeatGeodesics&&) noexcept;

 private:
  HeatGeodesics();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bf
