// B-spline basis functions on a knot vector (FITPACK layout: t[0..n-1],
// degree k, n-k-1 basis functions N_0..N_{n-k-2}).
// Cox-de Boor recurrence for values, its differentiated form for derivatives
// of any order, and Boehm's knot insertion (de Boor, "A Practical Guide to
// Splines", 1978; Dierckx 1993 ch. 1; thesis Chapter IV-B).
#pragma once

#include <vector>

namespace bf {

// Index l of the knot interval t[l] <= x < t[l+1] with k <= l <= n-k-2,
// clamping x to the domain [t[k], t[n-k-1]] (the right end belongs to the
// last interval).  `hint` is a starting guess (e.g. the previous result).
int findKnotSpan(const std::vector<double>& t, int k, double x, int hint = -1);

// The k+1 B-splines N_{l-k..l} that may be nonzero at x (t[l] <= x < t[l+1]),
// written to h[0..k].  Zero-length knot intervals contribute nothing.
void evaluateBasis(const std::vector<double>& t, int k, double x, int l, double* h);

// Derivatives 0..order of the k+1 B-splines N_{l-k..l} at x:
// out[r*(k+1) + i] = d^r/dx^r N_{l-k+i}(x), r = 0..order (orders above k are 0).
void evaluateBasisDerivatives(const std::vector<double>& t, int k, double x, int l, int order, double* out);

// Insert knot x once into a spline of degree k with knots t and coefficients
// c (dim numbers each, point-major), keeping the function unchanged (Boehm).
// Requires t[k] <= x <= t[n-k-1].
void insertKnot(std::vector<double>& t, std::vector<double>& c, int k, int dim, double x);

}  // namespace bf
