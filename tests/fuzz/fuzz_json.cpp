// libFuzzer target: core/json.h on arbitrary text (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)bf::parseJson(text);
  return 0;
}
