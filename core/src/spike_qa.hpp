// The importer's spike / heavy-tail QA step (spikes.hpp applied to the axes of one file).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "allanite/import.hpp"
#include "allanite/spikes.hpp"

namespace allanite::detail {

using RowRange = std::pair<std::int64_t, std::int64_t>;

// Scans every axis (all rows of the file, before any split), reports through `warn` one "spikes"
// warning per axis with spikes (count, first lines) and one "kurtosis" warning per clearly
// non-Gaussian axis, fills s.signal_shape, and applies options.policy: Remove replaces the spikes
// in `axes` by the running median, Split returns the row clusters [first, last] to drop (merged
// over the axes, which share rows). Every changed or dropped sample goes to s.spike_changes.
// line_of_row maps a 0-based row to its source line (or message index). `scanned`: the axes'
// scanSignal results when the caller has them already (taken over), else they are computed here.
std::vector<RowRange> signalShapeQa(std::vector<std::vector<double>>& axes, const std::vector<std::string>& names,
                                    const SpikeOptions& options,
                                    const std::function<std::int64_t(std::int64_t)>& line_of_row,
                                    const std::function<void(ImportWarning)>& warn, ImportSummary& s,
                                    std::vector<SignalShape>* scanned = nullptr);
// The scanSignal of every axis (what signalShapeQa takes as `scanned`), the axes of long records
// split over two threads when `threads` >= 2 (detail::parseThreads).
std::vector<SignalShape> scanSignals(const std::vector<std::vector<double>>& axes, const SpikeOptions& options,
                                     int threads);

// The half-open row segments [begin, end) minus the dropped clusters [first, last] (sorted);
// empty pieces vanish.
std::vector<RowRange> cutSegments(const std::vector<RowRange>& segments, const std::vector<RowRange>& drops);

}  // namespace allanite::detail
