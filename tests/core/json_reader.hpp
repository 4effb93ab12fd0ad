// A small strict JSON reader for tests (RFC 8259 subset: no \u surrogate handling needed).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace allanite::test {

struct Json {
  enum class Type { Null, Bool, Number, String, Array, Object } type = Type::Null;
  bool b = false;
  double num = 0.0;
  std::string str;
  std::vector<Json> arr;
  std::map<std::string, Json> obj;

  const Json& operator[](const std::string& k) const {
    static const Json kNull;
    auto it = obj.find(k);
    return it == obj.end() ? kNull : it->second;
  }
  const Json& operator[](std::size_t i) const { return arr.at(i); }
  [[nodiscard]] bool isNull() const { return type == Type::Null; }
};

class JsonReader {
 public:
  // nullopt on any syntax error or trailing garbage; `error` gets the offset.
  static std::optional<Json> parse(std::string_view text, std::size_t* error_at = nullptr) {
    JsonReader r(text);
    Json v;
    r.ws();
    if (!r.value(v)) {
      if (error_at) *error_at = r.i_;
      return std::nullopt;
    }
    r.ws();
    if (r.i_ != text.size()) {
      if (error_at) *error_at = r.i_;
      return std::nullopt;
    }
    return v;
  }

 private:
  explicit JsonReader(std::string_view t) : t_(t) {}
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\r' || t_[i_] == '\t')) ++i_;
  }
  bool lit(std::string_view w) {
    if (t_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }
  bool string(std::string& out) {
    if (i_ >= t_.size() || t_[i_] != '"') return false;
    ++i_;
    while (i_ < t_.size() && t_[i_] != '"') {
      char c = t_[i_++];
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c == '\\') {
        if (i_ >= t_.size()) return false;
        char e = t_[i_++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': {
            if (i_ + 4 > t_.size()) return false;
            unsigned v = 0;
            auto r = std::from_chars(t_.data() + i_, t_.data() + i_ + 4, v, 16);
            if (r.ptr != t_.data() + i_ + 4) return false;
            i_ += 4;
            if (v < 0x80) out += static_cast<char>(v);
            else out += '?';
            break;
          }
          default: return false;
        }
      } else {
        out += c;
      }
    }
    if (i_ >= t_.size()) return false;
    ++i_;
    return true;
  }
  bool value(Json& v) {
    if (i_ >= t_.size()) return false;
    const char c = t_[i_];
    if (c == '{') {
      v.type = Json::Type::Object;
      ++i_;
      ws();
      if (i_ < t_.size() && t_[i_] == '}') return ++i_, true;
      for (;;) {
        ws();
        std::string k;
        if (!string(k)) return false;
        ws();
        if (!lit(":")) return false;
        ws();
        Json e;
        if (!value(e)) return false;
        if (!v.obj.emplace(k, std::move(e)).second) return false;  // duplicate keys are errors here
        ws();
        if (lit("}")) return true;
        if (!lit(",")) return false;
      }
    }
    if (c == '[') {
      v.type = Json::Type::Array;
      ++i_;
      ws();
      if (i_ < t_.size() && t_[i_] == ']') return ++i_, true;
      for (;;) {
        ws();
        Json e;
        if (!value(e)) return false;
        v.arr.push_back(std::move(e));
        ws();
        if (lit("]")) return true;
        if (!lit(",")) return false;
      }
    }
    if (c == '"') {
      v.type = Json::Type::String;
      return string(v.str);
    }
    if (lit("true")) return v.type = Json::Type::Bool, v.b = true, true;
    if (lit("false")) return v.type = Json::Type::Bool, v.b = false, true;
    if (lit("null")) return v.type = Json::Type::Null, true;
    // Number: JSON grammar (no leading '+', no nan/inf, no leading zeros).
    std::size_t s = i_;
    if (t_[i_] == '-') ++i_;
    if (i_ >= t_.size() || !std::isdigit(static_cast<unsigned char>(t_[i_]))) return false;
    if (t_[i_] == '0' && i_ + 1 < t_.size() && std::isdigit(static_cast<unsigned char>(t_[i_ + 1]))) return false;
    while (i_ < t_.size() && (std::isdigit(static_cast<unsigned char>(t_[i_])) || t_[i_] == '.' || t_[i_] == 'e' ||
                              t_[i_] == 'E' || t_[i_] == '+' || t_[i_] == '-'))
      ++i_;
    auto r = std::from_chars(t_.data() + s, t_.data() + i_, v.num);
    if (r.ec != std::errc() || r.ptr != t_.data() + i_) return false;
    v.type = Json::Type::Number;
    return true;
  }

  std::string_view t_;
  std::size_t i_ = 0;
};

}  // namespace allanite::test
