// A synthetic population in the finite-element model (thesis VIII; issue 18): somata uniform by volume over
// the elements (in a depth range of their macro elements), each a copy of a template cell whose apical axis
// follows the element's w direction (the iso-uv curve, white -> pial) and whose points are mapped through
// the macro element's (u, v, w) grid, so that the cell bends with the local cortex.
//
// Mapping of a template point (docs/formats.md "neurons place"): its offset d from the soma (µm) in the
// cell's frame (e1, e2, apical axis a) gives a world offset o = (d.e1 t1 + d.e2 t2 + d.a t3) / 1000 mm in the
// element's frame at the soma (t3 the unit dx/dw, t1 dx/du made orthogonal to it, t2 = t3 x t1, turned by a
// random azimuth about t3); o becomes a parameter offset by the inverse Jacobian at the soma (first order:
// the cell keeps its size in µm near the soma, its far points follow the grid's curves), added to the soma's
// (u, v, w) in its macro element's parameters and mapped by the element of that ME holding the result.
// Points beyond the ME (past the pial or white surface, or past a side) are clamped to its parameter cube.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "elements/hex_model.h"
#include "elements/point_location.h"
#include "elements/tricubic_map.h"
#include "neurons/drawer_tree.h"
#include "neurons/swc.h"

namespace bf {

struct PlacementOptions {
  double density = 0;     // somata per mm^3 (when perElement is 0)
  int perElement = 0;     // or this many somata in each element (of those meeting the layer)
  double w0 = 0, w1 = 1;  // the layer: depth fraction of the macro element, 0 white .. 1 pial
  uint64_t seed = 1;
};

// The template's frame: soma (the root, µm) and orthonormal axes, column 2 the apical axis (the direction
// from the soma to the mean of the type-4 points; without apical points the principal axis of the others,
// towards their mean; +z for a soma alone).
struct CellFrame {
  Eigen::Vector3d soma = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};
CellFrame templateFrame(const SwcCell& cell);

// The somata: per element, its share of the population (density x the volume of its part of the layer,
// rounded systematically along the element ids, so that any run of consecutive elements holds its expected
// count +-1; or exactly perElement), uniform by volume inside (rejection on the Jacobian determinant).
// Deterministic for a seed, whatever the thread count (one random stream per element).  Fails on a layer
// outside [0, 1], or a population beyond maxCells.  `volume` receives the sampled volume (mm^3).
Result<std::vector<Location>> sampleSomata(const HexModel& model, const PlacementOptions& options,
                                           size_t maxCells, double* volume);

class CellPlacer {
 public:
  CellPlacer(const HexModel& model, const SwcCell& templateCell);
  // The copy of the template at `soma` (its world coordinates in mm), turned by `azimuth` (radians) about
  // the local w direction; `clampedPoints` (when given) receives how many of its points were clamped to the
  // ME.
  SwcCell place(const Location& soma, double azimuth, size_t* clampedPoints = nullptr) const;
  const CellFrame& frame() const { return frame_; }

 private:
  Eigen::Vector3d mapMe(int macroElement, Eigen::Vector3d P, bool& clamped) const;

  const HexModel& model_;
  SwcCell template_;
  CellFrame frame_;
  std::vector<std::vector<double>> cutsU_, cutsV_, cutsW_;  // per ME: element boundaries in u, v, w
};

}  // namespace bf
