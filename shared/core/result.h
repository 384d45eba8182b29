// Errors as values for the BrainForest core.
//
// Every fallible core function returns Result<T> (or Status when there is no
// value).  The message names the input and the problem; the command-line edge
// prefixes the file name and prints it, the WASM edge turns it into a JS Error.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace bf {

// Status of an operation that produces no value.  Empty message means success.
class [[nodiscard]] Status {
 public:
  Status() = default;
  static Status ok() { return Status(); }
  static Status fail(std::string message) { return Status(std::move(message), true); }
  bool isOk() const { return !failed_; }
  explicit operator bool() const { return !failed_; }
  const std::string& message() const { return message_; }

 private:
  Status(std::string m, bool f) : message_(std::move(m)), failed_(f) {}
  std::string message_;
  bool failed_ = false;
};

// A value or an error message.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  static Result fail(std::string message) {
    Result r;
    r.message_ = std::move(message);
    return r;
  }
  // Carry another result's error over (types differ).
  template <class U>
  static Result failFrom(const Result<U>& other) { return fail(other.message()); }
  static Result failFrom(const Status& other) { return fail(other.message()); }

  bool isOk() const { return value_.has_value(); }
  explicit operator bool() const { return value_.has_value(); }
  const std::string& message() const { return message_; }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }
  Status status() const { return isOk() ? Status::ok() : Status::fail(message_); }

 private:
  Result() = default;
  std::optional<T> value_;
  std::string message_;
};

// Progress callback for long steps: stage name and fraction done in [0, 1].
using ProgressFn = void (*)(void* context, const char* stage, double fraction);
struct Progress {
  ProgressFn fn = nullptr;
  void* context = nullptr;
  void report(const char* stage, double fraction) const {
    if (fn) fn(context, stage, fraction);
  }
};

}  // namespace bf
