// SPDX-License-Identifier: GPL-2.0-or-later
// Ensemble EMD (Wu & Huang 2009, Adv. Adapt. Data Anal. 1(1), 1-41): the IMFs are the average
// over members of the EMD of x + beta w_i, with w_i unit white Gaussian noise drawn from the
// stream (seed, i) and beta = noise_strength * std(x).
//
// Every member is decomposed into the same K IMFs. A member whose residue runs out of extrema
// (or meets the energy ratio) before K stops there: its remaining IMFs count as zero in the
// average. Trailing IMFs that no member produced are dropped, so with one member and no noise
// EEMD returns exactly what emd() returns. The residue is x minus the sum of the averaged IMFs
// (it carries the average of the added noise), which makes the decomposition complete.
#include <algorithm>
#include <cmath>
#include <optional>

#include "common.hpp"
#include "ensemble.hpp"
#include "mask.hpp"
#include "rng.hpp"
#include "sift.hpp"
#include "sift/hht/emd.hpp"

namespace sift::hht {

namespace detail {

std::size_t ensemble_imf_count(std::size_t n, std::size_t max_imfs) noexcept {
  if (n <= 3) return 0;
  return (max_imfs == 0 || max_imfs == kUnlimitedImfs) ? auto_imf_count(n) : max_imfs;
}

void accumulate(double* acc, double* acc2, const double* v, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) acc[i] += v[i];
  if (acc2 != nullptr) {
    for (std::size_t i = 0; i < n; ++i) acc2[i] += v[i] * v[i];
  }
}

void finish_std(double* out, const double* acc2, const double* mean, std::size_t n,
                std::size_t count) noexcept {
  const auto c = static_cast<double>(count);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = std::sqrt(std::max(0.0, acc2[i] / c - mean[i] * mean[i]));
  }
}

}  // namespace detail

namespace {

struct Member {
  // The IMF buffer is reserved whole: grown IMF by IMF it would be reallocated five times,
  // each time into fresh pages (31 n doubles first-touched per slot instead of kcap n).
  Member(std::size_t n, std::size_t kcap, const EmdOptions& o) : ws(n, o), y(n), residual(n) {
    imfs.reserve(n * kcap);
  }
  detail::Workspace ws;
  std::vector<double> y;
  std::vector<double> imfs;
  std::vector<double> residual;
  std::vector<ImfStats> stats;
  DecompositionStop why = DecompositionStop::max_imfs;
};

}  // namespace

Decomposition eemd(std::span<const double> x, const EnsembleOptions& opts) {
  opts.validate();
  detail::check_finite(x, "hht::eemd");
  const std::size_t n = x.size();
  const std::size_t kcap = detail::ensemble_imf_count(n, opts.emd.max_imfs);
  std::vector<double> residual(x.begin(), x.end());
  if (kcap == 0) {
    return detail::assemble(x, {}, 0, residual, {}, DecompositionStop::too_few_samples);
  }
  // Masked members share one set of masks, resolved on x (the zero-crossing rule would
  // otherwise pick each member's own).
  std::optional<MaskOptions> mask = opts.mask;
  std::size_t k_max = kcap;
  if (mask) {
    detail::check_mask_length(*mask, n, "hht::eemd");
    detail::Workspace ws(n, opts.emd);
    mask->frequencies = detail::mask_frequencies(x.data(), ws, opts.emd, *mask);
    k_max = detail::mask_count(*mask, mask->frequencies);
  }
  const std::size_t members = opts.ensemble_size;
  const double beta = opts.noise_strength * detail::population_std(x.data(), n);
  std::vector<double> acc(n * k_max, 0.0);
  std::vector<double> acc2(opts.ensemble_std ? n * k_max : 0, 0.0);
  std::vector<detail::StatsVote> votes(k_max);
  std::vector<std::size_t> stop_votes(kDecompositionStopCount, 0);

  detail::ordered_ensemble<Member>(
      members, opts.threads, [&] { return Member(n, kcap, opts.emd); },
      [&](std::size_t i, Member& m) {
        if (beta > 0.0) {
          detail::Rng rng(opts.seed, i);
          rng.fill_normal(m.y.data(), n, beta);
          for (std::size_t j = 0; j < n; ++j) m.y[j] += x[j];
        } else {
          std::copy(x.begin(), x.end(), m.y.begin());
        }
        if (mask) {
          Decomposition d = mask_emd(m.y, opts.emd, *mask);
          m.imfs.assign(d.imfs.data(),
                        d.imfs.data() + d.imfs.size());  // column-major: IMF k at k n
          m.stats = std::move(d.stats);
          m.why = d.stop;
          return;
        }
        detail::VectorSink sink(m.imfs, n);
        m.why = detail::decompose(m.y.data(), n, kcap, opts.emd, m.ws, sink, m.residual.data(),
                                  m.stats);
      },
      [&](std::size_t i, Member& m) {
        for (std::size_t k = 0; k < m.stats.size(); ++k) {
          detail::accumulate(acc.data() + k * n, acc2.empty() ? nullptr : acc2.data() + k * n,
                             m.imfs.data() + k * n, n);
          votes[k].add(m.stats[k]);
        }
        ++stop_votes[static_cast<std::size_t>(m.why)];
        if (opts.progress) opts.progress(i + 1, members);
      });

  std::size_t k_out = k_max;
  while (k_out > 0 && votes[k_out - 1].empty()) --k_out;
  const auto count = static_cast<double>(members);
  std::vector<double> imfs(n * k_out);
  for (std::size_t j = 0; j < n * k_out; ++j) imfs[j] = acc[j] / count;
  std::vector<ImfStats> stats(k_out);
  for (std::size_t k = 0; k < k_out; ++k) {
    const double* c = imfs.data() + k * n;
    for (std::size_t j = 0; j < n; ++j) residual[j] -= c[j];
    stats[k] = votes[k].result();
    const detail::ExtremaCounts e = detail::count_extrema(c, n);
    stats[k].maxima = e.maxima;
    stats[k].minima = e.minima;
    stats[k].zero_crossings = e.zero_crossings;
  }
  // The decomposition's stop: what ended most members.
  std::size_t best = 0;
  for (std::size_t s = 1; s < stop_votes.size(); ++s) {
    if (stop_votes[s] > stop_votes[best]) best = s;
  }
  Decomposition d = detail::assemble(x, imfs, k_out, residual, std::move(stats),
                                     static_cast<DecompositionStop>(best));
  if (opts.ensemble_std) {
    d.imf_std.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k_out));
    for (std::size_t k = 0; k < k_out; ++k) {
      detail::finish_std(d.imf_std.col(static_cast<Eigen::Index>(k)).data(), acc2.data() + k * n,
                         imfs.data() + k * n, n, members);
    }
  }
  return d;
}

}  // namespace sift::hht
