// Wall-clock timings kept out of the files a run writes, so that the same
// input gives the same bytes (issue 19): every report names its seconds
// `*_s` (a number, or an object of steps) or `seconds`; the files carry the
// report without them, the commands print them in their stdout summaries,
// and `brainforest build` writes the whole tree of them to DIR/timings.json,
// the run's log (the one file that differs between runs).
#pragma once

#include <string_view>

#include "core/json.h"

namespace bf {

// Whether `key` names wall-clock seconds.
bool isTimingKey(std::string_view key);

// `report` without its timing members, at every depth.
Json withoutTimings(const Json& report);

// Only the timing members of `report` (and the objects and arrays leading to them); null if none.
Json timingsOf(const Json& report);

}  // namespace bf
