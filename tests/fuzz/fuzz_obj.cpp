// libFuzzer target: the OBJ reader on arbitrary text (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/obj_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)bf::io::parseObj(std::string(reinterpret_cast<const char*>(data), size), "fuzz.obj");
  return 0;
}
