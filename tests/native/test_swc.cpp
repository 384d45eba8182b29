// shared/neurons/swc.h: each refused input with its one-line message (file, line, problem), drawer files of
// several cells, and the exact round trip of random cells (every double bit for bit, through the
// shortest round-trip text).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core/double_text.h"
#include "neurons/swc.h"

namespace bf {
namespace {

// The error of parsing `text` (as a template cell when `single`), "" when it parses.
std::string errorOf(const std::string& text, bool single = false) {
  auto r = single ? parseSwcCell(text, "cell.swc") : parseSwc(text, "cell.swc");
  return r ? std::string() : r.message();
}

void expectError(const std::string& text, const std::string& expected, bool single = false) {
  const std::string e = errorOf(text, single);
  EXPECT_EQ(e, expected) << text;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line";
}

const char* kCell =
    "# a small cell\n"
    "1 1 0 0 0 5 -1\n"
    "2 3 10 0 0 1 1\n"
    "3 3 20 0 0 1 2\n"
    "4 4 0 30 0 2 1\n";

TEST(Swc, ReadsATemplateCell) {
  auto f = parseSwcCell(kCell, "cell.swc");
  ASSERT_TRUE(f) << f.message();
  ASSERT_EQ(f->cells.size(), 1u);
  ASSERT_EQ(f->comments.size(), 1u);
  EXPECT_EQ(f->comments[0], " a small cell");
  const SwcCell& c = f->cells[0];
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[0].parent, -1);
  EXPECT_EQ(c.points[2].parent, 1);
  EXPECT_EQ(c.points[3].parent, 0);
  EXPECT_EQ(c.points[3].type, kSwcApical);
  EXPECT_DOUBLE_EQ(cableLength(c), 10 + 10 + 30);
}

TEST(Swc, ReadsADrawerFileOfSeveralCellsEvenInterleaved) {
  // Two cells whose points alternate: each point joins its parent's cell.
  const std::string text =
      "1 1 0 0 0 1 -1\n2 1 100 0 0 1 -1\n3 3 0 1 0 1 1\n4 3 100 2 0 1 2\n5 2 0 0 3 1 3\n";
  auto f = parseSwc(text, "drawer.swc");
  ASSERT_TRUE(f) << f.message();
  ASSERT_EQ(f->cells.size(), 2u);
  EXPECT_EQ(f->cells[0].points.size(), 3u);
  EXPECT_EQ(f->cells[1].points.size(), 2u);
  EXPECT_EQ(f->cells[0].points[2].id, 5);
  EXPECT_EQ(f->cells[0].points[2].parent, 1);
  EXPECT_DOUBLE_EQ(cableLength(f->cells[0]), 1 + std::sqrt(1.0 + 9.0));
  EXPECT_DOUBLE_EQ(cableLength(f->cells[1]), 2);
}

TEST(Swc, AcceptsTabsCrlfBlankLinesAndTrailingComments) {
  auto f = parseSwcCell("#h\r\n\r\n1\t1 0 0 0 1 -1   # soma\r\n  2 2 1e-3 -0 5 0 1\r\n", "cell.swc");
  ASSERT_TRUE(f) << f.message();
  EXPECT_EQ(f->comments[0], "h");
  EXPECT_EQ(f->cells[0].points.size(), 2u);
  EXPECT_EQ(f->cells[0].points[1].position.x(), 1e-3);
}

TEST(Swc, RefusesACycle) {
  expectError("1 1 0 0 0 1 -1\n2 3 0 0 0 1 3\n3 3 0 0 0 1 2\n",
              "cell.swc: line 2: cycle: point 2 is its own ancestor (through parent 3)");
  expectError("1 1 0 0 0 1 -1\n2 3 0 0 0 1 2\n",
              "cell.swc: line 2: cycle: point 2 is its own ancestor (through parent 2)");
}

TEST(Swc, RefusesAMissingParent) {
  expectError("1 1 0 0 0 1 -1\n2 3 0 0 0 1 7\n", "cell.swc: line 2: missing parent: no point has id 7");
}

TEST(Swc, RefusesTwoRootsInATemplateCell) {
  const std::string two = "1 1 0 0 0 1 -1\n2 3 0 0 0 1 1\n\n3 1 5 0 0 1 -1\n";
  expectError(two,
              "cell.swc: line 4: a second root (parent -1; the first is on line 1): a template cell has "
              "exactly one root",
              true);
  EXPECT_EQ(errorOf(two), "") << "a drawer file may hold several cells";
}

TEST(Swc, RefusesAChildBeforeItsParent) {
  expectError("1 1 0 0 0 1 -1\n2 3 0 0 0 1 3\n3 3 0 0 0 1 1\n",
              "cell.swc: line 2: child before its parent: parent 3 is defined later, on line 3");
}

TEST(Swc, RefusesNonFiniteNumbers) {
  expectError("1 1 nan 0 0 1 -1\n", "cell.swc: line 1: x: non-finite number nan");
  expectError("1 1 0 inf 0 1 -1\n", "cell.swc: line 1: y: non-finite number inf");
  expectError("1 1 0 0 -infinity 1 -1\n", "cell.swc: line 1: z: non-finite number -infinity");
  expectError("1 1 0 0 0 NaN -1\n", "cell.swc: line 1: radius: non-finite number NaN");
  expectError("1 1 0 0 1e999 1 -1\n", "cell.swc: line 1: z: expected a number, got '1e999'");
}

TEST(Swc, RefusesANegativeRadius) {
  expectError("1 1 0 0 0 -0.5 -1\n", "cell.swc: line 1: negative radius -0.5");
}

TEST(Swc, RefusesAnUnknownTypeCode) {
  const std::string tail = " (0 undefined, 1 soma, 2 axon, 3 basal, 4 apical, 5..255 custom)";
  expectError("1 1 0 0 0 1 -1\n2 -3 0 0 0 1 1\n", "cell.swc: line 2: unknown type code -3" + tail);
  expectError("1 256 0 0 0 1 -1\n", "cell.swc: line 1: unknown type code 256" + tail);
  expectError("1 3.0 0 0 0 1 -1\n", "cell.swc: line 1: type: expected an integer, got '3.0'");
  EXPECT_EQ(errorOf("1 1 0 0 0 1 -1\n2 7 0 0 0 1 1\n3 0 0 0 0 1 1\n"), "")
      << "custom and undefined types are valid";
}

TEST(Swc, RefusesAnEmptyFile) {
  expectError("", "cell.swc: line 1: empty file: no points");
  expectError("# only a header\n\n", "cell.swc: line 2: empty file: no points");
}

TEST(Swc, RefusesADuplicateId) {
  expectError("1 1 0 0 0 1 -1\n2 3 0 0 0 1 1\n2 3 0 0 0 1 1\n",
              "cell.swc: line 3: duplicate id 2 (first on line 2)");
}

TEST(Swc, RefusesAWrongColumnCount) {
  expectError("1 1 0 0 0 1\n", "cell.swc: line 1: expected 7 columns (id type x y z radius parent), found 6");
  expectError("1 1 0 0 0 1 -1 9\n",
              "cell.swc: line 1: expected 7 columns (id type x y z radius parent), found 8");
  expectError("1,1,0,0,0,1,-1\n",
              "cell.swc: line 1: expected 7 columns (id type x y z radius parent), found 1");
}

TEST(Swc, RefusesAbsurdIdsAndCoordinates) {
  expectError("0 1 0 0 0 1 -1\n", "cell.swc: line 1: id 0 out of range 1..2147483647");
  expectError("99999999999 1 0 0 0 1 -1\n", "cell.swc: line 1: id 99999999999 out of range 1..2147483647");
  expectError("1 1 2e9 0 0 1 -1\n", "cell.swc: line 1: x: 2e9 out of range (|value| <= 1e9)");
  expectError("1 1 0 0 0 1 -2\n", "cell.swc: line 1: parent -2: expected -1 (a root) or an id 1..2147483647");
  expectError("1 1 0 0 0 1 x\n", "cell.swc: line 1: parent: expected an integer, got 'x'");
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Swc, RoundTripIsExactBitForBit) {
  std::mt19937_64 rng(18);
  SwcFile f;
  f.comments = {" BrainForest test", "", " units: um"};
  long long id = 1;
  for (int c = 0; c < 5; ++c) {
    SwcCell cell;
    const int n = 1 + static_cast<int>(rng() % 200);
    for (int i = 0; i < n; ++i) {
      SwcPoint p;
      p.id = id;
      id += 1 + static_cast<long long>(rng() % 3);  // ids need not be consecutive
      p.type = i == 0 ? 1 : static_cast<int>(rng() % 8);
      // Doubles of every exponent, sign, subnormals and negative zero.
      for (int k = 0; k < 3; ++k) {
        double v;
        do {
          const uint64_t bits = rng();
          std::memcpy(&v, &bits, sizeof v);
        } while (!std::isfinite(v) || std::abs(v) > kSwcMaxCoordinate);
        p.position[k] = v;
      }
      if (i == 1) p.position.x() = -0.0;
      if (i == 2) p.position.y() = std::numeric_limits<double>::denorm_min();
      p.radius = std::ldexp(static_cast<double>(rng() >> 11), -50);
      p.parent = i == 0 ? -1 : static_cast<int>(rng() % i);
      cell.points.push_back(p);
    }
    f.cells.push_back(cell);
  }
  const std::string text = writeSwc(f);
  auto back = parseSwc(text, "round.swc");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->comments, f.comments);
  ASSERT_EQ(back->cells.size(), f.cells.size());
  for (size_t c = 0; c < f.cells.size(); ++c) {
    ASSERT_EQ(back->cells[c].points.size(), f.cells[c].points.size());
    for (size_t i = 0; i < f.cells[c].points.size(); ++i) {
      const SwcPoint &a = f.cells[c].points[i], &b = back->cells[c].points[i];
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.type, b.type);
      EXPECT_EQ(a.parent, b.parent);
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(sameBits(a.position[k], b.position[k])) << a.position[k];
      EXPECT_TRUE(sameBits(a.radius, b.radius));
    }
  }
  EXPECT_EQ(writeSwc(*back), text);
}

// The text of a double reads back bit for bit in both implementations (to_chars natively, printf/strtod in
// WebAssembly), each read by both parsers; printf's form is as short as to_chars's but for rare ties.
TEST(SwcNumbers, BothDoubleTextFormsRoundTripExactly) {
  std::mt19937_64 rng(3);
  size_t longer = 0;
  for (int i = 0; i < 200000; ++i) {
    double v;
    const uint64_t bits = rng();
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    if (i % 4 == 1) v = std::round(v) / 1e3;  // short decimals
    if (i % 4 == 2) v = static_cast<double>(rng() % 100000) / 64;
    std::string a, b;
    appendDouble(a, v);
    appendDoubleByPrintf(b, v);
    longer += b.size() > a.size();
    for (const std::string& t : {a, b}) {
      double x = 0, y = 0;
      ASSERT_TRUE(parseDouble(t, x)) << t;
      ASSERT_TRUE(parseDoubleByStrtod(t, y)) << t;
      EXPECT_TRUE(sameBits(x, v)) << t;
      EXPECT_TRUE(sameBits(y, v)) << t;
    }
  }
  EXPECT_LT(longer, 2000u) << "printf's form longer than the shortest";
  for (const char* bad :
       {"", "+", "-", ".", "1e", "1e+", "0x10", "1.5f", " 1", "1 ", "--1", "1..2", "1e400", "-1e400"}) {
    double x;
    EXPECT_FALSE(parseDouble(bad, x)) << bad;
    EXPECT_FALSE(parseDoubleByStrtod(bad, x)) << bad;
  }
  for (const char* ok : {"+1.5", "-0", ".5", "5.", "1e-400", "4.9406564584124654e-324", "1E5"}) {
    double x, y;
    EXPECT_TRUE(parseDouble(ok, x)) << ok;
    EXPECT_TRUE(parseDoubleByStrtod(ok, y)) << ok;
    EXPECT_TRUE(sameBits(x, y)) << ok;
  }
}

}  // namespace
}  // namespace bf
