// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/hht/interpolation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "check.hpp"
#include "spline.hpp"

namespace sift::hht {

std::vector<double> interpolate(Spline kind, std::span<const double> t, std::span<const double> v,
                                std::span<const double> query) {
  constexpr const char* kWhere = "hht::interpolate";
  if (t.empty() || t.size() != v.size()) {
    detail::fail(kWhere, "t.size()", t.size(),
                 "and v.size() = " + detail::format_value(v.size()) + " must be equal and >= 1");
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(kWhere) + ": knot " + detail::format_value(i) +
                                  " is not finite");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument(std::string(kWhere) + ": t[" + detail::format_value(i) +
                                  "] not greater than t[" + detail::format_value(i - 1) +
                                  "] (t must be strictly increasing)");
    }
  }
  detail::PiecewiseCubic p(t.size() + 3);
  p.build(kind, t.data(), v.data(), t.size());
  std::vector<double> out(query.size());
  for (std::size_t i = 0; i < query.size(); ++i) out[i] = p(query[i]);
  return out;
}

}  // namespace sift::hht
