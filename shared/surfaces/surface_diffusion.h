// Implicit (backward Euler) diffusion of a per-vertex field on a triangle
// mesh: g = (M + tau L+)^-1 M f, M the lumped (barycentric) vertex areas,
// L+ the cotangent Laplacian with its negative (obtuse-angle) weights set to
// 0 (Desbrun, Meyer, Schroeder & Barr 1999, "Implicit fairing of irregular
// meshes", for the implicit step).  A low-pass filter: detail shorter than
// ~sqrt(tau) along the surface is removed, unconditionally stably for any
// tau.  Dropping the negative weights makes the operator an M-matrix, so the
// filter obeys the discrete maximum principle (no new extrema, no new sign
// changes of a field) on any mesh, including the obtuse triangles of a
// section-based white surface.  Natural (Neumann) boundary, or values kept
// at given vertices.  One sparse
// factorisation per (mesh, tau); each field is one back-substitution.
#pragma once

#include <memory>
#include <vector>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

class SurfaceDiffusion {
 public:
  // `tau` in mm^2 (> 0).  `fixed`: vertices whose values are kept (a
  // Dirichlet condition, by a penalty of 1e8 on their rows); elsewhere the
  // boundary is natural.  Fails when the mesh is invalid or empty or the
  // factorisation fails (the message names the mesh size).
  static Result<SurfaceDiffusion> build(const TriangleMesh& mesh, double tau, const std::vector<int>& fixed = {});

  // The diffused field (#V).  Thread-safe (const).
  std::vector<double> apply(const std::vector<double>& field) const;

  ~SurfaceDiffusion();
  SurfaceDiffusion(SurfaceDiffusion&&) noexcept;
  SurfaceDiffusion& operator=(SurfaceDiffusion&&) noexcept;

 private:
  SurfaceDiffusion();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bf
