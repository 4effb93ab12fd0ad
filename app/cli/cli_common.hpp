// Shared pieces of the allanite-cli subcommands: exit codes, argument cursor, output.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"

namespace allanite::cli {

enum ExitCode : int { kExitOk = 0, kExitUsage = 1, kExitInput = 2, kExitComputation = 3, kExitCancelled = 4 };

// The options of one subcommand. Options are taken out by name; what is left is the
// positional arguments. Both "--opt value" and "--opt=value" are accepted.
class Args {
 public:
  explicit Args(std::vector<std::string> args) : args_(std::move(args)) {}

  bool flag(std::string_view name);                                  // removes it; true if present
  std::optional<std::string> value(std::string_view name);           // last occurrence wins
  std::vector<std::string> values(std::string_view name);            // every occurrence, in order
  // After every option was taken: the positionals, or nullopt with `unknown` set to the
  // first leftover "--x" (a lone "-" is a positional; "--" ends options).
  std::optional<std::vector<std::string>> positionals(std::string* unknown) const;
  // After every option was taken: the positionals, or a Usage error naming the option that
  // lacked its value or the first unknown option.
  [[nodiscard]] Result<std::vector<std::string>> operands() const;
  [[nodiscard]] bool missingValue() const { return !missing_.empty(); }
  [[nodiscard]] const std::string& missingValueName() const { return missing_; }

 private:
  std::vector<std::string> args_;
  std::string missing_;
};

// "allanite: error: FILE:LINE: message" on stderr.
void printError(const Error& error);
void printUsageError(std::string_view message);

// Exit code for an error from core.
int exitCodeFor(const Error& error);

// Forwards to allanite::formatNumber / allanite::jsonString (core/include/allanite/text_format.hpp).
std::string formatNumber(double value, int digits = 10);
// JSON string literal with escapes.
std::string jsonString(std::string_view text);

// Parses a finite double with std::from_chars (locale-free); nullopt on junk.
std::optional<double> parseDouble(std::string_view text);

// Writes text to path, or to stdout for "" or "-". False (with an error printed) on failure.
bool writeOutput(const std::string& path, const std::string& text);

// A subcommand: registered from its own .cpp through a static Command object.
struct Command {
  using Fn = int (*)(Args&);
  Command(const char* name, const char* summary, Fn fn);
  const char* name;
  const char* summary;
  Fn fn;
};
const std::vector<const Command*>& commands();

}  // namespace allanite::cli
