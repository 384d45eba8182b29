// Iso-lines of a sampled planar field by marching squares (Lorensen & Cline's
// marching cubes, "Marching Cubes: A High Resolution 3D Surface Construction
// Algorithm", SIGGRAPH 1987, restricted to 2D), with the choices that make the
// output usable as serial-section contours without repair:
//  - inside means value >= iso: a sample exactly at the iso value is treated
//    as value + epsilon (symbolic perturbation), so no iso-line passes
//    through a sample and crossings lie strictly inside cell edges;
//  - saddle cells are resolved by the cell-centre value (the mean of the four
//    corners, i.e. the bilinear interpolant's centre): inside centre joins the
//    two inside corners, outside centre separates them — the same rule in
//    every cell, so neighbouring cells agree;
//  - crossings are placed by linear interpolation along the edge (sub-sample
//    accuracy) and computed once per edge, shared by both cells.
// Every output contour is then closed, simple, and no two contours touch.
#pragma once

#include <vector>

#include "contours/contour_stack.h"

namespace bf {

// Samples f(i, j) at (u0 + i*step, v0 + j*step), i fastest: values[i + nx*j].
struct SampleGrid {
  int nx = 0, ny = 0;
  double u0 = 0.0, v0 = 0.0, step = 1.0;
  std::vector<float> values;
  float at(int i, int j) const { return values[static_cast<size_t>(i) + static_cast<size_t>(nx) * j]; }
};

// Closed iso-lines at `iso`, oriented with the inside (value >= iso) on the
// left: outer boundaries counter-clockwise, holes clockwise.  Samples on the
// grid border are taken as outside, so every contour closes inside the grid.
std::vector<Contour> marchingSquares(const SampleGrid& grid, double iso);

}  // namespace bf
