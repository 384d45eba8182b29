// Shape metrics from principal curvatures (thesis Chapter III-C): Gaussian
// curvature K = k1 k2, mean curvature H = (k1 + k2) / 2, and Koenderink &
// van Doorn's curvedness R = sqrt((k1^2 + k2^2) / 2) and shape index
// S = (2/pi) atan((k1 + k2) / (k1 - k2)), k1 >= k2 (J. J. Koenderink and
// A. J. van Doorn 1992, "Surface shape and curvature scales", Image and Vision
// Computing 10(8)).
//
// Signs follow features/principal_curvatures.h (outward normal, convex
// positive): a cap (protrusion, gyral crown) has S = +1, a ridge +1/2, a
// symmetric saddle 0, a rut -1/2, a cup (depression, sulcal fundus) -1; the
// thesis's Figure 40 colours S > 0 as protrusions (published formulas differ
// in the sign by their choice of normal; this is the one fixed here).  Umbilics
// (k1 = k2) get S = +-1 by the sign of the curvature, planar points S = 0.
#pragma once

#include <vector>

namespace bf {

struct ShapeMetrics {
  std::vector<double> mean;        // #V, H (1/mm)
  std::vector<double> gauss;       // #V, K (1/mm^2)
  std::vector<double> curvedness;  // #V, R (1/mm), >= 0
  std::vector<double> shapeIndex;  // #V, S in [-1, 1]
};

// k1, k2: #V each, k1 >= k2.
ShapeMetrics shapeMetrics(const std::vector<double>& k1, const std::vector<double>& k2);

// The scalar forms.
double shapeIndexOf(double k1, double k2);
double curvednessOf(double k1, double k2);

}  // namespace bf
