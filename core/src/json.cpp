// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/json.hpp"

#include <charconv>
#include <cmath>

#include "allanite/text_format.hpp"

namespace allanite::json {

Value::Value(Array a) : type_(Type::Array), array_(std::move(a)) {}
Value::Value(Object o) : type_(Type::Object), object_(std::move(o)) {}

const Value* Value::find(std::string_view key) const {
  if (type_ != Type::Object) return nullptr;
  for (const auto& m : object_)
    if (m.key == key) return &m.value;
  return nullptr;
}

Value& Value::set(std::string_view key, Value value) {
  if (type_ != Type::Object) *this = object();
  for (auto& m : object_) {
    if (m.key == key) {
      m.value = std::move(value);
      return *this;
    }
  }
  object_.push_back(Member{std::string(key), std::move(value)});
  return *this;
}

Value& Value::push(Value value) {
  if (type_ != Type::Array) *this = array();
  array_.push_back(std::move(value));
  return *this;
}

// ---- writing ----------------------------------------------------------------------------------

namespace {

void writeValue(const Value& v, int indent, int depth, std::string& out) {
  auto newline = [&](int d) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * d), ' ');
  };
  switch (v.type()) {
    case Value::Type::Null: out += "null"; return;
    case Value::Type::Bool: out += v.asBool() ? "true" : "false"; return;
    case Value::Type::Number: out += jsonNumber(v.asNumber()); return;
    case Value::Type::String: out += jsonString(v.asString()); return;
    case Value::Type::Array: {
      if (v.items().empty()) {
        out += "[]";
        return;
      }
      // Arrays of scalars (curve points, lists of names) stay on one line.
      bool flat = true;
      for (const auto& x : v.items()) flat = flat && !x.isArray() && !x.isObject();
      out += '[';
      for (std::size_t i = 0; i < v.items().size(); ++i) {
        if (i) out += indent < 0 || flat ? "," : ",";
        if (flat) {
          if (i && indent >= 0) out += ' ';
        } else {
          newline(depth + 1);
        }
        writeValue(v.items()[i], indent, depth + 1, out);
      }
      if (!flat) newline(depth);
      out += ']';
      return;
    }
    case Value::Type::Object: {
      if (v.members().empty()) {
        out += "{}";
        return;
      }
      out += '{';
      for (std::size_t i = 0; i < v.members().size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        out += jsonString(v.members()[i].key);
        out += indent < 0 ? ":" : ": ";
        writeValue(v.members()[i].value, indent, depth + 1, out);
      }
      newline(depth);
      out += '}';
      return;
    }
  }
}

// ---- parsing ----------------------------------------------------------------------------------

class Parser {
 public:
  Parser(std::string_view text, const std::string& path) : t_(text), path_(path) {}

  Result<Value> document() {
    skipSpace();
    Value v;
    if (!value(v, 0)) return error_;
    skipSpace();
    if (i_ != t_.size()) return fail("unexpected text after the JSON value");
    return v;
  }

 private:
  Error fail(const std::string& what) {
    std::int64_t line = 1, column = 1;
    for (std::size_t k = 0; k < i_ && k < t_.size(); ++k) {
      if (t_[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    error_ = Error::format("corrupt or truncated JSON: " + what, path_, line, column);
    return error_;
  }
  bool failBool(const std::string& what) {
    fail(what);
    return false;
  }

  void skipSpace() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r')) ++i_;
  }

  bool literal(std::string_view word) {
    if (t_.substr(i_, word.size()) != word) return failBool("invalid literal");
    i_ += word.size();
    return true;
  }

  bool value(Value& out, int depth) {
    if (depth > 256) return failBool("nesting too deep");
    if (i_ >= t_.size()) return failBool("unexpected end of the text");
    const char c = t_[i_];
    if (c == '{') return object(out, depth);
    if (c == '[') return array(out, depth);
    if (c == '"') {
      std::string s;
      if (!string(s)) return false;
      out = Value(std::move(s));
      return true;
    }
    if (c == 't') {
      out = Value(true);
      return literal("true");
    }
    if (c == 'f') {
      out = Value(false);
      return literal("false");
    }
    if (c == 'n') {
      out = Value();
      return literal("null");
    }
    return number(out);
  }

  bool number(Value& out) {
    // RFC 8259 grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const std::size_t start = i_;
    auto digits = [&] {
      const std::size_t from = i_;
      while (i_ < t_.size() && t_[i_] >= '0' && t_[i_] <= '9') ++i_;
      return i_ > from;
    };
    if (i_ < t_.size() && t_[i_] == '-') ++i_;
    if (i_ < t_.size() && t_[i_] == '0') {
      ++i_;
    } else if (!digits()) {
      i_ = start;
      return failBool("expected a value");
    }
    if (i_ < t_.size() && t_[i_] == '.') {
      ++i_;
      if (!digits()) return failBool("expected digits after the decimal point");
    }
    if (i_ < t_.size() && (t_[i_] == 'e' || t_[i_] == 'E')) {
      ++i_;
      if (i_ < t_.size() && (t_[i_] == '+' || t_[i_] == '-')) ++i_;
      if (!digits()) return failBool("expected digits in the exponent");
    }
    double v = 0.0;
    auto res = std::from_chars(t_.data() + start, t_.data() + i_, v);
    if (res.ec != std::errc() || !std::isfinite(v)) {
      i_ = start;
      return failBool("number out of range");
    }
    out = Value(v);
    return true;
  }

  static void appendUtf8(std::string& s, std::uint32_t cp) {
    if (cp < 0x80) {
      s += static_cast<char>(cp);
    } else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (cp >> 18));
      s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  bool hex4(std::uint32_t& cp) {
    if (i_ + 4 > t_.size()) return failBool("truncated \\u escape");
    cp = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = t_[i_++];
      cp <<= 4;
      if (h >= '0' && h <= '9') cp |= static_cast<std::uint32_t>(h - '0');
      else if (h >= 'a' && h <= 'f') cp |= static_cast<std::uint32_t>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F') cp |= static_cast<std::uint32_t>(h - 'A' + 10);
      else return failBool("bad \\u escape");
    }
    return true;
  }

  bool string(std::string& s) {
    ++i_;  // opening quote
    while (true) {
      if (i_ >= t_.size()) return failBool("unterminated string");
      const unsigned char c = static_cast<unsigned char>(t_[i_]);
      if (c == '"') {
        ++i_;
        return true;
      }
      if (c < 0x20) return failBool("control character in a string");
      if (c != '\\') {
        s += static_cast<char>(c);
        ++i_;
        continue;
      }
      if (++i_ >= t_.size()) return failBool("unterminated string");
      const char e = t_[i_++];
      switch (e) {
        case '"': s += '"'; break;
        case '\\': s += '\\'; break;
        case '/': s += '/'; break;
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'n': s += '\n'; break;
        case 'r': s += '\r'; break;
        case 't': s += '\t'; break;
        case 'u': {
          std::uint32_t cp = 0;
          if (!hex4(cp)) return false;
          if (cp >= 0xD800 && cp < 0xDC00 && i_ + 1 < t_.size() && t_[i_] == '\\' && t_[i_ + 1] == 'u') {
            i_ += 2;
            std::uint32_t lo = 0;
            if (!hex4(lo)) return false;
            if (lo < 0xDC00 || lo > 0xDFFF) return failBool("bad surrogate pair");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xD800 && cp < 0xE000) {
            return failBool("lone surrogate");
          }
          appendUtf8(s, cp);
          break;
        }
        default: return failBool("bad escape in a string");
      }
    }
  }

  bool array(Value& out, int depth) {
    ++i_;
    out = Value::array();
    skipSpace();
    if (i_ < t_.size() && t_[i_] == ']') {
      ++i_;
      return true;
    }
    while (true) {
      skipSpace();
      Value item;
      if (!value(item, depth + 1)) return false;
      out.push(std::move(item));
      skipSpace();
      if (i_ >= t_.size()) return failBool("unterminated array");
      if (t_[i_] == ',') {
        ++i_;
        continue;
      }
      if (t_[i_] == ']') {
        ++i_;
        return true;
      }
      return failBool("expected , or ] in an array");
    }
  }

  bool object(Value& out, int depth) {
    ++i_;
    out = Value::object();
    skipSpace();
    if (i_ < t_.size() && t_[i_] == '}') {
      ++i_;
      return true;
    }
    while (true) {
      skipSpace();
      if (i_ >= t_.size() || t_[i_] != '"') return failBool(i_ >= t_.size() ? "unterminated object" : "expected a key");
      std::string key;
      if (!string(key)) return false;
      skipSpace();
      if (i_ >= t_.size() || t_[i_] != ':') return failBool("expected : after a key");
      ++i_;
      skipSpace();
      Value v;
      if (!value(v, depth + 1)) return false;
      out.set(key, std::move(v));
      skipSpace();
      if (i_ >= t_.size()) return failBool("unterminated object");
      if (t_[i_] == ',') {
        ++i_;
        continue;
      }
      if (t_[i_] == '}') {
        ++i_;
        return true;
      }
      return failBool("expected , or } in an object");
    }
  }

  std::string_view t_;
  const std::string& path_;
  std::size_t i_ = 0;
  Error error_;
};

const Value& emptyObject() {
  static const Value v = Value::object();
  return v;
}
const Value& emptyArray() {
  static const Value v = Value::array();
  return v;
}

}  // namespace

std::string write(const Value& value, int indent) {
  std::string out;
  writeValue(value, indent, 0, out);
  if (indent >= 0) out += '\n';
  return out;
}

Result<Value> parse(std::string_view text, const std::string& path) { return Parser(text, path).document(); }

// ---- reading fields ---------------------------------------------------------------------------

void Reader::fail(const std::string& path, const std::string& what) {
  if (error_.empty()) error_ = path + ": " + what;
}

double Reader::number(const Value& o, std::string_view key, const std::string& path, bool optional, double fallback) {
  const Value* v = o.find(key);
  if (v && v->isNumber()) return v->asNumber();
  if (v && v->isNull()) return std::nan("");  // written for NaN
  if (!v && optional) return fallback;
  fail(child(path, key), v ? "expected a number" : "missing number");
  return fallback;
}

std::int64_t Reader::integer(const Value& o, std::string_view key, const std::string& path, bool optional,
                             std::int64_t fallback) {
  const Value* v = o.find(key);
  if (v && v->isNumber()) {
    const double d = v->asNumber();
    if (d == std::floor(d) && std::abs(d) < 9.0e15) return static_cast<std::int64_t>(d);
  }
  if (!v && optional) return fallback;
  fail(child(path, key), v ? "expected an integer" : "missing integer");
  return fallback;
}

std::string Reader::string(const Value& o, std::string_view key, const std::string& path, bool optional) {
  const Value* v = o.find(key);
  if (v && v->isString()) return v->asString();
  if (!v && optional) return {};
  fail(child(path, key), v ? "expected a string" : "missing string");
  return {};
}

bool Reader::boolean(const Value& o, std::string_view key, const std::string& path, bool optional, bool fallback) {
  const Value* v = o.find(key);
  if (v && v->isBool()) return v->asBool();
  if (!v && optional) return fallback;
  fail(child(path, key), v ? "expected true or false" : "missing true/false");
  return fallback;
}

const Value& Reader::object(const Value& o, std::string_view key, const std::string& path, bool optional) {
  const Value* v = o.find(key);
  if (v && v->isObject()) return *v;
  if (!(!v && optional)) fail(child(path, key), v ? "expected an object" : "missing object");
  return emptyObject();
}

const Value& Reader::array(const Value& o, std::string_view key, const std::string& path, bool optional) {
  const Value* v = o.find(key);
  if (v && v->isArray()) return *v;
  if (!(!v && optional)) fail(child(path, key), v ? "expected an array" : "missing array");
  return emptyArray();
}

std::vector<std::string> Reader::strings(const Value& o, std::string_view key, const std::string& path, bool optional) {
  std::vector<std::string> out;
  const Value& a = array(o, key, path, optional);
  for (std::size_t i = 0; i < a.items().size(); ++i) {
    if (!a.items()[i].isString()) {
      fail(child(child(path, key), i), "expected a string");
      return out;
    }
    out.push_back(a.items()[i].asString());
  }
  return out;
}

std::vector<double> Reader::numbers(const Value& o, std::string_view key, const std::string& path, bool optional) {
  std::vector<double> out;
  const Value& a = array(o, key, path, optional);
  for (std::size_t i = 0; i < a.items().size(); ++i) {
    if (!a.items()[i].isNumber()) {
      fail(child(child(path, key), i), "expected a number");
      return out;
    }
    out.push_back(a.items()[i].asNumber());
  }
  return out;
}

}  // namespace allanite::json
