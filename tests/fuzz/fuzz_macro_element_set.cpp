// libFuzzer target: elements/macro_element_set.h (macro_elements.json, the element stage's input) on
// arbitrary text, and the subdivision (nodes, welding, face adjacency) of what it accepts (bounded: a
// fuzzed knot count could ask for millions of elements, so only sets of at most 64 knot spans).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "elements/hex_subdivision.h"
#include "elements/macro_element_set.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto set = bf::parseMacroElementSet(text, "macro_elements.json");
  if (!set) return 0;
  size_t spans = 0;
  for (const auto& me : set->macroElements) spans += (me.white.knotsU.size() - 7) * (me.white.knotsV.size() - 7);
  if (spans > 64) return 0;
  (void)bf::subdivideMacroElements(*set, bf::SubdivisionOptions{});
  return 0;
}
