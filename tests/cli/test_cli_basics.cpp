// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "cli/cli_run.hpp"

using allanite::test::runCli;

TEST(CliBasics, HelpListsCommandsAndExitsZero) {
  auto r = runCli({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("usage: allanite-cli"), std::string::npos);
}

TEST(CliBasics, NoArgumentsIsUsageError) {
  EXPECT_EQ(runCli({}).exit_code, 1);
}

TEST(CliBasics, UnknownCommandIsUsageError) {
  auto r = runCli({"frobnicate"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("allanite: error: unknown command 'frobnicate'"), std::string::npos);
}
