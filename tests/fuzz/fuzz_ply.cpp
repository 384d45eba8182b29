// libFuzzer target: the PLY reader (ASCII and binary) on arbitrary bytes (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/ply_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)bf::io::parsePly(std::string(reinterpret_cast<const char*>(data), size), "fuzz.ply");
  return 0;
}
