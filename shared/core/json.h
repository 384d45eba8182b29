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
  Json(bool b) : type_(Type::Bool), bool_(b) {}
  template <class T, std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Json(T number) : type_(Type::Number), number_(static_cast<double>(number)) {}
  Json(const char* s) : type_(Type::String), string_(s) {}
  Json(std::string s) : type_(Type::String), string_(std::move(s)) {}
  Json(Array a) : type_(Type::Array), array_(std::move(a)) {}

  static Json object() { Json j; j.type_ = Type::Object; return j; }
  static Json array() { Json j; j.type_ = Type::Array; return j; }
  static Json number(double d) { return Json(d); }
  template <class It>
  static Json numbers(It begin, It end) {
    Json j = array();
    for (; begin != end; ++begin) j.array_.emplace_back(static_cast<double>(*begin));
    return j;
  }

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::Null; }
  bool isBool() const { return type_ == Type::Bool; }
  bool isNumber() const { return type_ == Type::Number; }
  bool isString() const { return type_ == Type::String; }
  bool isArray() const { return type_ == Type::Array; }
  bool isObject() const { return type_ == Type::Object; }

  bool asBool() const { return bool_; }
  double asNumber() const { return number_; }
  const std::string& asString() const { return string_; }
  const Array& asArray() const { return array_; }
  Array& asArray() { return array_; }
  const Object& asObject() const { return object_; }
  Object& asObject() { return object_; }
  size_t size() const { return type_ == Type::Array ? array_.size() : object_.size(); }
  const Json& operator[](size_t i) const { return array_[i]; }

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
  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  Array array_;
  Object object_;
};

// Parse JSON text.  On failure the message reads "line L, column C: problem".
Result<Json> parseJson(std::string_view text);

// Shortest round-trip decimal form of a finite double ("1", "0.1", "1e-10").
std::string formatNumber(double d);

}  // namespace bf
