// libFuzzer target: elements/model_files.h (model.json + model.geometry.bin, read by `locate`, `inspect`
// and the WASM core) on arbitrary bytes: the JSON up to the first NUL byte, the geometry after it; what
// it accepts is handed to point location (elements/point_location.h) once.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "elements/model_files.h"
#include "elements/point_location.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const size_t nul = all.find('\0');
  const std::string_view json = all.substr(0, nul), geometry = nul == std::string_view::npos ? std::string_view() : all.substr(nul + 1);
  auto model = bf::parseModel(json, "model.json", geometry, "model.geometry.bin");
  if (!model || model->elements.size() > 4096) return 0;
  const bf::PointLocator locator(*model);
  if (!model->nodes.empty()) (void)locator.locate(model->nodes.front());
  return 0;
}
