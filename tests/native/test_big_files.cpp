// Big input files (issue 19): validateJson and JsonCursor agree with parseJson, the streaming contour stack
// reader reads what a document-tree reader reads whatever the key order, a big stack is inspected in a
// memory bound a document tree would exceed, and the JSON size limit of the other readers is one line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "cli_runner.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "core/json_cursor.h"

namespace bf {
namespace {

TEST(BigFiles, ValidateJsonAcceptsAndRejectsAsParseJsonWithTheSameMessage) {
  const std::string deep = std::string(600, '[') + std::string(600, ']');
  for (const std::string text :
       {"{\"a\": [1, 2.5, -0, 1e-400, true, null, \"x\\u00e9\"]}", "[1,]", "{\"a\" 1}", "[1e999]", "[1, 2] x",
        "", "{\"a\": [1, 2", "\"unterminated", "[01]", "[1.]", "[1e+]", "[-]", "{\"k\": tru}", deep.c_str(),
        "[\"\\ud800\\udc00\", \"\\q\"]", "  7  "}) {
    auto parsed = parseJson(text);
    Status valid = validateJson(text);
    EXPECT_EQ(valid.isOk(), parsed.isOk()) << text;
    if (!parsed) EXPECT_EQ(valid.message(), parsed.message()) << text;
  }
}

TEST(BigFiles, CursorReadsTheNumbersParseJsonReads) {
  std::mt19937_64 rng(19);
  std::string text = "[";
  std::vector<std::string> literals = {
      "0",   "-0",      "1e-400", "4.9e-324", "1.7976931348623157e308", "123456789012345678901234567890",
      "0.1", "-2.5E-3", "1E+2"};
  for (int i = 0; i < 2000; ++i) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g",
                  std::ldexp(static_cast<double>(rng() >> 11), static_cast<int>(rng() % 200) - 150));
    literals.push_back(buf);
  }
  for (size_t i = 0; i < literals.size(); ++i) text += (i ? "," : "") + literals[i];
  text += "]";
  auto tree = parseJson(text);
  ASSERT_TRUE(tree.isOk());
  ASSERT_TRUE(validateJson(text).isOk());
  JsonCursor cursor(text);
  cursor.enter();
  size_t i = 0;
  for (double d = 0; cursor.next(); ++i) {
    ASSERT_TRUE(cursor.readNumber(d)) << literals[i];
    EXPECT_EQ(std::signbit(d), std::signbit((*tree)[i].asNumber())) << literals[i];
    EXPECT_EQ(d, (*tree)[i].asNumber()) << literals[i];
  }
  EXPECT_EQ(i, literals.size());
  EXPECT_EQ(*JsonCursor::member(R"({"a": 1, "b": {"c": [2]}, "a": "last"})", "a"), "\"last\"");
  EXPECT_EQ(*JsonCursor::member(R"({"a": 1, "b": {"c": [2]}})", "b"), "{\"c\": [2]}");
  EXPECT_FALSE(JsonCursor::member("[1]", "a").has_value());
}

TEST(BigFiles, CursorOnInvalidTextEndsWithoutReadingOutOfBounds) {
  // Not valid JSON (the cursor's contract is validated text): every loop must still end.
  for (const std::string text : {"[[[", "[1 2 3", "{\"a\" \"b\" [", "[,,,]", "]]]", "{\"\\", "[\"ab"}) {
    JsonCursor c(text);
    c.enter();
    size_t guard = 0;
    std::string key;
    while (c.next() && ++guard < 100) c.skipValue();
    JsonCursor m(text);
    m.enter();
    while (m.nextMember(key) && ++guard < 200) m.skipValue();
    EXPECT_LT(guard, 200u) << text;
  }
}

const char* kFrame = R"({"origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "normal": [0, 0, 1]})";
const char* kSections =
    R"([{"offset": 1.5, "contours": [[[0,0],[0,10],[10,10],[10,0],[0,0]], [[2,2],[8,2],[8,8],[2,8]]]},
        {"offset": 2.5, "contours": [[[1,1],[9,1],[9,9],[1,9]]]}])";

void expectSameStack(const ContourStack& a, const ContourStack& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.frame.uAxis, b.frame.uAxis);
  ASSERT_EQ(a.sections.size(), b.sections.size());
  for (size_t k = 0; k < a.sections.size(); ++k) {
    EXPECT_EQ(a.sections[k].offset, b.sections[k].offset);
    EXPECT_EQ(a.sections[k].contours, b.sections[k].contours);
    EXPECT_EQ(a.sections[k].depth, b.sections[k].depth);
    EXPECT_EQ(a.sections[k].parent, b.sections[k].parent);
  }
  ASSERT_EQ(a.links.size(), b.links.size());
  for (size_t i = 0; i < a.links.size(); ++i)
    EXPECT_EQ(std::tie(a.links[i].section, a.links[i].from, a.links[i].to),
              std::tie(b.links[i].section, b.links[i].from, b.links[i].to));
}

TEST(BigFiles, StreamingStackReaderIgnoresKeyOrderAndKeepsTheLastOfARepeatedKey) {
  const std::string canonical =
      std::string(
          R"({"format": "brainforest-contours", "version": 1, "units": "mm", "name": "t", "frame": )") +
      kFrame + ", \"sections\": " + kSections + ", \"links\": [[0, 0, 0]]}";
  // Links before sections, sections before frame, contours before offset, an escaped key, repeated keys
  // (the last counts, as in a document tree), unknown keys with nested values.
  const std::string shuffled =
      std::string(
          R"({"links": [[0, 1, 0]], "extra": {"sections": []}, "\u0073ections": [{"contours": [[[0,0],[0,10],[10,10],[10,0],[0,0]], [[2,2],[8,2],[8,8],[2,8]]], "offset": 9, "offset": 1.5},
        {"contours": [[[1,1],[9,1],[9,9],[1,9]]], "more": [[1, [2]]], "offset": 2.5}], "frame": )") +
      kFrame +
      R"(, "name": "t", "units": "mm", "version": 1, "format": "x", "format": "brainforest-contours", "links": [[0, 0, 0]]})";
  auto a = parseContourStack(canonical);
  auto b = parseContourStack(shuffled);
  ASSERT_TRUE(a.isOk()) << a.message();
  ASSERT_TRUE(b.isOk()) << b.message();
  expectSameStack(*a, *b);
  // And the writer's text reads back to the same stack.
  auto c = parseContourStack(writeContourStack(*a));
  ASSERT_TRUE(c.isOk()) << c.message();
  expectSameStack(*a, *c);
}

TEST(BigFiles, StreamingStackReaderChecksSyntaxBeforeContent) {
  // A bad section early and a syntax error at the very end: the whole text is not JSON, so that is the
  // message (as a document-tree reader gives it), not the section's.
  const std::string text =
      std::string(R"({"format": "brainforest-contours", "version": 1, "units": "mm", "frame": )") + kFrame +
      R"(, "sections": [{"offset": "a", "contours": []}], "links": [)";
  auto r = parseContourStack(text);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.message().rfind("not JSON: line 1, column ", 0), 0u) << r.message();
  auto s = parseContourStack(text + "]}");
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.message(), "section 0: \"offset\" is a string, not a number");
  // A huge value where a scalar belongs is named by its type, not parsed.
  std::string many = "1";
  for (int i = 0; i < 40000; ++i) many += ",1";
  auto f = parseContourStack("{\"format\": [" + many + "]}");
  ASSERT_FALSE(f.isOk());
  EXPECT_EQ(f.message(), "format is an array, expected \"brainforest-contours\"");
}

// A stack of about `megabytes` MB: sections of two rings of 1000 points, 17 significant digits.
std::string bigStack(double megabytes, size_t& points) {
  std::string text =
      std::string(
          R"({"format": "brainforest-contours", "version": 1, "units": "mm", "name": "big", "frame": )") +
      kFrame + ", \"sections\": [\n";
  char buf[96];
  points = 0;
  for (int k = 0; text.size() < megabytes * 1e6; ++k) {
    text += k ? ",\n{\"offset\": " : "{\"offset\": ";
    text += std::to_string(0.7 * k) + ", \"contours\": [";
    for (int ring = 0; ring < 2; ++ring) {
      text += ring ? ",[" : "[";
      for (int i = 0; i < 1000; ++i, ++points) {
        const double a = 2 * M_PI * i / 1000, r = ring ? 10.0 : 40.0 + std::sin(7 * a + k);
        std::snprintf(buf, sizeof buf, "%s[%.17g,%.17g]", i ? "," : "", (ring ? 100 : 0) + r * std::cos(a),
                      r * std::sin(a));
        text += buf;
      }
      text += "]";
    }
    text += "]}";
  }
  return text + "]}\n";
}

TEST(BigFiles, ABigStackIsInspectedInAboutItsSizeOfMemory) {
  const auto dir = test::scratchDir("big_files");
  size_t points = 0;
  const std::string text = bigStack(60, points);
  { std::ofstream(dir / "big.json", std::ios::binary) << text; }
  // A document tree of 60 MB of points is about 500 MB; the stream needs the text plus 16 bytes a point
  // (~80 MB).  The address space is capped at the text's size x 4 plus the program's own (libraries,
  // threads).
  const size_t limitKb = static_cast<size_t>(text.size() * 4 / 1024) + 200000;
#ifdef BF_UNDER_ASAN
  const std::string cap;  // the stream is still read; its memory is not capped (see cli_runner.h)
  (void)limitKb;
#else
  const std::string cap = "ulimit -v " + std::to_string(limitKb) + "; ";
#endif
  auto r = test::runCli("inspect '" + (dir / "big.json").string() + "'", dir, cap);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"points\":" + std::to_string(points)), std::string::npos) << r.out;
  // Truncated: one line naming the file, exit 1, no crash.
  { std::ofstream(dir / "cut.json", std::ios::binary) << text.substr(0, text.size() / 2); }
  auto cut = test::runCli("inspect '" + (dir / "cut.json").string() + "'", dir);
  EXPECT_EQ(cut.code, 1);
  EXPECT_EQ(cut.err.rfind("brainforest: " + (dir / "cut.json").string() + ": not JSON: line ", 0), 0u)
      << cut.err;
  EXPECT_NE(cut.err.find("unterminated array"), std::string::npos) << cut.err;
  EXPECT_EQ(std::count(cut.err.begin(), cut.err.end(), '\n'), 1) << cut.err;
  // Contour stacks have no size limit.
  auto small = test::runCli("inspect '" + (dir / "big.json").string() + "' --max-json-mb 1", dir);
  EXPECT_EQ(small.code, 0) << small.err;
}

TEST(BigFiles, JsonReadWholeIsRefusedAboveTheLimitInOneLine) {
  const auto dir = test::scratchDir("big_files_limit");
  std::string pts = R"({"values": [)";
  for (int i = 0; i < 400; ++i) pts += (i ? "," : "") + std::to_string(std::sin(0.1 * i));
  pts += "]}";
  std::ofstream(dir / "pts.json") << pts;
  std::ofstream(dir / "report.json") << R"({"format": "brainforest-build-report", "pad": ")"
                                     << std::string(3000, 'x') << "\"}";
  const std::string p = (dir / "pts.json").string(), q = (dir / "report.json").string();
  auto r = test::runCli("fit-curve --points '" + p + "' --smoothing 1 --out '" + (dir / "s.json").string() +
                            "' --max-json-mb 0.001",
                        dir);
  EXPECT_EQ(r.code, 1);
  char size[32];
  std::snprintf(size, sizeof size, "%.1f", static_cast<double>(pts.size()) / 1e6);
  EXPECT_EQ(r.err,
            "brainforest: fit-curve: " + p + ": " + size +
                " MB is over the 0.001 MB limit of a JSON file read whole (--max-json-mb N raises it)\n");
  auto i = test::runCli("inspect '" + q + "' --max-json-mb 0.001", dir);
  EXPECT_EQ(i.code, 1);
  EXPECT_EQ(i.err.rfind("brainforest: " + q + ": 0.0 MB is over the 0.001 MB limit", 0), 0u) << i.err;
  // Under the limit the file is read (and then judged on its content).
  auto ok = test::runCli("fit-curve --points '" + p + "' --smoothing 1 --out '" + (dir / "s.json").string() +
                             "' --max-json-mb 10",
                         dir);
  EXPECT_EQ(ok.err.find("MB limit"), std::string::npos) << ok.err;
  auto bad = test::runCli("inspect '" + q + "' --max-json-mb lots", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "brainforest: --max-json-mb: expected a positive number of MB\n");
}

}  // namespace
}  // namespace bf
