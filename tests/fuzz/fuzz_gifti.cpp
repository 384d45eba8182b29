// libFuzzer target: the three GIFTI readers (surface, metrics, labels) on arbitrary bytes, through giftiio
// (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz_input_file.h"
#include "io/gifti_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = bf::fuzz::writeInput(data, size, ".gii");
  (void)bf::io::readGiftiSurface(path);
  (void)bf::io::readGiftiMetrics(path);
  (void)bf::io::readGiftiLabels(path);
  return 0;
}
