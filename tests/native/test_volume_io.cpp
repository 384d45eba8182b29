// NIfTI reading and writing through niftiio: round trips with oblique and
// flipped affines, datatypes and scaling, and one clear error per bad file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "core/json.h"
#include "io/nifti_io.h"
#include "synthetic_volumes.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

TEST(NiftiIo, MaskRoundTripKeepsGridAffineAndVoxels) {
  const fs::path dir = test::scratchDir("nifti_round_trip");
  MaskVolume m = test::makeSphereMask(4, 0.5, Eigen::Vector3d(1, 2, 3), test::obliqueRotation());
  for (const char* name : {"ball.nii.gz", "ball.nii"}) {
    const std::string path = (dir / name).string();
    ASSERT_TRUE(io::writeMaskVolume(path, m).isOk());
    auto back = io::readMaskVolume(path);
    ASSERT_TRUE(back.isOk()) << back.message();
    EXPECT_EQ(back->dims, m.dims);
    EXPECT_EQ(back->data, m.data);
    EXPECT_LT((back->voxelToWorld - m.voxelToWorld).cwiseAbs().maxCoeff(), 1e-5);  // float32 in the header
  }
  // A tiny, all-empty compressed volume is still a valid file.
  MaskVolume tiny({6, 6, 6}, Eigen::Matrix4d::Identity(), 0);
  ASSERT_TRUE(io::writeMaskVolume((dir / "tiny.nii.gz").string(), tiny).isOk());
  EXPECT_TRUE(io::readMaskVolume((dir / "tiny.nii.gz").string()).isOk());
}

TEST(NiftiIo, ScalarAndLabelVolumesKeepValues) {
  const fs::path dir = test::scratchDir("nifti_values");
  ScalarVolume s({5, 4, 3}, Eigen::Matrix4d::Identity(), 0.0f);
  for (size_t i = 0; i < s.size(); ++i) s.data[i] = 0.25f * static_cast<float>(i) - 3.0f;
  ASSERT_TRUE(io::writeScalarVolume((dir / "s.nii.gz").string(), s).isOk());
  auto sb = io::readScalarVolume((dir / "s.nii.gz").string());
  ASSERT_TRUE(sb.isOk());
  EXPECT_EQ(sb->data, s.data);
  LabelVolume l({5, 4, 3}, Eigen::Matrix4d::Identity(), 0);
  for (size_t i = 0; i < l.size(); ++i) l.data[i] = static_cast<int32_t>(i * 37 % 117);
  ASSERT_TRUE(io::writeLabelVolume((dir / "l.nii").string(), l).isOk());
  auto lb = io::readLabelVolume((dir / "l.nii").string());
  ASSERT_TRUE(lb.isOk());
  EXPECT_EQ(lb->data, l.data);
}

TEST(NiftiIo, BadFilesGiveOneClearMessage) {
  const fs::path dir = test::scratchDir("nifti_bad");
  auto missing = io::readScalarVolume((dir / "missing.nii.gz").string());
  EXPECT_EQ(missing.message(), (dir / "missing.nii.gz").string() + ": no such file");
  std::ofstream((dir / "text.nii")) << "this is not a NIfTI file, just some text long enough to have a header";
  auto text = io::readScalarVolume((dir / "text.nii").string());
  EXPECT_NE(text.message().find("not a NIfTI-1 file"), std::string::npos) << text.message();
  // A valid file cut short: header intact, voxel data missing.
  MaskVolume m = test::makeSphereMask(4, 0.5, Eigen::Vector3d::Zero());
  ASSERT_TRUE(io::writeMaskVolume((dir / "full.nii").string(), m).isOk());
  fs::copy_file(dir / "full.nii", dir / "cut.nii");
  fs::resize_file(dir / "cut.nii", 400);
  auto cut = io::readMaskVolume((dir / "cut.nii").string());
  EXPECT_FALSE(cut.isOk());
  EXPECT_NE(cut.message().find("cut.nii"), std::string::npos) << cut.message();
  EXPECT_FALSE(io::readMaskVolume(dir.string()).isOk());  // a directory
  // Writing where no directory exists fails without leaving a temporary file.
  EXPECT_FALSE(io::writeMaskVolume((dir / "no/such/dir/x.nii.gz").string(), m).isOk());
}

// Found by tests/fuzz/fuzz_nifti: a header whose dimensions claim over a gigabyte made the reader
// allocate it before reading a byte.  Uncompressed: refused from the file size; compressed: read in
// chunks, so only what the file holds is allocated, and refused as truncated.
TEST(NiftiIo, AHeaderClaimingGigabytesIsRefusedNotAllocated) {
  const fs::path dir = test::scratchDir("nifti_huge_header");
  MaskVolume m({4, 4, 4}, Eigen::Matrix4d::Identity(), 1);
  ASSERT_TRUE(io::writeMaskVolume((dir / "small.nii").string(), m).isOk());
  std::string bytes = test::slurp(dir / "small.nii");
  ASSERT_GT(bytes.size(), 48u);
  for (int d = 1; d <= 3; ++d) {  // dim[1..3] (int16 at byte 40 + 2d): 2000^3 voxels of 1 byte
    const int16_t n = 2000;
    std::memcpy(&bytes[40 + 2 * d], &n, 2);
  }
  std::ofstream(dir / "huge.nii", std::ios::binary) << bytes;
  auto r = io::readMaskVolume((dir / "huge.nii").string());
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.message(), (dir / "huge.nii").string() +
                             ": truncated: the header's dimensions need 8000000000 bytes of voxel data, the file holds 64");
  ASSERT_EQ(std::system(("gzip -kf '" + (dir / "huge.nii").string() + "'").c_str()), 0);
  auto gz = io::readMaskVolume((dir / "huge.nii.gz").string());
  ASSERT_FALSE(gz.isOk());
  EXPECT_EQ(gz.message(), (dir / "huge.nii.gz").string() + ": truncated: 64 of 8000000000 bytes of voxel data");
}

// Found by tests/fuzz/fuzz_nifti (UBSan): a stored value outside the output type's range was converted
// anyway (undefined behaviour); it is refused with the voxel.
TEST(NiftiIo, AValueOutsideTheTypesRangeIsRefusedWithItsVoxel) {
  const fs::path dir = test::scratchDir("nifti_out_of_range");
  ScalarVolume s({3, 2, 2}, Eigen::Matrix4d::Identity(), 1.0f);
  s.at(2, 1, 1) = 4294967296.0f;  // 2^32, exact in float32
  ASSERT_TRUE(io::writeScalarVolume((dir / "big.nii").string(), s).isOk());
  auto labels = io::readLabelVolume((dir / "big.nii").string());
  ASSERT_FALSE(labels.isOk());
  EXPECT_EQ(labels.message(), (dir / "big.nii").string() + ": voxel (2, 1, 1) holds 4294967296, outside the 32-bit "
                                                            "label range");
  EXPECT_TRUE(io::readScalarVolume((dir / "big.nii").string()).isOk());  // a float holds it
  EXPECT_TRUE(io::readMaskVolume((dir / "big.nii").string()).isOk());    // nonzero is inside
}

TEST(InspectCli, SummarizesANiftiVolume) {
  const fs::path dir = test::scratchDir("inspect_volume");
  MaskVolume m = test::makeSphereMask(4, 0.5, Eigen::Vector3d(1, 2, 3));
  int64_t inside = 0;
  for (auto v : m.data) inside += v;
  ASSERT_TRUE(io::writeMaskVolume((dir / "ball.nii.gz").string(), m).isOk());
  test::CliRun r = test::runCli("inspect '" + (dir / "ball.nii.gz").string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = parseJson(r.out);
  ASSERT_TRUE(j.isOk()) << r.out;
  EXPECT_EQ(j->find("kind")->asString(), "volume");
  EXPECT_EQ(j->find("nonzero_voxels")->asNumber(), inside);
  EXPECT_NEAR(j->find("nonzero_volume_ml")->asNumber() * 1000, 4.0 / 3 * 3.14159265 * 64, 0.06 * 4.0 / 3 * 3.14159265 * 64);
  EXPECT_EQ((*j->find("dims"))[0].asNumber(), m.dims[0]);
  test::CliRun bad = test::runCli("inspect '" + (dir / "none.nii.gz").string() + "'", dir);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("none.nii.gz: no such file"), std::string::npos) << bad.err;
}

TEST(SegmentCli, BadArgumentsAndInputsExitNonZeroWithOneMessage) {
  const fs::path dir = test::scratchDir("segment_cli");
  struct Case {
    std::string args, expect;
  };
  const std::string out = " --out '" + (dir / "seg").string() + "'";
  const Case cases[] = {
      {"segment --hemisphere middle" + out, "--hemisphere must be left or right"},
      {"segment --t1 '" + (dir / "none.nii.gz").string() + "'" + out, "none.nii.gz: no such file"},
      {"segment --atlas-shift 1,2" + out, "--atlas-shift must be DX,DY,DZ"},
      {"segment --bogus 1" + out, "unknown option --bogus"},
      {"segment", "--out DIR is required"},
      {"build --spacing -1 --out '" + (dir / "b").string() + "'", "--spacing must be a number > 0"},
  };
  for (const auto& c : cases) {
    test::CliRun r = test::runCli(c.args, dir);
    EXPECT_EQ(r.code, 1) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_FALSE(fs::exists(dir / "seg" / "segment.json")) << c.args;
  }
  test::CliRun help = test::runCli("segment --help", dir);
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: brainforest segment"), std::string::npos);
}

}  // namespace
}  // namespace bf
