// Readers of the fitters' input files (docs/formats.md): GRID.json (a data
// grid for fit-surface) and PTS.json (a point sequence for fit-curve).  Every
// rejection names the file, the key (and index) and the problem.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"

namespace bf {

struct GridFitInput {
  std::vector<double> u, v;    // strictly increasing is the fitter's check
  std::vector<double> values;  // u.size() * v.size() * dim, u-major
  int dim = 0;
  bool periodicU = false, periodicV = false;
};

struct CurveFitInput {
  std::vector<double> t;       // empty: not in the file
  std::vector<double> values;  // points * dim
  int dim = 0;
  size_t points = 0;
};

// `path` names the file in messages only.
Result<GridFitInput> parseGridJson(std::string_view text, const std::string& path);
Result<CurveFitInput> parsePointsJson(std::string_view text, const std::string& path);

}  // namespace bf
