// Internal switch of the streaming statistics' vector kernels (tests only).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace allanite::detail {

// false: StreamingAllan's sums take the portable kernels (no AVX2) from the next block
// on, as on a processor without them; true (the default): the fastest the processor has.
void setStreamingVectorKernels(bool on);

}  // namespace allanite::detail
