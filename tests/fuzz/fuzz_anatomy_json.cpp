// libFuzzer target: anatomy/anatomy_json.h on arbitrary text (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "anatomy/anatomy_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)bf::parseAnatomyJson(text);
  return 0;
}
