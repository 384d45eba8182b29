// The thesis's five properties of a hexahedral decomposition of the
// neocortex (V-B), measured on a finite-element model against the two
// surfaces it was built between:
//   (i)   every element in the cortical shell: sample points of each element
//         (its 2 x 2 x 2 interior Gauss-like points, local 1/4 and 3/4) inside
//         the pial and outside the white surface;
//   (ii)  disjoint interiors: random points of the neocortical shell held by
//         two elements or more (point location, elements/point_location);
//   (iii) topologically compatible: every interior face shared by exactly two
//         elements and every other face on the white, the pial or the
//         neocortex border (elements/element_adjacency, counted here);
//   (iv)  geometrically similar: coverage, the share of random shell points
//         held by an element (the elements' volume over the shell's), and the
//         distance of the white and pial faces to their surfaces;
//   (v)   neuroanatomically consistent: the element's macro element is the one
//         the macro-element stage gave the white surface beneath it (MEs are
//         bounded by sulcal boundaries, lines of symmetry and ribs), sampled at
//         interior points of each white face.
// Sides of the surfaces by the angle-weighted pseudo-normal
// (surfaces/pseudo_normal_side); shell points by rejection sampling in the
// model's bounding box, kept where the nearest white vertex is neocortex (draws farther from the white than
// twice the pial's largest distance from it are rejected without a full closest-point search).
#pragma once

#include <cstdint>
#include <vector>

#include "core/json.h"
#include "elements/hex_model.h"
#include "elements/point_location.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct PropertyOptions {
  int shellSamples = 100000;  // accepted random shell points for (ii) and (iv)
  std::uint64_t seed = 1;
  int maxTries = 50;  // rejection sampling gives up after maxTries x shellSamples draws
};

struct ModelProperties {
  // (i)
  long long elementSamples = 0, samplesOutsideShell = 0, samplesUndecided = 0;
  long long elementsOutsideShell = 0;  // elements with a sample outside
  int firstElementOutside = 0;
  // (ii), (iv)
  long long shellPoints = 0, covered = 0, inTwoOrMore = 0;
  double coverage = 0, overlap = 0;
  double shellVolumeMm3 = 0;  // the box's volume x the accepted share
  // (iii)
  long long interiorFaces = 0, whiteFaces = 0, pialFaces = 0, borderFaces = 0, unsharedInnerFaces = 0;
  // (iv)
  double whiteFaceP95Mm = 0, whiteFaceMaxMm = 0, pialFaceP95Mm = 0, pialFaceMaxMm = 0;
  // (v)
  long long faceSamples = 0, faceSamplesOtherMe = 0, faceSamplesOtherGyrus = 0;
  Json json() const;
};

// `whiteMacroElements`: the ME id of each white vertex (0 = non-neocortex), as the label file gives it.
ModelProperties measureModelProperties(const HexModel& model, const PointLocator& locator, const TriangleMesh& white,
                                       const std::vector<int>& whiteMacroElements, const TriangleMesh& pial,
                                       const PropertyOptions& options = {});

}  // namespace bf
