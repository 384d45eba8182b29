// A pull reader over JSON text that validateJson (core/json.h) accepted: values are visited in file order
// and numbers converted where they lie, without building a Json tree.  Readers of big files use it so that
// their memory is the text plus what they keep (a contour stack's points go straight into its vectors),
// not the ~10x of a document tree.
//
// The cursor trusts the text's syntax (validate first); on text that is not valid JSON it never reads out
// of bounds and every loop ends, but what it returns is unspecified.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/json.h"

namespace bf {

class JsonCursor {
 public:
  explicit JsonCursor(std::string_view text) : text_(text) {}

  // Type of the value at the cursor (whitespace skipped); Null also at the end of the text.
  Json::Type peekType();
  // Skip the value at the cursor; returns its text (for parseJson of a small value, or a later pass).
  std::string_view skipValue();

  // Arrays: enter() consumes '[' (or '{'); then next() is true while an element follows (consuming the ','
  // before it) and false at the closing bracket (consumed).  Objects: nextMember(key) likewise, reading the
  // key and the ':' so that the cursor is at the member's value.
  void enter();
  bool next();
  bool nextMember(std::string& key);

  // The number at the cursor (exactly as parseJson converts it); false, cursor unmoved, if it is not one.
  bool readNumber(double& out);

  size_t position() const { return pos_; }

  // The text of member `key` of the object `objectText` (its last occurrence, as parseJson keeps), or
  // nothing when objectText is not an object or has no such member.
  static std::optional<std::string_view> member(std::string_view objectText, std::string_view key);

 private:
  void skipSpace();
  void skipString();

  std::string_view text_;
  size_t pos_ = 0;
  bool first_ = false;  // just entered: the next element has no ',' before it
};

}  // namespace bf
