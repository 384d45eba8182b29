// The core JSON value, parser and writer against RFC 8259 cases: every
// kind of value, escapes and surrogate pairs, error positions, and exact
// round trips of doubles through the shortest decimal form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "core/json.h"
#include "core/report_timings.h"

namespace bf {
namespace {

TEST(CoreJson, ParsesEveryKindOfValue) {
  auto j = parseJson(" {\"a\": [1, -2.5e3, \"x\", true, false, null, {\"b\": []}], \"c\": {}} ");
  ASSERT_TRUE(j.isOk()) << j.message();
  const Json& a = *j->find("a");
  ASSERT_TRUE(a.isArray());
  EXPECT_EQ(a.size(), 7u);
  EXPECT_EQ(a[0].asNumber(), 1);
  EXPECT_EQ(a[1].asNumber(), -2500);
  EXPECT_EQ(a[2].asString(), "x");
  EXPECT_TRUE(a[3].asBool());
  EXPECT_TRUE(a[4].isBool() && !a[4].asBool());
  EXPECT_TRUE(a[5].isNull());
  EXPECT_TRUE(a[6].find("b")->isArray());
  EXPECT_TRUE(j->find("c")->isObject());
  EXPECT_EQ(j->find("missing"), nullptr);
  EXPECT_EQ(a[2].asNumber(), 0);  // wrong-type reads are neutral, never UB
  EXPECT_EQ(a[0].asString(), "");
}

TEST(CoreJson, DecodesEscapesAndSurrogatePairs) {
  auto j = parseJson(R"(["a\"b\\c\/d\n\t", "\u00e9\u4e2d", "\ud83d\ude00"])");
  ASSERT_TRUE(j.isOk()) << j.message();
  EXPECT_EQ((*j)[0].asString(), "a\"b\\c/d\n\t");
  EXPECT_EQ((*j)[1].asString(), "\xc3\xa9\xe4\xb8\xad");
  EXPECT_EQ((*j)[2].asString(), "\xf0\x9f\x98\x80");
  // Written back and read again: the same strings.
  auto back = parseJson(j->dump());
  ASSERT_TRUE(back.isOk());
  EXPECT_EQ((*back)[0].asString(), (*j)[0].asString());
  EXPECT_EQ((*back)[2].asString(), (*j)[2].asString());
}

TEST(CoreJson, ErrorsNameLineAndColumn) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"{\"a\": [1, 2,]}", "line 1, column 13: unexpected character ']'"},
      {"{\n  \"a\": tru\n}", "line 2, column 8: invalid literal"},
      {"[1 2]", "line 1, column 4: expected ',' or ']' in array"},
      {"{\"a\" 1}", "line 1, column 6: expected ':' after object key"},
      {"\"abc", "line 1, column 5: unterminated string"},
      {"[01]", "line 1, column 3: expected ',' or ']' in array"},
      {"[1e999]", "line 1, column 2: number out of range: 1e999"},
      {"{} x", "line 1, column 4: unexpected text after the JSON value"},
      {"", "line 1, column 1: unexpected end of text"},
  };
  for (const auto& c : cases) {
    auto r = parseJson(c.text);
    ASSERT_FALSE(r.isOk()) << c.text;
    EXPECT_EQ(r.message(), c.message) << c.text;
  }
  std::string deep(600, '[');
  deep += std::string(600, ']');
  EXPECT_NE(parseJson(deep).message().find("nesting too deep"), std::string::npos);
}

TEST(CoreJson, NumbersRoundTripExactlyInShortForm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int i = 0; i < 20000; ++i) {
    double d = std::ldexp(mantissa(rng), exponent(rng));
    std::string s = formatNumber(d);
    ASSERT_EQ(std::strtod(s.c_str(), nullptr), d) << s;
    ASSERT_LE(s.size(), 24u);
  }
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(-3), "-3");
  EXPECT_EQ(formatNumber(1e-10), "1e-10");
  EXPECT_EQ(formatNumber(NAN), "null");
}

TEST(CoreJson, BuildsAndDumpsInInsertionOrder) {
  Json o = Json::object();
  const double values[] = {1.5, 2.0};
  o.set("z", 1).set("a", Json::numbers(std::begin(values), std::end(values))).set("z", 2);
  EXPECT_EQ(o.dump(), "{\"z\":2,\"a\":[1.5,2]}");
  EXPECT_EQ(o.dump(2), "{\n  \"z\": 2,\n  \"a\": [1.5,2]\n}");
}

}  // namespace
}  // namespace bf

namespace bf {
namespace {

TEST(ReportTimings, SplitsTheSecondsFromTheReportAtEveryDepth) {
  auto report = parseJson(R"({"a": 1, "total_s": 2.5, "steps_s": {"read": 1}, "nested": {"seconds": 3, "keep": [1,
    {"time_s": 4, "x": "y"}]}, "kinds_count": 7})");
  ASSERT_TRUE(report) << report.message();
  EXPECT_EQ(withoutTimings(*report).dump(), R"({"a":1,"nested":{"keep":[1,{"x":"y"}]},"kinds_count":7})");
  EXPECT_EQ(timingsOf(*report).dump(), R"({"total_s":2.5,"steps_s":{"read":1},"nested":{"seconds":3,"keep":[null,{"time_s":4}]}})");
  EXPECT_TRUE(isTimingKey("phase_s"));
  EXPECT_FALSE(isTimingKey("_s"));
  EXPECT_FALSE(isTimingKey("steps"));
}

}  // namespace
}  // namespace bf
