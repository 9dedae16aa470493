// SPDX-License-Identifier: GPL-2.0-or-later
// Order masks in the angle domain: the signal resampled to uniform steps of shaft angle, where
// every engine order is a constant frequency, decomposed there with fixed masks, and the IMFs
// mapped back to the original samples. Measured against the time-domain order masks in
// docs/conventions-emd.md#masked-sifting.
#pragma once

#include <functional>
#include <span>

#include "sift/hht/decomposition.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht {

/// A decomposition with the fixed masks it is given (mask_emd, or an ensemble with
/// EnsembleOptions::mask set to them).
using FixedMaskRun = std::function<Decomposition(std::span<const double>, const MaskOptions&)>;

/// x (n samples) resampled by the not-a-knot spline through (shaft_angle, x) to uniform steps
/// of angle, each as fine as the slowest step of order_masks.shaft_angle (no resampled spacing
/// is coarser in time than the original's); `run` decomposes it with order_masks turned into
/// fixed masks, frequencies orders[k] step / (2 pi) cycles per sample, the adaptive rule, the
/// same phases, amplitude and refinements; each IMF is mapped back to x's samples by the same
/// spline and the residue is x minus them (diagnostics against x). std::invalid_argument when
/// the options are invalid, the masks are not order masks, the angle does not turn one way
/// throughout (a shaft at rest: use the time domain), or the resampling would need more than
/// 16 n samples.
[[nodiscard]] Decomposition in_angle_domain(std::span<const double> x,
                                            const MaskOptions& order_masks,
                                            const FixedMaskRun& run);

}  // namespace sift::hht
