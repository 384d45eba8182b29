// A small JSON value, parser and writer for BrainForest's file formats and
// reports (RFC 8259).  The core may use only the standard library and Eigen,
// so this replaces a third-party JSON library.
//
// Objects keep their keys in insertion order so that written files read in
// the order the format documents them.  Numbers are doubles; the writer emits
// the shortest decimal form that reads back to the same double.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/result.h"

namespace bf {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Array = std::vector<Json>;
  using Member = std::pair<std::string, Json>;
  using Object = std::vector<Member>;

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  template <class T, std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Json(T number) : value_(static_cast<double>(number)) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(Array a) : value_(std::move(a)) {}

  static Json object() { Json j; j.value_ = Object(); return j; }
  static Json array() { Json j; j.value_ = Array(); return j; }
  static Json number(double d) { return Json(d); }
  template <class It>
  static Json numbers(It begin, It end) {
    Json j = array();
    Array& a = std::get<Array>(j.value_);
    for (; begin != end; ++begin) a.emplace_back(static_cast<double>(*begin));
    return j;
  }

  Type type() const { return static_cast<Type>(value_.index()); }
  bool isNull() const { return type() == Type::Null; }
  bool isBool() const { return type() == Type::Bool; }
  bool isNumber() const { return type() == Type::Number; }
  bool isString() const { return type() == Type::String; }
  bool isArray() const { return type() == Type::Array; }
  bool isObject() const { return type() == Type::Object; }

  // Typed access; a value of another type reads as false / 0 / empty.
  bool asBool() const { return isBool() && std::get<bool>(value_); }
  double asNumber() const { return isNumber() ? std::get<double>(value_) : 0.0; }
  const std::string& asString() const;
  const Array& asArray() const;
  const Object& asObject() const;
  // Mutable access turns a value of another type into an empty array / object.
  Array& asArray();
  Object& asObject();
  size_t size() const { return isArray() ? asArray().size() : isObject() ? asObject().size() : 0; }
  const Json& operator[](size_t i) const { return asArray()[i]; }

  // Object access.  find() returns nullptr when the key is absent.
  const Json* find(std::string_view key) const;
  Json* find(std::string_view key);
  // Insert or replace; returns *this for chaining.
  Json& set(std::string key, Json value);
  // Array append; returns *this for chaining.
  Json& push(Json value);

  // Serialize.  indent < 0 writes one line; otherwise pretty-prints with that
  // many spaces, keeping arrays of numbers on one line.
  std::string dump(int indent = -1) const;

 private:
  void dumpTo(std::string& out, int indent, int depth) const;
  // One alternative at a time keeps a node at 40 bytes: a contour stack of
  // 500K points parses into ~1.5M nodes.  Order matches Type.
  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> value_;
};

// Parse JSON text.  On failure the message reads "line L, column C: problem".
Result<Json> parseJson(std::string_view text);

// Check that text is one JSON value, as parseJson would, without building it (memory O(nesting depth)):
// the same grammar and the same failure message.  Readers of big files (contour stacks) validate first,
// then read the text with a JsonCursor (core/json_cursor.h).
[[nodiscard]] Status validateJson(std::string_view text);

// Shortest round-trip decimal form of a finite double ("1", "0.1", "1e-10").
std::string formatNumber(double d);

}  // namespace bf
