// The element structure of a GIFTI file, checked before libgiftiio sees it.
// libgiftiio's expat callbacks keep a stack of states that an element GIFTI
// does not define, or a close tag that does not match, drives below its
// bottom (a crash found by tests/fuzz/fuzz_gifti): such files are refused
// here with the line and the element.  Only the structure is checked — the
// element names of GIFTI 1.0 (Harwell et al., "GIFTI: Geometry Data Format
// for Exchange of Surface-Based Brain Mapping Data", 2011), each inside the
// element the format puts it in (a second fuzzer crash: <Data> outside any
// <DataArray>), each close tag matching its open tag, one root GIFTI — not
// attributes or data.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"

namespace bf::io {

// What the check read on the way: the label table's colours, in file order (libgiftiio's own colour
// array cannot be trusted to have one entry per label it counts, another fuzzer finding).
struct GiftiStructure {
  int labels = 0;                                // <Label> elements
  bool labelColours = false;                     // every label gives Red, Green, Blue, Alpha
  std::vector<std::array<float, 4>> colours;     // per label when labelColours
};

// `path` names the file in the message: "PATH: line L: problem".
[[nodiscard]] Result<GiftiStructure> checkGiftiStructure(std::string_view xml, const std::string& path);

}  // namespace bf::io
