// Internal: short constructor for errors without a file location (noise-model code).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "allanite/error.hpp"

namespace allanite::detail {

inline Error modelError(ErrorCode code, std::string message) {
  Error e;
  e.code = code;
  e.message = std::move(message);
  return e;
}

}  // namespace allanite::detail
