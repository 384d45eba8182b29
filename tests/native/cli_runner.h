// Running the `brainforest` program from tests: exit code, stdout, stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
inline std::filesystem::path scratchDir(const std::string& name) {
  auto d = std::filesystem::path(BF_TEST_TMP) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace bf::test
