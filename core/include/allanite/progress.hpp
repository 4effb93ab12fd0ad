// Progress reporting for long core work.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <functional>

namespace allanite {

// Called with the fraction done in [0, 1]; returning false cancels the work, which then
// returns ErrorCode::Cancelled. Callers must tolerate being called from a worker thread.
using ProgressFn = std::function<bool(double fraction)>;

// Calls fn if set; true means "go on".
inline bool reportProgress(const ProgressFn& fn, double fraction) { return !fn || fn(fraction); }

}  // namespace allanite
