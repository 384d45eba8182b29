// The geometry of one hexahedral finite element: the tricubic Lagrange
// interpolant of its 64 nodes (elements/hex_model.h) at local parameters
// p = (a, b, c) in [0, 1]^3, its Jacobian matrix, and Gauss quadrature of its
// volume.  Lagrange basis on the equidistant nodes 0, 1/3, 2/3, 1 per
// direction (a tensor product, evaluated one direction at a time).
#pragma once

#include <array>

#include <Eigen/Core>

#include "elements/hex_model.h"

namespace bf {

struct TricubicSample {
  Eigen::Vector3d x;         // position, mm
  Eigen::Matrix3d jacobian;  // columns dx/da, dx/db, dx/dc, mm
};

// The 64 node positions of an element, in its a + 4 b + 16 c order.
using ElementNodes = std::array<Eigen::Vector3d, 64>;
ElementNodes elementNodes(const HexModel& model, const HexElement& element);

Eigen::Vector3d mapTricubic(const ElementNodes& nodes, const Eigen::Vector3d& p);
TricubicSample sampleTricubic(const ElementNodes& nodes, const Eigen::Vector3d& p);

// Cubic Lagrange basis on {0, 1/3, 2/3, 1} and its derivative at t.
void lagrangeCubic(double t, double basis[4], double derivative[4]);

// Volume (mm^3) by 4 x 4 x 4 Gauss-Legendre points (exact for the tricubic
// map's Jacobian determinant up to degree 7 per direction: the determinant of
// a tricubic map has degree 8 in each variable, so this is an estimate with
// error far below the elements' own; the tests compare with analytic volumes).
double tricubicVolume(const ElementNodes& nodes);

}  // namespace bf
