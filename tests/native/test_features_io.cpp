// Mesh I/O of the feature stage (native/io/ply_io.cpp, obj_io.cpp,
// gifti_io.cpp, mesh_reader.cpp): hand-written files in each format,
// write/read round trips, and the message of each kind of bad input.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "cli_runner.h"
#include "io/gifti_io.h"
#include "io/mesh_reader.h"
#include "io/obj_io.h"
#include "io/ply_io.h"

namespace {

using namespace bf;

std::string write(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

void expectError(const Result<TriangleMesh>& r, const std::string& part) {
  ASSERT_FALSE(r) << "expected an error containing: " << part;
  EXPECT_NE(r.message().find(part), std::string::npos) << r.message();
}

const char* kAsciiPly =
    "ply\nformat ascii 1.0\ncomment a unit square and a triangle\nelement vertex 5\nproperty float x\n"
    "property float y\nproperty double z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
    "end_header\n0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0.5 0.5 1 7\n4 0 1 2 3\n3 0 1 4\n";

TEST(FeatureIo, ReadsAsciiPlyAndSplitsPolygons) {
  const auto dir = test::scratchDir("feature_io_ascii");
  auto m = io::readMesh(write(dir / "a.ply", kAsciiPly));
  ASSERT_TRUE(m) << m.message();
  ASSERT_EQ(m->vertices.size(), 5u);
  ASSERT_EQ(m->triangles.size(), 3u);  // the quad becomes a fan of 2
  EXPECT_EQ(m->triangles[1], (std::array<int, 3>{0, 2, 3}));
  EXPECT_DOUBLE_EQ(m->vertices[4].z(), 1.0);
}

TEST(FeatureIo, BinaryPlyRoundTripWithVertexData) {
  const auto dir = test::scratchDir("feature_io_binary");
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1.5, 0, 0}, {0, 2.25, 0}, {0, 0, -3}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::string path = (dir / "b.ply").string();
  ASSERT_TRUE(io::writePlyWithVertexData(path, mesh, {{"k1", {1, 2, 3, 4}}, {"region", {0, 1, 2, 3}, true}}));
  const std::string bytes = test::slurp(path);
  EXPECT_NE(bytes.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(bytes.find("property float k1\nproperty int region\n"), std::string::npos);
  auto back = io::readMesh(path);
  ASSERT_TRUE(back) << back.message();
  ASSERT_EQ(back->vertices.size(), 4u);
  EXPECT_EQ(back->triangles, mesh.triangles);
  for (size_t v = 0; v < 4; ++v) EXPECT_EQ(back->vertices[v], mesh.vertices[v]);  // exact in float
  EXPECT_FALSE(io::writePlyWithVertexData(path, mesh, {{"k1", {1, 2}}}));
}

TEST(FeatureIo, BadPlyInputsNameThePlaceAndProblem) {
  const auto dir = test::scratchDir("feature_io_bad_ply");
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expectError(io::readMesh(write(dir / "1.ply", "PLY\n")), "1.ply: line 1: not a PLY file");
  expectError(io::readMesh(write(dir / "2.ply", "ply\nformat binary_big_endian 1.0\nend_header\n")),
              "2.ply: line 2: binary_big_endian PLY is not supported");
  expectError(io::readMesh(write(dir / "3.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n")),
              "3.ply: line 13: face 0: vertex index 9 out of range (3 vertices)");
  expectError(io::readMesh(write(dir / "4.ply", header + "0 0 0\n1 0 0\n")), "unexpected end of file in vertex 2");
  expectError(io::readMesh(write(dir / "5.ply", header + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n")),
              "5.ply: line 11 (vertex 1): expected a number for property y");
  expectError(io::readMesh(write(dir / "6.ply", header + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n")),
              "line 11: vertex 1: non-finite coordinate");
  expectError(io::readMesh(write(dir / "7.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nend_header\n")),
              "element \"vertex\" lacks property x, y or z");
  expectError(io::readMesh(write(dir / "8.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n")), "face 0: repeats vertex");
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  binary += std::string(3 * 12, '\0') + std::string("\x03\x00\x00", 3);
  expectError(io::readMesh(write(dir / "9.ply", binary)), "9.ply: unexpected end of file in face 0");
  expectError(io::readMesh((dir / "missing.ply").string()), "missing.ply: cannot open");
  expectError(io::readMesh(write(dir / "x.stl", "solid")), "x.stl: unknown mesh format");
  // Found by tests/fuzz/fuzz_ply: a second "vertex" element with fewer properties made the reader index
  // past the values of a vertex (heap overflow); and a header's count reserved that many vertices.
  expectError(io::readMesh(write(dir / "10.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                                                 "property float y\nproperty float z\nelement vertex 1\n"
                                                 "property float z\nend_header\n0\n")),
              "10.ply: line 7: element \"vertex\" declared twice");
  expectError(io::readMesh(write(dir / "11.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
                                                 "property float x\nproperty float y\nproperty float z\nelement face 0\n"
                                                 "property list uchar int vertex_indices\nend_header\n")),
              "11.ply: unexpected end of file in vertex 0");
}

TEST(FeatureIo, ObjReadWrite) {
  const auto dir = test::scratchDir("feature_io_obj");
  auto m = io::readMesh(write(dir / "a.obj",
                              "# comment\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvn 0 0 1\nv 0 1 0\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -4 -3 -1\n"));
  ASSERT_TRUE(m) << m.message();
  EXPECT_EQ(m->triangles.size(), 3u);
  EXPECT_EQ(m->triangles[2], (std::array<int, 3>{0, 1, 3}));
  const std::string path = (dir / "b.obj").string();
  ASSERT_TRUE(io::writeObjMesh(path, *m));
  auto back = io::readMesh(path);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->triangles, m->triangles);
  EXPECT_EQ(back->vertices, m->vertices);
  expectError(io::readMesh(write(dir / "c.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")),
              "c.obj: line 4: face corner 7 out of range (3 vertices)");
  expectError(io::readMesh(write(dir / "d.obj", "v 0 0\n")), "d.obj: line 1: vertex needs 3 numbers");
  expectError(io::readMesh(write(dir / "e.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n")), "e.obj: line 3: face has 2 corners");
}

// An ASCII-encoded GIFTI surface written by hand (the format's XML, not our writer).
std::string asciiGifti() {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE GIFTI SYSTEM \"http://www.nitrc.org/frs/download.php/115/gifti.dtd\">\n"
         "<GIFTI Version=\"1.0\" NumberOfDataArrays=\"2\">\n"
         "<DataArray Intent=\"NIFTI_INTENT_POINTSET\" DataType=\"NIFTI_TYPE_FLOAT32\" ArrayIndexingOrder=\"RowMajorOrder\" "
         "Dimensionality=\"2\" Dim0=\"4\" Dim1=\"3\" Encoding=\"ASCII\" Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n"
         "<Data>0 0 0 1 0 0 0 1 0 0 0 1</Data>\n</DataArray>\n"
         "<DataArray Intent=\"NIFTI_INTENT_TRIANGLE\" DataType=\"NIFTI_TYPE_INT32\" ArrayIndexingOrder=\"RowMajorOrder\" "
         "Dimensionality=\"2\" Dim0=\"4\" Dim1=\"3\" Encoding=\"ASCII\" Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n"
         "<Data>0 2 1 0 1 3 0 3 2 1 2 3</Data>\n</DataArray>\n</GIFTI>\n";
}

TEST(FeatureIo, GiftiSurfaceReadAndMetricWrite) {
  const auto dir = test::scratchDir("feature_io_gifti");
  auto m = io::readMesh(write(dir / "t.surf.gii", asciiGifti()));
  ASSERT_TRUE(m) << m.message();
  EXPECT_EQ(m->vertices.size(), 4u);
  EXPECT_EQ(m->triangles[3], (std::array<int, 3>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(m->vertices[3].z(), 1.0);
  const std::string metric = (dir / "t.func.gii").string();
  ASSERT_TRUE(io::writeGiftiMetrics(metric, {{"k1", {0.5, 1, 2, 4}}, {"shape_index", {-1, 0, 0.5, 1}}}));
  // The XML names both maps; values are checked through wb_command in test_features_cli.
  const std::string xml = test::slurp(metric);
  EXPECT_NE(xml.find("NumberOfDataArrays=\"2\""), std::string::npos);
  EXPECT_NE(xml.find("<Value><![CDATA[shape_index]]></Value>"), std::string::npos) << xml.substr(0, 2000);
  EXPECT_NE(xml.find("Dim0=\"4\""), std::string::npos);
  expectError(io::readMesh(metric), "no NIFTI_INTENT_POINTSET data array");
  expectError(io::readMesh(write(dir / "bad.surf.gii", "<GIFTI")), "bad.surf.gii: line 1: tag <GIFTI is never closed by '>'");
  EXPECT_FALSE(io::writeGiftiMetrics(metric, {{"a", {1, 2}}, {"b", {1}}}));
}

}  // namespace
