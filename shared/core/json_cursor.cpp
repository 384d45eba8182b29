// JsonCursor: a pull reader over validated JSON text (see json_cursor.h).  Numbers are converted with
// parseDouble (core/double_text.h), correctly rounded as parseJson's strtod, so both readers give the same
// doubles.
#include "core/json_cursor.h"

#include <algorithm>
#include <cstdlib>

#include "core/double_text.h"

namespace bf {

void JsonCursor::skipSpace() {
  while (pos_ < text_.size() &&
         (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
    ++pos_;
}

Json::Type JsonCursor::peekType() {
  skipSpace();
  if (pos_ >= text_.size()) return Json::Type::Null;
  switch (text_[pos_]) {
    case '{':
      return Json::Type::Object;
    case '[':
      return Json::Type::Array;
    case '"':
      return Json::Type::String;
    case 't':
    case 'f':
      return Json::Type::Bool;
    case 'n':
      return Json::Type::Null;
    default:
      return Json::Type::Number;
  }
}

void JsonCursor::skipString() {
  ++pos_;  // opening quote
  while (pos_ < text_.size()) {
    const char c = text_[pos_++];
    if (c == '"') return;
    if (c == '\\') ++pos_;
  }
  pos_ = std::min(pos_, text_.size());
}

std::string_view JsonCursor::skipValue() {
  skipSpace();
  const size_t start = pos_;
  if (pos_ >= text_.size()) return {};
  const char c = text_[pos_];
  if (c == '"') {
    skipString();
  } else if (c == '[' || c == '{') {
    // Brackets balance outside strings in valid JSON: count them.
    size_t depth = 0;
    while (pos_ < text_.size()) {
      const char d = text_[pos_];
      if (d == '"') {
        skipString();
        continue;
      }
      ++pos_;
      if (d == '[' || d == '{') ++depth;
      if ((d == ']' || d == '}') && --depth == 0) break;
    }
  } else {
    // A number or a literal: up to the next delimiter (at least one character, so that loops advance).
    ++pos_;
    while (pos_ < text_.size() && text_[pos_] != ',' && text_[pos_] != ']' && text_[pos_] != '}' &&
           text_[pos_] != ' ' && text_[pos_] != '\n' && text_[pos_] != '\r' && text_[pos_] != '\t')
      ++pos_;
  }
  return text_.substr(start, pos_ - start);
}

void JsonCursor::enter() {
  skipSpace();
  if (pos_ < text_.size() && (text_[pos_] == '[' || text_[pos_] == '{')) ++pos_;
  first_ = true;
}

bool JsonCursor::next() {
  skipSpace();
  if (pos_ >= text_.size()) return false;
  const char c = text_[pos_];
  if (c == ']' || c == '}') {
    ++pos_;
    first_ = false;
    return false;
  }
  if (c == ',') {
    ++pos_;
    skipSpace();
    return pos_ < text_.size();
  }
  // The first element (no comma before it); anything else means the text is not valid JSON: stop.
  const bool ok = first_;
  first_ = false;
  return ok;
}

bool JsonCursor::nextMember(std::string& key) {
  if (!next()) return false;
  first_ = false;
  key.clear();
  if (pos_ >= text_.size() || text_[pos_] != '"') return false;
  const size_t start = pos_;
  skipString();
  const std::string_view raw = text_.substr(start, pos_ - start);
  if (raw.find('\\') == std::string_view::npos) {
    if (raw.size() >= 2) key.assign(raw.substr(1, raw.size() - 2));
  } else if (auto decoded = parseJson(raw); decoded && decoded->isString()) {
    key = decoded->asString();  // escapes: decoded exactly as parseJson does
  }
  skipSpace();
  if (pos_ < text_.size() && text_[pos_] == ':') ++pos_;
  skipSpace();
  return true;
}

bool JsonCursor::readNumber(double& out) {
  skipSpace();
  if (pos_ >= text_.size()) return false;
  if (text_[pos_] != '-' && (text_[pos_] < '0' || text_[pos_] > '9')) return false;
  size_t end = pos_ + 1;
  while (end < text_.size() &&
         ((text_[end] >= '0' && text_[end] <= '9') || text_[end] == '.' || text_[end] == 'e' ||
          text_[end] == 'E' || text_[end] == '+' || text_[end] == '-'))
    ++end;
  // Correctly rounded, as parseJson's strtod (core/double_text.h: from_chars natively, strtod in
  // WebAssembly).
  if (!parseDouble(text_.substr(pos_, end - pos_), out)) return false;
  pos_ = end;
  first_ = false;
  return true;
}

std::optional<std::string_view> JsonCursor::member(std::string_view objectText, std::string_view key) {
  JsonCursor cursor(objectText);
  if (cursor.peekType() != Json::Type::Object) return std::nullopt;
  std::optional<std::string_view> found;
  std::string name;
  cursor.enter();
  while (cursor.nextMember(name)) {
    const std::string_view value = cursor.skipValue();
    if (name == key) found = value;
  }
  return found;
}

}  // namespace bf
