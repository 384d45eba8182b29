// libFuzzer target: the NIfTI readers (intensities, masks, labels) on arbitrary bytes, through niftiio
// (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz_input_file.h"
#include "io/nifti_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = bf::fuzz::writeInput(data, size, ".nii");
  (void)bf::io::readScalarVolume(path);
  (void)bf::io::readMaskVolume(path);
  (void)bf::io::readLabelVolume(path);
  return 0;
}
