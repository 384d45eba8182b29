// Tissue intensity classes from the data: a one-dimensional Gaussian mixture
// fitted by expectation–maximization (Dempster, Laird & Rubin 1977) to the
// histogram of brain voxel intensities, so thresholds adapt to the scan
// instead of being hard-coded for Colin27.
#pragma once

#include <vector>

#include "core/result.h"

namespace bf {

struct GaussianClass {
  double weight = 0, mean = 0, sigma = 0;
};

struct TissueMixture {
  std::vector<GaussianClass> classes;  // sorted by mean, darkest first
  int iterations = 0;
  double logLikelihood = 0;
  // Intensity between classes a and b (a darker) where their weighted
  // densities are equal: the Bayes decision boundary.
  double boundary(int a, int b) const;
};

// Fit `classes` Gaussians to the samples (weights optional).  Fails when
// there are fewer distinct values than classes.
Result<TissueMixture> fitTissueMixture(const std::vector<float>& samples, int classes, int maxIterations = 200);

}  // namespace bf
