// SHA-256 (FIPS 180-4) for data provenance: project files and reports record the digest of
// every input file so that a changed or swapped file is detected.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"

namespace allanite {

// Incremental SHA-256: update() any number of times, then finish() once.
class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;

  Sha256();
  void update(std::span<const std::uint8_t> bytes);
  void update(std::string_view bytes);
  // The digest of everything passed to update(); the object must not be updated afterwards.
  Digest finish();

 private:
  void compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> h_{};
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

// Lower-case hexadecimal form of a digest (64 characters).
std::string toHex(const Sha256::Digest& digest);

// SHA-256 of a byte string, as 64 lower-case hex characters.
std::string sha256Hex(std::string_view bytes);

// SHA-256 of a file's contents, as 64 lower-case hex characters. Fails with ErrorCode::Io when
// the file cannot be opened or read, Cancelled when progress returns false.
Result<std::string> sha256File(const std::string& path, const ProgressFn& progress = {});

}  // namespace allanite
