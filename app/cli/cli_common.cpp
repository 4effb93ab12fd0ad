// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_common.hpp"

#include "allanite/text_format.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>

namespace allanite::cli {
namespace {

// Matches "--name" or "--name=..."; sets `inline_value` for the second form.
bool matches(const std::string& arg, std::string_view name, std::optional<std::string>* inline_value) {
  if (arg.size() < name.size() || arg.compare(0, name.size(), name) != 0) return false;
  if (arg.size() == name.size()) return true;
  if (arg[name.size()] != '=') return false;
  if (inline_value) *inline_value = arg.substr(name.size() + 1);
  return true;
}

std::vector<const Command*>& registry() {
  static std::vector<const Command*> list;
  return list;
}

}  // namespace

bool Args::flag(std::string_view name) {
  bool found = false;
  for (auto it = args_.begin(); it != args_.end();) {
    if (*it == "--") break;
    if (*it == name) {
      found = true;
      it = args_.erase(it);
    } else {
      ++it;
    }
  }
  return found;
}

std::optional<std::string> Args::value(std::string_view name) {
  auto all = values(name);
  if (all.empty()) return std::nullopt;
  return all.back();
}

std::vector<std::string> Args::values(std::string_view name) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args_.size();) {
    if (args_[i] == "--") break;
    std::optional<std::string> inline_value;
    if (!matches(args_[i], name, &inline_value)) {
      ++i;
      continue;
    }
    if (inline_value) {
      out.push_back(*inline_value);
      args_.erase(args_.begin() + static_cast<std::ptrdiff_t>(i));
    } else if (i + 1 < args_.size()) {
      out.push_back(args_[i + 1]);
      args_.erase(args_.begin() + static_cast<std::ptrdiff_t>(i), args_.begin() + static_cast<std::ptrdiff_t>(i) + 2);
    } else {
      missing_ = std::string(name);
      args_.erase(args_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  return out;
}

std::optional<std::vector<std::string>> Args::positionals(std::string* unknown) const {
  std::vector<std::string> out;
  bool options_done = false;
  for (const auto& a : args_) {
    if (!options_done && a == "--") {
      options_done = true;
      continue;
    }
    if (!options_done && a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
      if (unknown) *unknown = a;
      return std::nullopt;
    }
    out.push_back(a);
  }
  return out;
}

Result<std::vector<std::string>> Args::operands() const {
  if (missingValue()) return Error::usage("option " + missing_ + " needs a value");
  std::string unknown;
  auto files = positionals(&unknown);
  if (!files) return Error::usage("unknown option '" + unknown + "'");
  return std::move(*files);
}

void printError(const Error& error) {
  std::cerr << "allanite: error: " << error.toString() << '\n';
}

void printUsageError(std::string_view message) {
  std::cerr << "allanite: error: " << message << "\n(see allanite-cli --help)\n";
}

int exitCodeFor(const Error& error) {
  switch (error.code) {
    case ErrorCode::Usage: return kExitUsage;
    case ErrorCode::Cancelled: return kExitCancelled;
    case ErrorCode::Computation: return kExitComputation;
    default: return kExitInput;
  }
}

std::string formatNumber(double value, int digits) { return allanite::formatNumber(value, digits); }

std::string jsonString(std::string_view text) { return allanite::jsonString(text); }

std::optional<double> parseDouble(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double v = 0;
  auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool writeOutput(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    std::cout.flush();
    return static_cast<bool>(std::cout);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out << text;
  if (!out) {
    printError(Error::io("cannot write the output file", path));
    return false;
  }
  return true;
}

Command::Command(const char* n, const char* s, Fn f) : name(n), summary(s), fn(f) { registry().push_back(this); }

const std::vector<const Command*>& commands() { return registry(); }

}  // namespace allanite::cli
