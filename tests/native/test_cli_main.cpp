// native/cli/main.cpp: what still throws inside a command (here std::bad_alloc, memory capped by the shell's
// ulimit) ends as one line on stderr and exit 1, not as std::terminate's abort, and leaves no output behind
// (issue 19, "errors stay values").
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

TEST(CliMain, OutOfMemoryIsOneLineAndExitOne) {
#ifdef BF_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer maps terabytes of shadow memory at start: ulimit -v cannot cap the program";
#endif
  // The default input (Colin27, Debian's mricron-data, which tools/install_deps.sh installs): segmenting it
  // needs far more than 300 MB of address space.
  ASSERT_TRUE(fs::exists("/usr/share/mricron/templates/ch2better.nii.gz")) << "mricron-data is not installed";
  const fs::path dir = test::scratchDir("cli_main_oom");
  const fs::path out = dir / "segment";
  const test::CliRun r = test::runCli("segment --out '" + out.string() + "' --quiet", dir, "ulimit -v 300000; ");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err, "brainforest: segment: out of memory\n");
  EXPECT_FALSE(fs::exists(out)) << "a partial output was left";
}

}  // namespace
}  // namespace bf
