// Contour stack format v1 (docs/formats.md, docs/schemas/contours.schema.json):
// reading with full validation, writing, and the `inspect` summary.
#pragma once

#include <string>
#include <string_view>

#include "contours/contour_stack.h"
#include "core/json.h"
#include "core/result.h"

namespace bf {

// Parse and validate a contour stack.  Rejects, with one message naming the
// section and contour index and the problem: not JSON, wrong format or
// version, missing keys, non-finite numbers, fewer than 3 distinct points, a
// self-intersecting contour, contours of one section that intersect,
// non-increasing offsets, a frame that is not orthonormal/right-handed.
// Unknown keys are ignored.  The result is normalized: nesting (depth,
// parent) computed by even-odd containment, outer boundaries CCW, holes CW.
// Streaming: no Json tree of the text is built, so memory is the text plus the
// stack (no size limit); the messages are those of a parseJson-based reader.
Result<ContourStack> parseContourStack(std::string_view text);

// Write format v1 (pretty-printed JSON).
std::string writeContourStack(const ContourStack& stack);

// {"kind": "contours", "name", "sections", "contours", "points",
//  "bbox": [[min xyz], [max xyz]] (world mm), "max_nesting_depth"}
Json summarizeContourStack(const ContourStack& stack);

}  // namespace bf
