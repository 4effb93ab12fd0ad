// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/series.hpp"

namespace allanite {

std::string_view dataKindName(DataKind kind) {
  switch (kind) {
    case DataKind::Rate: return "rate";
    case DataKind::Increment: return "increment";
    case DataKind::Phase: return "phase";
  }
  return "rate";
}

std::optional<DataKind> parseDataKind(std::string_view name) {
  if (name == "rate") return DataKind::Rate;
  if (name == "increment") return DataKind::Increment;
  if (name == "phase") return DataKind::Phase;
  return std::nullopt;
}

const Axis* Run::axis(std::string_view axis_name) const {
  for (const auto& a : axes)
    if (a.name == axis_name) return &a;
  return nullptr;
}

}  // namespace allanite
