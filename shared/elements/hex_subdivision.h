// Division of hexahedral macro elements into hexahedral finite elements
// (thesis VI-D/E, Figure 41): the ME map X(u, v, w) = (1 - w) white(u, v) +
// w pial(u, v) (VI-D: linear interpolation between corresponding points,
// the pyramidal cells' axis), cut in u and v at every `split`-th knot of its
// patches (VI-E: "bounding u coordinates are the ith and (i+2)th knots"), in w
// into `layers` layers, equidistant or equivolume (Bok's principle, Waehnert
// et al. 2014, NeuroImage 93: rho(alpha) = [sqrt((1 - alpha) a_p^2 + alpha
// a_w^2) - a_p] / (a_w - a_p), the depth fraction from the pial surface that
// holds the volume fraction alpha, from the local areas a_p, a_w of the pial
// and white patches at (u, v)).  Each element is sampled on its 4 x 4 x 4
// tricubic nodes (elements/hex_model.h).
//
// Conformity: the cut positions of a direction are chosen from its knot
// count alone and symmetrically (cut k at knot index b_k, b_{n-k} = s - b_k
// for s spans, n elements), and the stage writes one knot vector per chord
// of the layout, mirrored where an ME runs a chord the other way; so
// neighbours cut a shared side at the same points, sample the same nodes
// there (up to rounding, welded within kNodeWeldMm) and their elements
// meet face to face (elements/element_adjacency checks it).
#pragma once

#include <vector>

#include "core/result.h"
#include "elements/hex_model.h"
#include "elements/macro_element_set.h"

namespace bf {

enum class Layering { Equidistant, Equivolume };

struct SubdivisionOptions {
  int split = 2;   // cut at every split-th knot
  int layers = 1;  // elements through the depth
  Layering layering = Layering::Equidistant;
};

// Nodes of neighbouring MEs closer than this are one node (the shared sides agree to ~1e-13 mm).
constexpr double kNodeWeldMm = 1e-5;

// The knot indices (0..spans) at which a direction of `spans` knot spans is
// cut for `split`: n = spans / split rounded to the nearest count whose parity
// allows a symmetric choice (n odd when spans is odd), at least 1.
std::vector<int> knotCuts(int spans, int split);

// The depth fractions w of the layer boundaries at (u, v) of an ME: `layers`
// + 1 values from 0 (white) to 1 (pial).
std::vector<double> layerBoundaries(const MacroElementPair& me, double u, double v, const SubdivisionOptions& options);

// Elements, nodes, hierarchy and face adjacency (elements/element_adjacency);
// the quality fields are filled by elements/element_quality.
Result<HexModel> subdivideMacroElements(const MacroElementSet& set, const SubdivisionOptions& options,
                                        const Progress& progress = {});

}  // namespace bf
