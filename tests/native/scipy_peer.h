// Test helper: run tests/peers/scipy_spline_reference.py (Debian's scipy,
// i.e. Dierckx's FITPACK) on a list of cases and return its answers.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/json.h"
#include "io/file_io.h"

namespace bf::test {

inline std::string scratchDir() {
  std::string dir = BF_TEST_TMP;
  (void)bf::io::makeDirectories(dir);
  return dir;
}

// Returns the answers, or a Json null (with the reason in *error) when the peer fails.
inline Json runScipyReference(const Json& cases, const std::string& name, std::string* error) {
  const std::string dir = scratchDir();
  const std::string in = dir + "/" + name + ".request.json", out = dir + "/" + name + ".answer.json";
  if (Status s = bf::io::writeFileAtomic(in, cases.dump()); !s) {
    *error = s.message();
    return Json();
  }
  const std::string cmd = std::string("/usr/bin/python3 ") + BF_SOURCE_DIR +
                          "/tests/peers/scipy_spline_reference.py " + in + " " + out;
  if (std::system(cmd.c_str()) != 0) {
    *error = "peer failed: " + cmd;
    return Json();
  }
  auto text = bf::io::readTextFile(out);
  if (!text) {
    *error = text.message();
    return Json();
  }
  auto json = parseJson(*text);
  if (!json) {
    *error = json.message();
    return Json();
  }
  return *json;
}

inline std::vector<double> numbers(const Json& j) {
  std::vector<double> v;
  for (const Json& e : j.asArray()) v.push_back(e.asNumber());
  return v;
}

// Deterministic noise in [-1, 1] (a linear congruential generator), so that
// test data never depend on the platform's random library.
class TestNoise {
 public:
  explicit TestNoise(unsigned seed) : state_(seed * 2654435761u + 12345u) {}
  double next() {
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state_ >> 11) / 4503599627370496.0 - 1.0;
  }

 private:
  unsigned long long state_;
};

}  // namespace bf::test
