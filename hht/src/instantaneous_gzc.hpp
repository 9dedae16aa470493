// SPDX-License-Identifier: GPL-2.0-or-later
// The generalised zero-crossing estimate, called by hht::instantaneous.
#pragma once

#include <span>

#include "sift/hht/instantaneous.hpp"

namespace sift::hht::detail {

/// Fills t.amplitude, t.phase and t.frequency of x (n >= 3) by the generalised zero crossing
/// (docs/conventions-hht.md, "Generalised zero crossing"). Flags are left to the caller.
void gzc(std::span<const double> x, const InstantaneousOptions& opts, InstantaneousTrack& t);

}  // namespace sift::hht::detail
