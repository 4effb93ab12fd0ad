// Error and Result: the value-or-error type every core entry point returns.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace allanite {

enum class ErrorCode {
  Io,           // missing, unreadable, a directory, read failure
  Encoding,     // UTF-16 without support, binary data, NUL bytes
  Layout,       // no data, wrong field count, column mismatch between files
  Number,       // a field that is not a valid number
  Time,         // time column problems under the "stop" policy
  Usage,        // invalid option or argument (e.g. rate <= 0)
  TooShort,     // not enough samples for the requested statistic
  Computation,  // numeric failure (fit did not converge, ...)
  Cancelled,    // the progress callback returned false
  Format,       // project/JSON/other structured file problems
};

// A failure with its location in a user file; line and column are 1-based, 0 when unknown.
struct Error {
  ErrorCode code = ErrorCode::Io;
  std::string message;
  std::string path;
  std::int64_t line = 0;
  std::int64_t column = 0;

  // Factories, one per code, so that call sites name what went wrong instead of building
  // Error{...} literals (path, line and column: empty / 0 when unknown).
  static Error make(ErrorCode code, std::string message, std::string path = {}, std::int64_t line = 0,
                    std::int64_t column = 0) {
    return Error{code, std::move(message), std::move(path), line, column};
  }
  static Error io(std::string message, std::string path = {}) { return make(ErrorCode::Io, std::move(message), std::move(path)); }
  static Error encoding(std::string message, std::string path = {}, std::int64_t line = 0, std::int64_t column = 0) {
    return make(ErrorCode::Encoding, std::move(message), std::move(path), line, column);
  }
  static Error layout(std::string message, std::string path = {}, std::int64_t line = 0, std::int64_t column = 0) {
    return make(ErrorCode::Layout, std::move(message), std::move(path), line, column);
  }
  static Error number(std::string message, std::string path = {}, std::int64_t line = 0, std::int64_t column = 0) {
    return make(ErrorCode::Number, std::move(message), std::move(path), line, column);
  }
  static Error time(std::string message, std::string path = {}, std::int64_t line = 0, std::int64_t column = 0) {
    return make(ErrorCode::Time, std::move(message), std::move(path), line, column);
  }
  static Error usage(std::string message, std::string path = {}) {
    return make(ErrorCode::Usage, std::move(message), std::move(path));
  }
  static Error tooShort(std::string message, std::string path = {}) {
    return make(ErrorCode::TooShort, std::move(message), std::move(path));
  }
  static Error computation(std::string message) { return make(ErrorCode::Computation, std::move(message)); }
  static Error cancelled(std::string path = {}) { return make(ErrorCode::Cancelled, "cancelled", std::move(path)); }
  static Error format(std::string message, std::string path = {}, std::int64_t line = 0, std::int64_t column = 0) {
    return make(ErrorCode::Format, std::move(message), std::move(path), line, column);
  }

  // "path:line:column: message" with the empty parts left out.
  [[nodiscard]] std::string toString() const {
    std::string s;
    if (!path.empty()) {
      s += path;
      if (line > 0) {
        s += ':' + std::to_string(line);
        if (column > 0) s += ':' + std::to_string(column);
      }
      s += ": ";
    }
    s += message;
    return s;
  }
};

// Value or Error (g++ 12 has no std::expected in C++20).
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}      // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  [[nodiscard]] const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result for operations that return nothing on success.
struct Ok {};
using Status = Result<Ok>;

}  // namespace allanite
