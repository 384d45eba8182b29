// The GIFTI structure check that stands before libgiftiio (native/io/gifti_structure.h): the crash
// tests/fuzz/fuzz_gifti found (an element GIFTI does not define, closed by another tag: libgiftiio's
// state stack underflows), refused with its line, and the other ways a structure can be broken; files our
// writers and Connectome Workbench's layout produce pass.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "io/gifti_io.h"
#include "io/gifti_structure.h"
#include "io/mesh_writers.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

const char* kHead = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                    "<!DOCTYPE GIFTI SYSTEM \"http://gifti.projects.nitrc.org/gifti.dtd\">\n";

std::string problem(const std::string& xml) {
  auto s = io::checkGiftiStructure(xml, "f.gii");
  return s ? "" : s.message();
}

TEST(GiftiStructure, TheFuzzersCrashIsRefusedWithItsLine) {
  // Reduced from build/fuzz/findings/gifti/crash-bc7ae63d...: <DataArray renamed <La, closed by </DataArray>.
  const std::string crash = std::string(kHead) +
                            "<GIFTI Version=\"1.0\" NumberOfDataArrays=\"1\">\n"
                            "   <MetaData>\n"
                            "   </MetaData>\n"
                            "   <La ArrayIndexingOrder=\"RowMajorOrder\"\n"
                            "       Dim0=\"4\">\n"
                            "      <Data>eAFjYACBBnsgAcQNdgAJwAG9</Data>\n"
                            "   </DataArray>\n"
                            "</GIFTI>\n";
  EXPECT_EQ(problem(crash), "f.gii: line 6: element <La> is not a GIFTI 1.0 element");
  const auto dir = test::scratchDir("gifti_structure");
  const fs::path file = dir / "crash.surf.gii";
  std::ofstream(file) << crash;
  auto r = io::readGiftiSurface(file.string());
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.message(), file.string() + ": line 6: element <La> is not a GIFTI 1.0 element");
}

TEST(GiftiStructure, BrokenStructuresAreNamed) {
  const std::string head = kHead;
  EXPECT_EQ(problem(head + "<GIFTI>\n<DataArray>\n<Data></DataArray>\n</GIFTI>"),
            "f.gii: line 5: </DataArray> closes <Data>");
  EXPECT_EQ(problem(head + "<GIFTI>\n<DataArray>\n"), "f.gii: line 5: <DataArray> is never closed");
  // The second crash the fuzzer found (crash-d0ece45e...): <Data> straight inside <GIFTI>, its close tag mangled.
  EXPECT_EQ(problem(head + "<GIFTI>\n<MetaData></MetaData>\n<Data>eAFj</Data~\n</DataArray>\n</GIFTI>"),
            "f.gii: line 5: <Data> inside <GIFTI>");
  EXPECT_EQ(problem(head + "<GIFTI>\n<DataArray><Data>eAFj</Data~\n</DataArray>\n</GIFTI>"),
            "f.gii: line 4: malformed close tag </Data>");
  EXPECT_EQ(problem(head + "<GIFTI>\n<DataArray Dim0=\"a>b\"><Data/></DataArray></GIFTI>"), "");
  // The third crash (crash-7e983146...): a Name of CDATA then text.
  EXPECT_EQ(problem(head + "<GIFTI><MetaData><MD>\n<Name><![CDATA[Name]]>/</Name></MD></MetaData></GIFTI>"),
            "f.gii: line 4: <Name> mixes CDATA and text");
  // The eighth (crash-ae1a4617...): white space after the CDATA.
  EXPECT_EQ(problem(head + "<GIFTI><MetaData><MD>\n<Name><![CDATA[Name]]>\t\t</Name><Value>v</Value></MD></MetaData></GIFTI>"),
            "f.gii: line 4: <Name> mixes CDATA and text");
  EXPECT_EQ(problem(head + "<GIFTI><MetaData><MD>\n<Name> <![CDATA[Name]]></Name><Value>v</Value></MD></MetaData></GIFTI>"),
            "f.gii: line 4: <Name> mixes CDATA and text");
  EXPECT_EQ(problem(head + "<GIFTI><DataArray>\n<Data>\n  eAFj\n</Data></DataArray></GIFTI>"), "");
  EXPECT_EQ(problem(head + "<GIFTI><MetaData><MD>\n<Name><![CDATA[a]]><![CDATA[b]]></Name></MD></MetaData></GIFTI>"),
            "f.gii: line 4: <Name> mixes CDATA sections");
  EXPECT_EQ(problem(head + "<GIFTI>\n<MetaData>x</MetaData></GIFTI>"), "f.gii: line 4: text inside <MetaData>");
  EXPECT_EQ(problem(head + "<GIFTI>\n<LabelTable><![CDATA[x]]></LabelTable></GIFTI>"),
            "f.gii: line 4: character data inside <LabelTable>");
  // The fourth (crash-171895dd..., a heap overflow in our reader of libgiftiio's colour array): a label whose
  // Blue is misspelt.
  const std::string table = head + "<GIFTI>\n<LabelTable>\n<Label Key=\"0\" Red=\"1\" Green=\"0\" Blue=\"0\" Alpha=\"1\">"
                                   "<![CDATA[a]]></Label>\n";
  EXPECT_EQ(problem(table + "<Label Key=\"1\" Red=\"1\" Green=\"0\" Bluo=\"0\" Alpha=\"1\"><![CDATA[b]]></Label>\n"
                            "</LabelTable></GIFTI>"),
            "f.gii: line 6: <Label> has an attribute GIFTI does not define: Bluo");
  EXPECT_EQ(problem(table + "<Label Key=\"1\" Red=\"1\" Green=\"0\" Blue=\"0\"><![CDATA[b]]></Label>\n"
                            "</LabelTable></GIFTI>"),
            "f.gii: line 6: <Label> gives some of Red, Green, Blue and Alpha but not all four");
  EXPECT_EQ(problem(table + "<Label Key=\"1\"><![CDATA[b]]></Label>\n</LabelTable></GIFTI>"),
            "f.gii: line 6: <Label> lacks the colour attributes the first label gives");
  EXPECT_EQ(problem(table + "<Label Key=\"1\" Red =\"1\" Green= \"0\" Blue=\"0\" Alpha=\"1\"><![CDATA[b]]></Label>\n"
                            "</LabelTable></GIFTI>"),
            "");
  // The fifth (crash-d5a65df3...): a label whose Key attribute is mangled.
  EXPECT_EQ(problem(table + "<Label KternalFileNey=\"2\" Red=\"0\" Green=\"1\" Blue=\"0\" Alpha=\"1\">"
                            "<![CDATA[b]]></Label>\n</LabelTable></GIFTI>"),
            "f.gii: line 6: <Label> has an attribute GIFTI does not define: KternalFileNey");
  EXPECT_EQ(problem(table + "<Label Red=\"0\" Green=\"1\" Blue=\"0\" Alpha=\"1\"><![CDATA[b]]></Label>\n</LabelTable></GIFTI>"),
            "f.gii: line 6: <Label> needs one Key attribute");
  EXPECT_EQ(problem(table + "<Label Key=\"1\" Key=\"2\" Red=\"0\" Green=\"1\" Blue=\"0\" Alpha=\"1\"><![CDATA[b]]>"
                            "</Label>\n</LabelTable></GIFTI>"),
            "f.gii: line 6: <Label> needs one Key attribute");
  EXPECT_EQ(problem(table + "<Label Key=1><![CDATA[b]]></Label>\n</LabelTable></GIFTI>"),
            "f.gii: line 6: malformed attribute in <Label>");
  // The sixth (crash-1e3ac0b4...): a CDATA that swallows the next label's start, and a colour that is no number.
  EXPECT_EQ(problem(table + "<Label Key=\"4\" Red=\"-\" Green=\"1\" Blue=\"0\" Alpha=\"1\"><![CDATA[two]]></Label>\n"
                            "</LabelTable></GIFTI>"),
            "f.gii: line 6: <Label> Red=\"-\" is not a number");
  auto colours = io::checkGiftiStructure(table + "<Label Key=\"4\" Red=\"0.25\" Green=\"1\" Blue=\"0\" Alpha=\"0.5\">"
                                                 "<![CDATA[two]]></Label>\n</LabelTable></GIFTI>",
                                         "f.gii");
  ASSERT_TRUE(colours.isOk()) << colours.message();
  EXPECT_EQ(colours->labels, 2);
  ASSERT_TRUE(colours->labelColours);
  EXPECT_EQ(colours->colours[1], (std::array<float, 4>{0.25f, 1, 0, 0.5f}));
  // The seventh (leak-642d04b0...: libgiftiio leaks the first of two <Value>s): the DTD's counts.
  EXPECT_EQ(problem(head + "<GIFTI><MetaData><MD><Name><![CDATA[n]]></Name><Value>a</Value>\n<Value>b</Value></MD>"
                           "</MetaData></GIFTI>"),
            "f.gii: line 4: <MD> has more than one <Value>");
  EXPECT_EQ(problem(head + "<GIFTI><MetaData>\n<MD><Name>n</Name></MD></MetaData></GIFTI>"),
            "f.gii: line 4: <MD> has no <Value>");
  EXPECT_EQ(problem(head + "<GIFTI>\n<DataArray/></GIFTI>"), "f.gii: line 4: <DataArray> has no <Data>");
  EXPECT_EQ(problem(head + "<GIFTI><MetaData/>\n<MetaData/></GIFTI>"), "f.gii: line 4: <GIFTI> has more than one <MetaData>");
  EXPECT_EQ(problem(head + "<GIFTI></GIFTI>\ntrailing"), "f.gii: line 3: text outside the GIFTI element");
  EXPECT_EQ(problem(head + "<GIFTI>\n<DataArrayX></DataArrayX></GIFTI>"),
            "f.gii: line 4: element <DataArrayX> is not a GIFTI 1.0 element");
  EXPECT_EQ(problem(head + "<GIFTI></GIFTI>\n</GIFTI>"), "f.gii: line 4: </GIFTI> closes nothing");
  EXPECT_EQ(problem(head + "<GIFTI></GIFTI>\n<GIFTI></GIFTI>"), "f.gii: line 4: a second root element");
  EXPECT_EQ(problem(head + "<DataArray></DataArray>"), "f.gii: line 3: the root element is <DataArray>, not <GIFTI>");
  EXPECT_EQ(problem(head + "<GIFTI><MetaData><GIFTI/></MetaData></GIFTI>"), "f.gii: line 3: <GIFTI> inside <MetaData>");
  EXPECT_EQ(problem(head + "<GIFTI><MetaData><MD><Name><![CDATA[x</Name></MD></MetaData></GIFTI>"), "f.gii: line 3: markup that never ends");
  EXPECT_EQ(problem(head + "<GIFTI>< MD></GIFTI>"), "f.gii: line 3: a '<' that starts no element");
  EXPECT_EQ(problem(head), "f.gii: line 3: no <GIFTI> element");
  EXPECT_EQ(problem("<GIFTI"), "f.gii: line 1: tag <GIFTI is never closed by '>'");
}

TEST(GiftiStructure, WrittenFilesAndCommentsPass) {
  EXPECT_EQ(problem(std::string(kHead) +
                    "<!-- a comment with <Tags> -->\n<GIFTI Version=\"1.0\">\n<MetaData/>\n<LabelTable>"
                    "<Label Key=\"0\"><![CDATA[a <b> c]]></Label></LabelTable>\n<DataArray><MetaData><MD><Name>"
                    "<![CDATA[n]]></Name><Value><![CDATA[v]]></Value></MD></MetaData><CoordinateSystemTransformMatrix>"
                    "<DataSpace><![CDATA[x]]></DataSpace><TransformedSpace><![CDATA[y]]></TransformedSpace>"
                    "<MatrixData>1 0 0 0</MatrixData></CoordinateSystemTransformMatrix><Data>AAAA</Data></DataArray>\n"
                    "</GIFTI>\n"),
            "");
  const auto dir = test::scratchDir("gifti_structure_written");
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const fs::path file = dir / "t.surf.gii";
  ASSERT_TRUE(io::writeGiftiSurface(file.string(), m, "CortexRight").isOk());
  auto back = io::readGiftiSurface(file.string());
  ASSERT_TRUE(back.isOk()) << back.message();
  EXPECT_EQ(back->triangles, m.triangles);
  // A file Connectome Workbench writes (its own XML layout and provenance metadata) passes too.
  if (std::system("command -v wb_command > /dev/null 2>&1") == 0) {
    const fs::path wb = dir / "wb.surf.gii";
    const std::string cmd = "wb_command -surface-smoothing '" + file.string() + "' 0.5 1 '" + wb.string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    auto fromWb = io::readGiftiSurface(wb.string());
    ASSERT_TRUE(fromWb.isOk()) << fromWb.message();
    EXPECT_EQ(fromWb->triangles.size(), m.triangles.size());
  }
}

}  // namespace
}  // namespace bf
