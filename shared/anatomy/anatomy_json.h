// anatomy.json, the hierarchy and lines of the anatomy stage (docs/formats.md
// "Gyral anatomy"): writing a GyralAnatomy as the documented keys, and reading
// one back with every check the macro-element stage relies on, so that it can
// index gyri and lobes by id without checking again.
//
// The per-vertex data (labels, column ends) is not part of the JSON: it lives
// in the GIFTI files beside it, and the parsed struct leaves those arrays empty.
#pragma once

#include <string>
#include <string_view>

#include "anatomy/gyral_anatomy.h"
#include "core/json.h"
#include "core/result.h"

namespace bf {

// The document: format, version, hemisphere ("left" or "right"), lobes, gyri,
// sulcal_boundaries, non_neocortex, then the members of `extra` (an object:
// "nesting", "report") in their order; a member of `extra` named like one of
// the documented keys before it is left out.  Numbers are written so that they
// read back to the same double; a non-finite one is written as null, which
// parseAnatomyJson rejects, so a writer should re-read what it writes.
Json anatomyJson(const GyralAnatomy& anatomy, const std::string& hemisphere, const Json& extra);

// Reads and validates anatomy.json.  Checks: format "brainforest-anatomy",
// version 1, hemisphere left or right; lobes and gyri non-empty with ids 1..L
// and 1..G, each once (the result is sorted by id, so lobes[id - 1] and
// gyri[id - 1]); each lobe named after a neocortical AAL lobe group (frontal,
// insula, limbic, occipital, parietal, temporal; Lobe::group is restored from
// the name), with a non-empty list of existing gyri; every gyrus in exactly one
// lobe's list, the lobe its "lobe" names, whose group is the thousands digit of
// its atlas_code; neighbours existing, ascending, not the gyrus itself, and
// symmetric; one sulcal boundary per neighbouring pair and none for another
// pair, with gyri [a, b], a < b; polylines of finite [x, y, z] triples (empty
// allowed); areas and lengths finite and >= 0.  The error is one line naming
// the place: "gyri[3].neighbours[1]: gyrus 57 does not exist"; a syntax error
// reads "line L, column C: problem".  Keys not documented are ignored.
Result<GyralAnatomy> parseAnatomyJson(std::string_view text);
// The same checks on a document already parsed (inspect reads other keys of it too).
Result<GyralAnatomy> anatomyFromJson(const Json& document);

}  // namespace bf
