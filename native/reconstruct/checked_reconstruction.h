// Reconstruction followed by every guarantee check (the `reconstruct` command,
// the `build` stage and the tests all go through here, so no caller can skip one).
#pragma once

#include <string>

#include "contours/contour_stack.h"
#include "core/json.h"
#include "core/result.h"
#include "reconstruct/reconstruct_from_contours.h"
#include "surfaces/surface_guarantees.h"

namespace bf {

struct CheckedReconstruction {
  ContourReconstruction reconstruction;
  SurfaceGuarantees guarantees;
  double reconstructSeconds = 0, checkSeconds = 0;  // wall; checkSeconds includes selfIntersectionSeconds
  double selfIntersectionSeconds = 0;
  // {"vertices", "triangles", "tetrahedra", "steiner_points", "internal_points", ..., "guarantees": {...}}
  Json toJson() const;
};

// Fails only when reconstruction itself fails; guarantees are reported in the
// result (guarantees.firstFailure() names the first one not met).
Result<CheckedReconstruction> reconstructAndCheck(const ContourStack& stack, const Progress& progress = {});
Result<CheckedReconstruction> reconstructAndCheck(const ContourStack& stack, const ReconstructionOptions& options,
                                                  const Progress& progress = {});

}  // namespace bf
