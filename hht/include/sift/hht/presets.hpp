// SPDX-License-Identifier: GPL-2.0-or-later
// EMD settings that reproduce the documented defaults of other tools (docs/conventions-emd.md).
#pragma once

#include <span>
#include <string_view>

#include "sift/hht/options.hpp"

namespace sift::hht {

/// "default" (Sift's own), "rilling" (emd.m), "pyemd" (PyEMD), "libeemd" (libeemd), "emd" (the emd
/// package) and "matlab" (MATLAB's emd). Unknown names throw std::invalid_argument listing the
/// known ones.
[[nodiscard]] EmdOptions preset(std::string_view name);
/// The names preset() knows, in a fixed order.
[[nodiscard]] std::span<const std::string_view> preset_names() noexcept;

}  // namespace sift::hht
