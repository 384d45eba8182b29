// The input of the element stage: the hexahedral macro elements of
// `brainforest macro-elements` (docs/formats.md "Macro elements"), read from
// macro_elements.json into plain structs and checked for what the
// subdivision relies on (thesis VI-D: an ME is the pair of a white and a pial
// bicubic patch on the same knots; neighbours share a side curve).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "elements/hex_model.h"
#include "splines/bspline_surface.h"

namespace bf {

struct MacroElementPair {
  int id = 0, gyrus = 0, lobe = 0;
  std::string name;
  std::array<int, 4> neighbours{};  // ME id across side i (corner i to i + 1), 0 on the neocortex border
  BSplineSurface white, pial;       // bicubic, open knots on [0, 1], the same knots on both
};

struct MacroElementSet {
  std::string hemisphere;
  std::vector<ModelLobe> lobes;
  std::vector<ModelGyrus> gyri;                  // those with MEs, in id order
  std::vector<MacroElementPair> macroElements;  // in id order, ids 1..M
};

// A point of side `side` (0: v = 0, 1: u = 1, 2: v = 1, 3: u = 0) of the unit
// square at t in [0, 1], walking from corner `side` to corner `side + 1`.
Eigen::Vector2d squareSidePoint(int side, double t);

// Tolerance of the shared-side check: the stage writes the blended sides
// equal up to rounding (docs/formats.md: <= 1e-6 mm checked at the vertices).
constexpr double kSharedSideToleranceMm = 1e-4;

// Parses and checks: the format and version; ids 1..M in order; lobes and
// gyri named (a gyrus's name is its MEs' name up to the last '.'); each
// patch bicubic, open on [0, 1], its coefficient count matching its knots,
// finite; white and pial on the same knots ("mismatched pial/white"); the
// neighbours symmetric, and each shared side one curve on both surfaces
// (sampled at 17 parameters, kSharedSideToleranceMm) with as many knot spans
// on both sides ("broken side").  Messages: "PATH: macro_elements[i].KEY: ...".
Result<MacroElementSet> parseMacroElementSet(std::string_view text, const std::string& path);

}  // namespace bf
