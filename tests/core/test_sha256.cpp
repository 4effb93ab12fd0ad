// SHA-256 against the FIPS 180-2 appendix B vectors and against coreutils sha256sum.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "allanite/sha256.hpp"

using allanite::Sha256;
using allanite::sha256File;
using allanite::sha256Hex;
using allanite::toHex;

TEST(Sha256, Fips180_2OneBlockMessage) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, Fips180_2MultiBlockMessage) {
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, Fips180_2MillionA) {
  Sha256 h;
  const std::string chunk(1000, 'a');
  for (int i = 0; i < 1000; ++i) h.update(chunk);
  EXPECT_EQ(toHex(h.finish()), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, EmptyMessage) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, IncrementalEqualsOneShotAcrossBlockBoundaries) {
  std::mt19937 rng(42);
  std::string msg(300, '\0');
  for (auto& c : msg) c = static_cast<char>(rng() & 0xff);
  for (std::size_t len : {0u, 1u, 55u, 56u, 57u, 63u, 64u, 65u, 119u, 120u, 128u, 300u}) {
    const std::string m = msg.substr(0, len);
    const std::string whole = sha256Hex(m);
    for (std::size_t split : {std::size_t{1}, std::size_t{7}, std::size_t{64}}) {
      Sha256 h;
      for (std::size_t i = 0; i < m.size(); i += split) h.update(std::string_view(m).substr(i, split));
      EXPECT_EQ(toHex(h.finish()), whole) << "len " << len << " split " << split;
    }
  }
}

TEST(Sha256, FileMatchesCoreutils) {
  namespace fs = std::filesystem;
  const fs::path p = fs::temp_directory_path() / ("allanite-sha-" + std::to_string(::getpid()) + ".bin");
  std::mt19937 rng(7);
  {
    std::ofstream out(p, std::ios::binary);
    for (int i = 0; i < 3'000'000 + 17; ++i) out.put(static_cast<char>(rng() & 0xff));  // > 1 read buffer
  }
  auto got = sha256File(p.string());
  ASSERT_TRUE(got.ok()) << got.error().toString();
  std::string cmd = "sha256sum '" + p.string() + "'";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr) << "sha256sum (coreutils) is required";
  char buf[65] = {};
  ASSERT_EQ(std::fread(buf, 1, 64, pipe), 64u);
  ASSERT_EQ(::pclose(pipe), 0);
  EXPECT_EQ(*got, std::string(buf, 64));

  int calls = 0;
  auto cancelled = sha256File(p.string(), [&](double) { return ++calls < 0; });
  ASSERT_FALSE(cancelled.ok());
  EXPECT_EQ(cancelled.error().code, allanite::ErrorCode::Cancelled);
  fs::remove(p);
}

TEST(Sha256, MissingFileAndDirectoryAreIoErrors) {
  auto missing = sha256File("/nonexistent/allanite/file.csv");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, allanite::ErrorCode::Io);
  EXPECT_EQ(missing.error().path, "/nonexistent/allanite/file.csv");
  auto dir = sha256File(std::filesystem::temp_directory_path().string());
  ASSERT_FALSE(dir.ok());
  EXPECT_EQ(dir.error().code, allanite::ErrorCode::Io);
}
