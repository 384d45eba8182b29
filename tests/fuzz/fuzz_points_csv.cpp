// libFuzzer target: elements/points_csv.h (the points of `brainforest locate`) on arbitrary text.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "elements/points_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)bf::parsePointsCsv(text, "POINTS.csv");
  return 0;
}
