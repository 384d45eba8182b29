// Quality of hexahedral elements: Verdict's scaled Jacobian of the 8 corners
// (Stimpson, Ernst, Knupp, Pebay, Thompson 2007, "The Verdict Geometric
// Quality Library", SAND2007-1751, hexahedral scaled Jacobian: the smallest
// determinant of the three unit edge vectors at each corner and of the three
// unit principal axes, in [-1, 1], 1 for a cube; VTK corner order as
// HexModel::kCornerNodes) and the smallest Jacobian determinant of the
// tricubic map sampled over the whole element, not only at its corners (an
// element of positive corners can fold inside).
#pragma once

#include <array>

#include <Eigen/Core>

#include "core/result.h"
#include "elements/hex_model.h"
#include "elements/tricubic_map.h"

namespace bf {

// Verdict's hexahedral scaled Jacobian of 8 corners in VTK order.
double hexScaledJacobian(const std::array<Eigen::Vector3d, 8>& corners);

// Smallest det(dx/d(a, b, c)) at the 5 x 5 x 5 points (0, 1/4, .., 1)^3, mm^3 per unit parameter cube.
double minTricubicJacobian(const ElementNodes& nodes);

struct QualityReport {
  long long inverted = 0;  // elements with minJacobian <= 0
  int firstInverted = 0;   // id of the first, 0 if none
  double minScaledJacobian = 0, p5ScaledJacobian = 0, medianScaledJacobian = 0;
  double minJacobian = 0;  // smallest over the model, mm^3
  double volume = 0;       // sum, mm^3
};

// Fills each element's volume, scaledJacobian and minJacobian (in parallel) and summarizes them.
QualityReport measureElementQuality(HexModel& model, const Progress& progress = {});

}  // namespace bf
