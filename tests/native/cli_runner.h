// Running the `brainforest` program from tests: exit code, stdout, stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

// AddressSanitizer reserves terabytes of shadow address space at start: under it `ulimit -v` cannot cap a
// program, so the tests that cap memory that way do not (BF_UNDER_ASAN).
#if defined(__SANITIZE_ADDRESS__)
#define BF_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BF_UNDER_ASAN 1
#endif
#endif

namespace bf::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `brainforest ARGS` (ARGS already shell-quoted) with output captured in `dir`; `prefix` is shell text run
// before it in the same shell (e.g. "ulimit -v 300000; ").
inline CliRun runCli(const std::string& args, const std::filesystem::path& dir, const std::string& prefix = "") {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = prefix + "'" + BF_CLI + "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  CliRun r;
  const int status = std::system(cmd.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// A fresh, empty scratch directory under the build tree.
// A fresh folder under the build's test tmp.  ctest runs each test in its own
// process, two at a time: a folder shared by the tests of one file (a stage
// run cached in a static) would be emptied by one process while the other
// writes it, so the folder is also named after the test that asks for it.
inline std::filesystem::path scratchDir(const std::string& name) {
  std::string folder = name;
  if (const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info())
    folder += std::string(".") + t->test_suite_name() + "." + t->name();
  auto d = std::filesystem::path(BF_TEST_TMP) / folder;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace bf::test
