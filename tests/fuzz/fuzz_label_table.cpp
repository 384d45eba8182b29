// libFuzzer target: volume/label_table.h on arbitrary text (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "volume/label_table.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)bf::parseLabelTable(text);
  return 0;
}
