// Does a gyral border run along a sulcal fundus?  A fundus is a valley
// bottom of the sulcal depth: from a point on it the depth falls on both
// sides, into both gyri.  Where two gyri meet without a fold between them
// (a pole, a plain) the watershed's meeting line is arbitrary and the atlas
// border is kept instead; this test tells the two cases apart and measures
// how far a fundus border lies from the deepest line across the fold.
#pragma once

#include <vector>

#include "anatomy/label_borders.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {

struct FundusOptions {
  double radiusMm = 10;   // how far into each gyrus the shallower ground is looked for (geodesic)
  double minRiseMm = 2.5;    // the depth must fall by at least this into both gyri
  double minFraction = 0.6;  // of the border's vertices, for the border to be on a fundus
  double deepestRadiusMm = 3;  // neighbourhood searched for the deepest point across the fold
  int maxSamples = 60;         // border vertices tested, evenly spaced (a border has up to 10^4)
};

struct FundusVerdict {
  bool onFundus = false;
  double fraction = 0;        // of the sampled border vertices that are valley bottoms
  double medianRiseMm = 0;    // median over samples of min(depth(v) - shallowest depth of each gyrus near v)
  // Distance across the border (perpendicular to it, in the tangent plane) from each sampled border vertex to
  // the deepest vertex within deepestRadiusMm: how far the border is off the deepest line.
  std::vector<double> deepestOffsetMm;
};

// positions: the geometry to measure on (the smoothed copy the depth was measured on); labels: the gyri.
FundusVerdict fundusVerdict(const MeshAdjacency& adjacency, const std::vector<Eigen::Vector3d>& positions,
                            const std::vector<int>& labels, const std::vector<double>& depth,
                            const LabelBorder& border, const FundusOptions& options = {});

}  // namespace bf
