// io/file_io.h: removeIfPresent, which `brainforest build` uses so that a surface failing its
// guarantees leaves no output of an earlier run behind (native/cli/build_command.cpp).  Checked
// here at unit level: the whole pipeline is test_build_colin27.cpp's and takes minutes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "io/file_io.h"

namespace bf::io {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(BF_TEST_TMP) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(FileIo, RemoveIfPresentRemovesTheExistingOnesAndReportsThem) {
  const fs::path dir = freshDir("file_io_remove");
  ASSERT_TRUE(makeDirectories((dir / "surfaces").string()));
  const std::string ply = (dir / "surfaces/pial.ply").string(), glb = (dir / "pial.glb").string();
  const std::string missing = (dir / "surfaces/pial.surf.gii").string(), other = (dir / "white.glb").string();
  ASSERT_TRUE(writeFileAtomic(ply, "ply\n"));
  ASSERT_TRUE(writeFileAtomic(glb, "glTF"));
  ASSERT_TRUE(writeFileAtomic(other, "glTF"));

  auto removed = removeIfPresent({ply, missing, glb});
  ASSERT_TRUE(removed.isOk()) << removed.message();
  EXPECT_EQ(*removed, (std::vector<std::string>{ply, glb}));
  EXPECT_FALSE(fs::exists(ply));
  EXPECT_FALSE(fs::exists(glb));
  EXPECT_TRUE(fs::exists(other)) << "a path not asked for stays";

  // Nothing left to remove: success, empty list.
  auto again = removeIfPresent({ply, missing, glb});
  ASSERT_TRUE(again.isOk()) << again.message();
  EXPECT_TRUE(again->empty());
}

TEST(FileIo, RemoveIfPresentFailsNamingWhatItCouldNotRemove) {
  const fs::path dir = freshDir("file_io_remove_fail");
  // A non-empty directory where a file was expected cannot be removed by remove().
  const std::string blocked = (dir / "pial.glb").string();
  ASSERT_TRUE(makeDirectories(blocked));
  ASSERT_TRUE(writeFileAtomic(blocked + "/inside", "x"));
  auto r = removeIfPresent({blocked});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find(blocked), std::string::npos) << r.message();
  EXPECT_NE(r.message().find("cannot remove"), std::string::npos) << r.message();
  EXPECT_TRUE(fs::exists(blocked + "/inside"));
}

}  // namespace
}  // namespace bf::io
