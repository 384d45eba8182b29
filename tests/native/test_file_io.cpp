// io/file_io.h: removeIfPresent, which `brainforest build` uses so that a surface failing its
// guarantees leaves no output of an earlier run behind (native/cli/build_command.cpp).  Checked
// here at unit level: the whole pipeline is test_build_colin27.cpp's and takes minutes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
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

TEST(FileIo, RemoveStaleTemporariesTakesOnlyAKilledRunsLeftovers) {
  // What SIGKILL can leave under out/: a writer's temporary (tempPathFor's name, as niftiio writes it), a
  // drawer tree's partial and old folders, a stage writer's partial folder.  Nothing else may go.
  const fs::path dir = freshDir("file_io_stale");
  ASSERT_TRUE(makeDirectories((dir / "segment").string()));
  ASSERT_TRUE(makeDirectories((dir / "anatomy/.anatomy-partial").string()));
  ASSERT_TRUE(makeDirectories((dir / ".drawers.partial4242/lobe").string()));
  ASSERT_TRUE(makeDirectories((dir / ".drawers.old4242").string()));
  const std::vector<fs::path> kept = {dir / "segment/pial.nii.gz", dir / ".keep", dir / ".tmpfiles",
                                      dir / ".config.old", dir / "anatomy/notes-partial", dir / "x.tmp12"};
  for (const fs::path& f : kept) ASSERT_TRUE(writeFileAtomic(f.string(), "keep"));
  // (after them: writing segment/pial.nii.gz goes through the very temporary name made below)
  const std::string temp = tempPathFor((dir / "segment/pial.nii.gz").string());
  EXPECT_EQ(fs::path(temp).filename().string().rfind(".pial.nii.gz.tmp", 0), 0u) << temp;
  for (const fs::path& f : {fs::path(temp), dir / "segment/.segment.json.tmp17.json", dir / ".pial.glb.tmp9",
                            dir / "anatomy/.anatomy-partial/anatomy.json", dir / ".drawers.partial4242/lobe/x.swc"})
    ASSERT_TRUE(writeFileAtomic(f.string(), "partial"));
  const std::vector<std::string> removed = removeStaleTemporaries(dir.string());
  std::string listed;
  for (const std::string& r : removed) listed += r + "\n";
  EXPECT_EQ(removed.size(), 6u) << listed;
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(dir / "anatomy/.anatomy-partial"));
  EXPECT_FALSE(fs::exists(dir / ".drawers.partial4242"));
  EXPECT_FALSE(fs::exists(dir / ".drawers.old4242"));
  for (const fs::path& f : kept) EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_TRUE(removeStaleTemporaries((dir / "missing").string()).empty());
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(FileIo, StagedFilesReplaceTheirOldVersionsOnlyOnCommit) {
  const fs::path dir = freshDir("staged");
  ASSERT_TRUE(writeFileAtomic(fs::path(dir / "a.json").string(), "old a"));
  ASSERT_TRUE(writeFileAtomic(fs::path(dir / "other.txt").string(), "not ours"));
  {
    // Abandoned before commit (a failed stage): the old files stay, the partial folder goes.
    auto staged = StagedFiles::open(dir.string(), "stage");
    ASSERT_TRUE(staged) << staged.message();
    ASSERT_TRUE(writeFileAtomic(fs::path(staged->path("a.json")).string(), "new a"));
    EXPECT_TRUE(fs::exists(dir / ".stage-partial" / "a.json"));
  }
  EXPECT_EQ(readAll(dir / "a.json"), "old a");
  EXPECT_FALSE(fs::exists(dir / ".stage-partial"));
  {
    auto staged = StagedFiles::open(dir.string(), "stage");
    ASSERT_TRUE(staged) << staged.message();
    ASSERT_TRUE(writeFileAtomic(fs::path(staged->path("a.json")).string(), "new a"));
    ASSERT_TRUE(writeFileAtomic(fs::path(staged->path("b.bin")).string(), "new b"));
    EXPECT_EQ(readAll(dir / "a.json"), "old a");  // nothing moved before commit
    EXPECT_TRUE(staged->commit());
  }
  EXPECT_EQ(readAll(dir / "a.json"), "new a");
  EXPECT_EQ(readAll(dir / "b.bin"), "new b");
  EXPECT_EQ(readAll(dir / "other.txt"), "not ours");
  EXPECT_FALSE(fs::exists(dir / ".stage-partial"));
}

TEST(FileIo, StagedFilesNameTheFileThatCannotBeMoved) {
  const fs::path dir = freshDir("staged-fail");
  auto staged = StagedFiles::open(dir.string(), "stage");
  ASSERT_TRUE(staged) << staged.message();
  staged->path("never-written.json");  // asked for, not written: the rename fails
  const Status s = staged->commit();
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("never-written.json: cannot move into place"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace bf::io
