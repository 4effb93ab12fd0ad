// A small Qt-free JSON document model for Allanite's own files (results, projects): an ordered
// object (keys keep their insertion order), exact numbers (shortest round trip; NaN and
// infinities are written as null), a strict parser that reports line and column, and a field
// reader that names the JSON path of the first problem ("results.runs[1].axes[0].curve[3]").
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "allanite/error.hpp"

namespace allanite::json {

struct Member;

class Value {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Array = std::vector<Value>;
  using Object = std::vector<Member>;

  Value() = default;
  Value(std::nullptr_t) {}                                              // NOLINT(google-explicit-constructor)
  Value(bool b) : type_(Type::Bool), bool_(b) {}                        // NOLINT
  Value(double d) : type_(Type::Number), number_(d) {}                  // NOLINT
  Value(int i) : type_(Type::Number), number_(i) {}                     // NOLINT
  Value(std::int64_t i) : type_(Type::Number), number_(static_cast<double>(i)) {}  // NOLINT
  Value(const char* s) : type_(Type::String), string_(s) {}             // NOLINT
  Value(std::string s) : type_(Type::String), string_(std::move(s)) {}  // NOLINT
  Value(std::string_view s) : type_(Type::String), string_(s) {}        // NOLINT
  Value(Array a);                                                       // NOLINT
  Value(Object o);                                                      // NOLINT
  static Value array() { return Value(Array{}); }
  static Value object() { return Value(Object{}); }

  [[nodiscard]] Type type() const { return type_; }
  [[nodiscard]] bool isNull() const { return type_ == Type::Null; }
  [[nodiscard]] bool isBool() const { return type_ == Type::Bool; }
  [[nodiscard]] bool isNumber() const { return type_ == Type::Number; }
  [[nodiscard]] bool isString() const { return type_ == Type::String; }
  [[nodiscard]] bool isArray() const { return type_ == Type::Array; }
  [[nodiscard]] bool isObject() const { return type_ == Type::Object; }

  [[nodiscard]] bool asBool() const { return bool_; }
  [[nodiscard]] double asNumber() const { return number_; }
  [[nodiscard]] const std::string& asString() const { return string_; }
  [[nodiscard]] const Array& items() const { return array_; }
  [[nodiscard]] const Object& members() const { return object_; }

  // Object access: the member's value or nullptr.
  [[nodiscard]] const Value* find(std::string_view key) const;
  // Object: sets (or replaces) a member, keeping the first position; returns *this.
  Value& set(std::string_view key, Value value);
  // Array: appends; returns *this.
  Value& push(Value value);
  [[nodiscard]] std::size_t size() const { return isArray() ? array_.size() : object_.size(); }

 private:
  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  Array array_;
  Object object_;
};

struct Member {
  std::string key;
  Value value;
};

// The JSON text: `indent` spaces per level ("key": value), or compact with indent < 0.
std::string write(const Value& value, int indent = 4);

// Parses one JSON document (RFC 8259; UTF-8 passed through, \u escapes decoded). Fails with
// ErrorCode::Format naming `path` and the line and column of the problem; the message says
// "corrupt or truncated JSON". Depth is limited (256) so that hostile input cannot overflow.
Result<Value> parse(std::string_view text, const std::string& path = {});

// A number or null (NaN) for optional doubles.
inline Value number(double v) { return Value(v); }

// Reads fields with type checks; the first problem is kept with its JSON path.
class Reader {
 public:
  [[nodiscard]] bool failed() const { return !error_.empty(); }
  [[nodiscard]] const std::string& error() const { return error_; }
  void fail(const std::string& path, const std::string& what);

  // Missing keys fail unless `optional` (then the fallback is returned). null reads as NaN.
  double number(const Value& o, std::string_view key, const std::string& path, bool optional = false, double fallback = 0.0);
  std::int64_t integer(const Value& o, std::string_view key, const std::string& path, bool optional = false,
                       std::int64_t fallback = 0);
  std::string string(const Value& o, std::string_view key, const std::string& path, bool optional = false);
  bool boolean(const Value& o, std::string_view key, const std::string& path, bool optional = false, bool fallback = false);
  // The member (an object / array) or an empty one after a failure or when optional and missing.
  const Value& object(const Value& o, std::string_view key, const std::string& path, bool optional = false);
  const Value& array(const Value& o, std::string_view key, const std::string& path, bool optional = false);
  std::vector<std::string> strings(const Value& o, std::string_view key, const std::string& path, bool optional = false);
  std::vector<double> numbers(const Value& o, std::string_view key, const std::string& path, bool optional = false);

 private:
  std::string error_;
};

// "path.key", "path[i]".
inline std::string child(const std::string& path, std::string_view key) { return path + "." + std::string(key); }
inline std::string child(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

}  // namespace allanite::json
