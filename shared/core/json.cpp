// JSON parsing and writing (RFC 8259): recursive descent with line/column
// error positions, shortest round-trip number formatting.
#include "core/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace bf {

const std::string& Json::asString() const {
  static const std::string kEmpty;
  return isString() ? std::get<std::string>(value_) : kEmpty;
}

const Json::Array& Json::asArray() const {
  static const Array kEmpty;
  return isArray() ? std::get<Array>(value_) : kEmpty;
}

const Json::Object& Json::asObject() const {
  static const Object kEmpty;
  return isObject() ? std::get<Object>(value_) : kEmpty;
}

Json::Array& Json::asArray() {
  if (!isArray()) value_ = Array();
  return std::get<Array>(value_);
}

Json::Object& Json::asObject() {
  if (!isObject()) value_ = Object();
  return std::get<Object>(value_);
}

const Json* Json::find(std::string_view key) const {
  if (!isObject()) return nullptr;
  for (const auto& m : std::get<Object>(value_))
    if (m.first == key) return &m.second;
  return nullptr;
}

Json* Json::find(std::string_view key) {
  if (!isObject()) return nullptr;
  for (auto& m : std::get<Object>(value_))
    if (m.first == key) return &m.second;
  return nullptr;
}

Json& Json::set(std::string key, Json value) {
  if (Json* existing = find(key)) {
    *existing = std::move(value);
  } else {
    asObject().emplace_back(std::move(key), std::move(value));
  }
  return *this;
}

Json& Json::push(Json value) {
  asArray().push_back(std::move(value));
  return *this;
}

std::string formatNumber(double d) {
  if (!std::isfinite(d)) return "null";  // JSON has no NaN/Inf
  if (d == 0) return "0";
  if (std::fabs(d) < 1e15 && d == std::floor(d)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", d);
    return buf;
  }
  char buf[40];
#if defined(__cpp_lib_to_chars)
  // The shortest text that reads back to d, in one pass (a macro-element file has millions of coefficients).
  if (auto r = std::to_chars(buf, buf + sizeof buf, d); r.ec == std::errc()) return std::string(buf, r.ptr);
#endif
  // Most coordinates need 15-17 digits; try the short forms that usually
  // round-trip first, so that writing a large stack costs two conversions a number.
  for (int precision : {6, 15, 16, 17}) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  return buf;
}

static void escapeString(std::string& out, const std::string& s) {
  out.push_back('"');
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out.push_back(static_cast<char>(c));
        }
    }
  }
  out.push_back('"');
}

static bool isFlat(const Json::Array& a) {
  for (const auto& v : a)
    if (v.isArray() || v.isObject()) return false;
  return true;
}

// Arrays whose elements are flat arrays (points, vectors) stay on one line too.
static bool isCompactable(const Json::Array& a) {
  if (isFlat(a)) return true;
  for (const auto& v : a)
    if (!v.isArray() || !isFlat(v.asArray()) || v.size() > 4) return false;
  return true;
}

void Json::dumpTo(std::string& out, int indent, int depth) const {
  auto newline = [&](int d) {
    if (indent < 0) return;
    out.push_back('\n');
    out.append(static_cast<size_t>(indent * d), ' ');
  };
  switch (type()) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += asBool() ? "true" : "false"; break;
    case Type::Number: out += formatNumber(asNumber()); break;
    case Type::String: escapeString(out, asString()); break;
    case Type::Array: {
      const Array& items = asArray();
      out.push_back('[');
      const bool compact = indent < 0 || isCompactable(items);
      for (size_t i = 0; i < items.size(); ++i) {
        if (i) out.push_back(',');
        if (!compact) newline(depth + 1);
        items[i].dumpTo(out, compact ? -1 : indent, depth + 1);
      }
      if (!compact && !items.empty()) newline(depth);
      out.push_back(']');
      break;
    }
    case Type::Object: {
      const Object& members = asObject();
      out.push_back('{');
      for (size_t i = 0; i < members.size(); ++i) {
        if (i) out.push_back(',');
        newline(depth + 1);
        escapeString(out, members[i].first);
        out += indent < 0 ? ":" : ": ";
        members[i].second.dumpTo(out, indent, depth + 1);
      }
      if (!members.empty()) newline(depth);
      out.push_back('}');
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dumpTo(out, indent, 0);
  return out;
}

namespace {

class Parser {
 public:
  // build = false checks the syntax only (validateJson): the same grammar and messages, no tree.
  Parser(std::string_view t, bool build) : text_(t), build_(build) {}

  Result<Json> parseDocument() {
    skipSpace();
    Json value;
    if (!parseValue(value, 0)) return Result<Json>::fail(error_);
    skipSpace();
    if (pos_ != text_.size()) return Result<Json>::fail(where() + "unexpected text after the JSON value");
    return value;
  }

 private:
  static constexpr int kMaxDepth = 512;

  std::string where() const {
    size_t line = 1, col = 1;
    for (size_t i = 0; i < pos_ && i < text_.size(); ++i) {
      if (text_[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(col) + ": ";
  }
  bool fail(const std::string& what) {
    if (error_.empty()) error_ = where() + what;
    return false;
  }
  void skipSpace() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }
  bool literal(const char* word) {
    size_t n = std::strlen(word);
    if (text_.substr(pos_, n) != word) return fail("invalid literal");
    pos_ += n;
    return true;
  }

  bool parseValue(Json& out, int depth) {
    if (depth > kMaxDepth) return fail("nesting too deep");
    if (pos_ >= text_.size()) return fail("unexpected end of text");
    char c = text_[pos_];
    if (c == '{') return parseObject(out, depth);
    if (c == '[') return parseArray(out, depth);
    if (c == '"') {
      std::string s;
      if (!parseString(s)) return false;
      out = Json(std::move(s));
      return true;
    }
    if (c == 't') { if (!literal("true")) return false; out = Json(true); return true; }
    if (c == 'f') { if (!literal("false")) return false; out = Json(false); return true; }
    if (c == 'n') { if (!literal("null")) return false; out = Json(); return true; }
    if (c == '-' || (c >= '0' && c <= '9')) return parseNumber(out);
    return fail(std::string("unexpected character '") + c + "'");
  }

  bool parseNumber(Json& out) {
    size_t start = pos_;
    if (text_[pos_] == '-') ++pos_;
    auto digits = [&] {
      size_t s = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      return pos_ > s;
    };
    if (pos_ < text_.size() && text_[pos_] == '0') {
      ++pos_;
    } else if (!digits()) {
      return fail("invalid number");
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (!digits()) return fail("invalid number: digits expected after '.'");
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (!digits()) return fail("invalid number: digits expected in exponent");
    }
    // Without an exponent, at most 308 integer digits cannot overflow a double: checking syntax only,
    // such a number needs no conversion.
    const std::string_view span = text_.substr(start, pos_ - start);
    if (!build_ && span.size() <= 300 && span.find_first_of("eE") == std::string_view::npos) return true;
    std::string token(span);
    double d = std::strtod(token.c_str(), nullptr);
    if (!std::isfinite(d)) {
      pos_ = start;
      return fail("number out of range: " + token);
    }
    out = Json(d);
    return true;
  }

  static void appendUtf8(std::string& s, uint32_t cp) {
    if (cp < 0x80) {
      s.push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
      s.push_back(static_cast<char>(0xC0 | (cp >> 6)));
      s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
      s.push_back(static_cast<char>(0xE0 | (cp >> 12)));
      s.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else {
      s.push_back(static_cast<char>(0xF0 | (cp >> 18)));
      s.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
      s.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
  }

  bool hex4(uint32_t& v) {
    if (pos_ + 4 > text_.size()) return fail("truncated \\u escape");
    v = 0;
    for (int i = 0; i < 4; ++i) {
      char c = text_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= c - '0';
      else if (c >= 'a' && c <= 'f') v |= c - 'a' + 10;
      else if (c >= 'A' && c <= 'F') v |= c - 'A' + 10;
      else return fail("invalid \\u escape");
    }
    return true;
  }

  bool parseString(std::string& s) {
    ++pos_;  // opening quote
    while (true) {
      if (pos_ >= text_.size()) return fail("unterminated string");
      char c = text_[pos_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return fail("control character in string");
      if (c != '\\') { s.push_back(c); continue; }
      if (pos_ >= text_.size()) return fail("unterminated string");
      char e = text_[pos_++];
      switch (e) {
        case '"': s.push_back('"'); break;
        case '\\': s.push_back('\\'); break;
        case '/': s.push_back('/'); break;
        case 'b': s.push_back('\b'); break;
        case 'f': s.push_back('\f'); break;
        case 'n': s.push_back('\n'); break;
        case 'r': s.push_back('\r'); break;
        case 't': s.push_back('\t'); break;
        case 'u': {
          uint32_t cp = 0;
          if (!hex4(cp)) return false;
          if (cp >= 0xD800 && cp < 0xDC00 && text_.substr(pos_, 2) == "\\u") {
            pos_ += 2;
            uint32_t lo = 0;
            if (!hex4(lo)) return false;
            if (lo >= 0xDC00 && lo < 0xE000) cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          appendUtf8(s, cp);
          break;
        }
        default: return fail("invalid escape in string");
      }
    }
  }

  bool parseArray(Json& out, int depth) {
    ++pos_;
    out = Json::array();
    skipSpace();
    if (pos_ < text_.size() && text_[pos_] == ']') { ++pos_; return true; }
    while (true) {
      skipSpace();
      Json v;
      if (!parseValue(v, depth + 1)) return false;
      if (build_) out.asArray().push_back(std::move(v));
      skipSpace();
      if (pos_ >= text_.size()) return fail("unterminated array");
      if (text_[pos_] == ',') { ++pos_; continue; }
      if (text_[pos_] == ']') { ++pos_; return true; }
      return fail("expected ',' or ']' in array");
    }
  }

  bool parseObject(Json& out, int depth) {
    ++pos_;
    out = Json::object();
    skipSpace();
    if (pos_ < text_.size() && text_[pos_] == '}') { ++pos_; return true; }
    while (true) {
      skipSpace();
      if (pos_ >= text_.size() || text_[pos_] != '"') return fail("expected a string key in object");
      std::string key;
      if (!parseString(key)) return false;
      skipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ':') return fail("expected ':' after object key");
      ++pos_;
      skipSpace();
      Json v;
      if (!parseValue(v, depth + 1)) return false;
      if (build_) out.set(std::move(key), std::move(v));
      skipSpace();
      if (pos_ >= text_.size()) return fail("unterminated object");
      if (text_[pos_] == ',') { ++pos_; continue; }
      if (text_[pos_] == '}') { ++pos_; return true; }
      return fail("expected ',' or '}' in object");
    }
  }

  std::string_view text_;
  bool build_ = true;
  size_t pos_ = 0;
  std::string error_;
};

}  // namespace

Result<Json> parseJson(std::string_view text) { return Parser(text, true).parseDocument(); }

Status validateJson(std::string_view text) { return Parser(text, false).parseDocument().status(); }

}  // namespace bf
