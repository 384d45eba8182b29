// libFuzzer target: neurons/swc.h (template cells and drawer files) on arbitrary text; what parses is written
// and read back, which must give the same text (the exact round trip).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "neurons/swc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)bf::parseSwcCell(text, "CELL.swc");
  auto file = bf::parseSwc(text, "DRAWER.swc");
  if (file) {
    const std::string once = bf::writeSwc(*file);
    auto back = bf::parseSwc(once, "DRAWER.swc");
    if (!back || bf::writeSwc(*back) != once) std::abort();
    for (const auto& c : file->cells) (void)bf::cableLength(c);
  }
  return 0;
}
