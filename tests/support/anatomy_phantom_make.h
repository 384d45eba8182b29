// Building the folded anatomy phantom: the options checked, then each part
// filled in order (shell curvature, fused crease, arc table, circles and
// fold depths, gyri and table, meshes, atlas; the later parts use the
// earlier ones).  A failure leaves the rest empty, with the reason in status.
#pragma once

#include "anatomy_phantom_atlas.h"
#include "anatomy_phantom_fused.h"
#include "anatomy_phantom_mesh.h"
#include "anatomy_phantom_profile.h"
#include "anatomy_phantom_truth.h"
#include "core/result.h"

namespace bf::test {

// Why the options cannot make a simple phantom, or ok.
inline Status validatePhantomOptions(const PhantomOptions& o) {
  if (!(o.radius > 0) || !(o.amplitude >= 0) || o.amplitude >= 0.5 * o.radius)
    return Status::fail("phantom: need radius > 0 and 0 <= amplitude < radius / 2");
  if (o.fundi < 1 || o.fundi > 40) return Status::fail("phantom: fundi must be in 1..40");
  if (!(o.thickness > 0) || !(o.targetEdge > 0) || !(o.voxelSize > 0) || !(o.atlasInside >= 0) ||
      !(o.atlasOutside >= 0) || !(o.atlasShift >= 0))
    return Status::fail("phantom: thickness, targetEdge, voxelSize must be > 0 and the atlas margins >= 0");
  if (!(o.wedgeHalfAngleDeg >= 0 && o.wedgeHalfAngleDeg < 90))
    return Status::fail("phantom: wedgeHalfAngleDeg must be in [0, 90)");
  if (o.fusedFundus < -1 || o.fusedFundus >= o.fundi)
    return Status::fail("phantom: fusedFundus must be -1 (none) or a fundus 0..fundi-1");
  if (o.fusedFundus >= 0 && (!(o.fusedThickness > o.thickness) || !(o.fusedHalfWidthDeg > 0) ||
                             !(o.fusedHalfWidthDeg < 180.0 / o.fundi) || !(o.fusedGap >= 0)))
    return Status::fail(
        "phantom: fused: need fusedThickness > thickness, 0 < fusedHalfWidthDeg < 180 / fundi, fusedGap >= "
        "0");
  return Status::ok();
}

inline AnatomyPhantom makeAnatomyPhantom(const PhantomOptions& options = {}) {
  AnatomyPhantom ph;
  ph.options = options;
  if (Status s = validatePhantomOptions(options); !s) {
    ph.status = s;
    return ph;
  }
  auto failed = [&](Status s) {
    if (!s) ph.status = s;
    return !s;
  };
  if (failed(phantom_detail::checkShellCurvature(ph)) || failed(phantom_detail::solveFusedCrease(ph)))
    return ph;
  phantom_detail::tabulateArc(ph);
  phantom_detail::placeCircles(ph);
  phantom_detail::measureFoldDepth(ph);
  phantom_detail::nameGyri(ph);
  if (failed(phantom_detail::meshSurfaces(ph))) return ph;
  phantom_detail::fillAtlas(ph);
  return ph;
}

}  // namespace bf::test
