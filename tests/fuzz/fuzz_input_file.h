// The fuzzer's bytes as a file, for readers that take a path (the C libraries behind GIFTI and NIfTI read
// files themselves).  One file per process, under /dev/shm when it exists (memory, not disk).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace bf::fuzz {

inline std::string writeInput(const uint8_t* data, size_t size, const char* extension) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/bf_fuzz_" + std::to_string(getpid()) + extension;
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace bf::fuzz
