// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/fft/types.hpp"

#include <cmath>

#include "check.hpp"

namespace sift::fft {

void Band::validate(std::string_view where) const {
  detail::require(std::isfinite(fmin) && fmin >= 0.0, where, "band.fmin", fmin, "not in [0, inf)");
  detail::require(!std::isnan(fmax) && fmax > fmin, where, "band.fmax", fmax,
                  "not in (fmin = " + detail::format_value(fmin) + ", inf]");
}

}  // namespace sift::fft
