// libFuzzer target: neurons/ntscable_cell.h (ntscable's NEURON hoc, `build`'s demo cell) on arbitrary text;
// what parses must be a valid SWC template cell, written and read back.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "neurons/ntscable_cell.h"
#include "neurons/swc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto cell = bf::parseNtscableCell(text, "CELL.nrn", "dendrite_1");
  if (cell && !bf::parseSwcCell(bf::writeSwc(*cell), "CELL.swc")) std::abort();
  return 0;
}
