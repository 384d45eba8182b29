// Points to locate, as CSV: a header line `x,y,z` and one line of three
// numbers (world mm) per point (RFC 4180 without quoting; blank lines and a
// final newline allowed).  The input of `brainforest locate`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"

namespace bf {

// Messages: "PATH: line N: problem" (N from 1, the header being line 1).
Result<std::vector<Eigen::Vector3d>> parsePointsCsv(std::string_view text, const std::string& path);

}  // namespace bf
