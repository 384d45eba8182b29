// Doubles as text (core/double_text.h): std::to_chars / from_chars where the standard library has them for
// floating point (__cpp_lib_to_chars), printf / strtod otherwise (Emscripten), with one grammar for both.
#include "core/double_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace bf {
namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// The decimal grammar of parseDouble, without the non-finite words.
bool isDecimal(std::string_view s) {
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  size_t digits = 0;
  while (i < s.size() && isDigit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && isDigit(s[i])) ++i, ++digits;
  }
  if (!digits) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    size_t e = 0;
    while (i < s.size() && isDigit(s[i])) ++i, ++e;
    if (!e) return false;
  }
  return i == s.size();
}

bool equalsIgnoringCase(std::string_view s, std::string_view word) {
  if (s.size() != word.size()) return false;
  for (size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != word[i]) return false;
  }
  return true;
}

}  // namespace

void appendDoubleByPrintf(std::string& out, double d) {
  if (!std::isfinite(d)) {
    out += std::isnan(d) ? "nan" : d > 0 ? "inf" : "-inf";
    return;
  }
  char buf[40];
  int n = 0;
  for (int precision = 15; precision <= 17; ++precision) {
    n = std::snprintf(buf, sizeof buf, "%.*g", precision, d);
    if (precision == 17 || std::strtod(buf, nullptr) == d) break;
  }
  out.append(buf, static_cast<size_t>(n));
}

void appendDouble(std::string& out, double d) {
#if defined(__cpp_lib_to_chars)
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, d);
  out.append(buf, r.ptr);
#else
  appendDoubleByPrintf(out, d);
#endif
}

namespace {

// The non-finite words and the grammar; the digits in `digits` (without a leading '+') when it is decimal.
enum class Kind { Number, NonFinite, Invalid };
Kind classify(std::string_view text, double& out, std::string_view& digits) {
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  if (equalsIgnoringCase(body, "inf") || equalsIgnoringCase(body, "infinity")) {
    out = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return Kind::NonFinite;
  }
  if (equalsIgnoringCase(body, "nan")) {
    out = std::numeric_limits<double>::quiet_NaN();
    return Kind::NonFinite;
  }
  if (!isDecimal(text)) return Kind::Invalid;
  digits = !text.empty() && text[0] == '+' ? text.substr(1) : text;
  return Kind::Number;
}

}  // namespace

bool parseDoubleByStrtod(std::string_view text, double& out) {
  std::string_view digits;
  const Kind k = classify(text, out, digits);
  if (k != Kind::Number) return k == Kind::NonFinite;
  const std::string copy(digits);
  char* end = nullptr;
  out = std::strtod(copy.c_str(), &end);
  return end == copy.c_str() + copy.size() && std::isfinite(out);
}

bool parseDouble(std::string_view text, double& out) {
#if defined(__cpp_lib_to_chars)
  std::string_view digits;
  const Kind k = classify(text, out, digits);
  if (k != Kind::Number) return k == Kind::NonFinite;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), out);
  // Out of range: underflow to a subnormal or zero is a value (strtod gives it), overflow is not.
  if (r.ec == std::errc::result_out_of_range) return parseDoubleByStrtod(digits, out);
  return r.ec == std::errc() && r.ptr == digits.data() + digits.size();
#else
  return parseDoubleByStrtod(text, out);
#endif
}

}  // namespace bf
