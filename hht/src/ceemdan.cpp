// SPDX-License-Identifier: GPL-2.0-or-later
// Complete ensemble EMD with adaptive noise, in two forms. E_k(.) is the k-th EMD mode,
// M(y) = y - E_1(y) the local mean, <.> the average over members, w_i unit white Gaussian noise
// from stream (seed, i), eps = noise_strength.
//
// CEEMDAN (Torres, Colominas, Schlotthauer & Flandrin 2011, ICASSP 4144-4147):
//   IMF_1 = < E_1(x + beta w_i) >,                  r_1 = x - IMF_1,
//   IMF_k = < E_1(r_{k-1} + beta E_{k-1}(w_i)) >,   r_k = r_{k-1} - IMF_k,
//   with beta = eps std(x) at every stage (the paper's eps_k = eps_0).
// ICEEMDAN (Colominas, Schlotthauer & Torres 2014, Biomed. Signal Process. Control 14, 19-29):
//   r_1 = < M(x + beta_0 E_1(w_i)) >,               IMF_1 = x - r_1,
//   r_k = < M(r_{k-1} + beta_{k-1} E_k(w_i)) >,      IMF_k = r_{k-1} - r_k,
//   with beta_0 = eps std(x) / std(E_1(w_i)) and beta_k = eps std(r_k).
//
// Stages run while the residue has at least three extrema (and the energy ratio, if set, is not
// met), up to max_imfs (automatic: floor(log2 n) - 1). Within a stage every member contributes,
// so every member yields the same number of IMFs. A member whose perturbed residue has too few
// extrema contributes E_1 = 0 (M = its input); a noise realisation whose modes run out adds no
// more noise. Each member keeps its own noise residue (n doubles per member) from stage to
// stage, so that E_k(w_i) costs one more sifting per stage.
#include <algorithm>
#include <cmath>
#include <optional>

#include "common.hpp"
#include "ensemble.hpp"
#include "mask.hpp"
#include "numpy_sum.hpp"
#include "rng.hpp"
#include "sift.hpp"
#include "sift/hht/emd.hpp"

namespace sift::hht {
namespace {

enum class Variant { ceemdan, iceemdan };

struct Member {
  Member(std::size_t n, const EmdOptions& o, const std::optional<MaskOptions>& mask)
      : ws(n, o), y(n), mode(n), out(n) {
    if (mask) scratch.emplace(n, mask->phases);
  }
  detail::Workspace ws;
  std::vector<double> y, mode, out;
  std::optional<detail::MaskScratch> scratch;  // masked stages only
  ImfStats stats;
  bool sifted = false;
};

Decomposition complete_ensemble(std::span<const double> x, const EnsembleOptions& opts,
                                Variant variant, const char* fn) {
  opts.validate();
  detail::check_finite(x, fn);
  const std::size_t n = x.size();
  std::size_t kcap = detail::ensemble_imf_count(n, opts.emd.max_imfs);
  // Masked stages: stage k extracts E_1 with mask k, the masks resolved once on x.
  std::optional<MaskOptions> mask = opts.mask;
  if (mask && n > 3) {
    detail::check_mask_length(*mask, n, fn);
    detail::Workspace ws(n, opts.emd);
    mask->frequencies = detail::mask_frequencies(x.data(), ws, opts.emd, *mask);
    kcap = std::min(kcap, detail::mask_count(*mask, mask->frequencies));
  }
  std::vector<double> r(x.begin(), x.end());
  std::vector<double> imfs;
  std::vector<ImfStats> stats;
  std::vector<double> stds;
  if (kcap == 0) {
    return detail::assemble(x, imfs, 0, r, {}, DecompositionStop::too_few_samples);
  }
  const std::size_t members = opts.ensemble_size;
  const double eps = opts.noise_strength;
  const double sigma_x = detail::population_std(x.data(), n);
  const double ex = detail::sum_squares(x.data(), n);
  std::vector<double> noise(members * n);  // per-member noise residue
  std::vector<double> acc(n), acc2(opts.ensemble_std ? n : 0);
  std::vector<double> next(n);
  const std::size_t progress_total = members * kcap;
  DecompositionStop stop = DecompositionStop::max_imfs;

  for (std::size_t k = 0; k < kcap; ++k) {
    if (!detail::count_extrema(r.data(), n).siftable()) {
      stop = DecompositionStop::few_extrema;
      break;
    }
    if (k > 0 && detail::residue_ends(r.data(), n, opts.emd, ex, stop)) break;
    std::fill(acc.begin(), acc.end(), 0.0);
    std::fill(acc2.begin(), acc2.end(), 0.0);
    const double sigma_r =
        variant == Variant::iceemdan && k > 0 ? detail::population_std(r.data(), n) : 0.0;
    // Fixed masks: the emd package's amplitude rule, amplitude x std of x, then of IMF k - 1.
    const double mask_amp =
        mask ? mask->amplitude * (k == 0 ? detail::numpy_std(x.data(), n)
                                         : detail::numpy_std(imfs.data() + (k - 1) * n, n))
             : 0.0;
    detail::StatsVote vote;
    detail::ordered_ensemble<Member>(
        members, opts.threads, [&] { return Member(n, opts.emd, mask); },
        [&](std::size_t i, Member& m) {
          double* w = noise.data() + i * n;
          if (k == 0) {
            detail::Rng rng(opts.seed, i);
            rng.fill_normal(w, n, 1.0);
          }
          // The noise term of this stage: w itself (CEEMDAN, first stage) or its next mode.
          const double* term = w;
          if (variant == Variant::iceemdan || k > 0) {
            const detail::SiftResult s = detail::sift_imf(w, m.mode.data(), m.ws, opts.emd);
            if (s.extracted) {
              for (std::size_t j = 0; j < n; ++j) w[j] -= m.mode[j];
            } else {
              std::fill(m.mode.begin(), m.mode.end(), 0.0);
            }
            term = m.mode.data();
          }
          double beta = eps * sigma_x;
          if (variant == Variant::iceemdan) {
            if (k == 0) {
              const double s = detail::population_std(term, n);
              beta = s > 0.0 ? eps * sigma_x / s : 0.0;
            } else {
              beta = eps * sigma_r;
            }
          }
          for (std::size_t j = 0; j < n; ++j) m.y[j] = r[j] + beta * term[j];
          if (mask) {
            const double f = mask->frequencies.empty() ? 0.0 : mask->frequencies[k];
            const detail::MaskedImf mi = detail::masked_imf(
                m.y.data(), m.out.data(), m.ws, opts.emd, *mask, k, f, mask_amp, *m.scratch);
            m.sifted = true;
            m.stats = mi.stats;
          } else {
            const detail::SiftResult s = detail::sift_imf(m.y.data(), m.out.data(), m.ws, opts.emd);
            m.sifted = s.extracted;
            m.stats = s.stats;
            if (!s.extracted) std::fill(m.out.begin(), m.out.end(), 0.0);
          }
          if (variant == Variant::iceemdan) {
            for (std::size_t j = 0; j < n; ++j) m.out[j] = m.y[j] - m.out[j];  // local mean
          }
        },
        [&](std::size_t i, Member& m) {
          detail::accumulate(acc.data(), acc2.empty() ? nullptr : acc2.data(), m.out.data(), n);
          if (m.sifted) vote.add(m.stats);
          if (opts.progress) opts.progress(k * members + i + 1, progress_total);
        });
    const auto count = static_cast<double>(members);
    const std::size_t base = imfs.size();
    imfs.resize(base + n);
    double* imf = imfs.data() + base;
    for (std::size_t j = 0; j < n; ++j) next[j] = acc[j] / count;
    if (variant == Variant::ceemdan) {
      for (std::size_t j = 0; j < n; ++j) {
        imf[j] = next[j];
        r[j] -= imf[j];
      }
    } else {
      for (std::size_t j = 0; j < n; ++j) {
        imf[j] = r[j] - next[j];
        r[j] = next[j];
      }
    }
    if (opts.ensemble_std) {
      stds.resize(base + n);
      detail::finish_std(stds.data() + base, acc2.data(), next.data(), n, members);
    }
    ImfStats st = vote.result();
    const detail::ExtremaCounts e = detail::count_extrema(imf, n);
    st.maxima = e.maxima;
    st.minima = e.minima;
    st.zero_crossings = e.zero_crossings;
    stats.push_back(st);
  }
  const std::size_t k_out = stats.size();
  Decomposition d = detail::assemble(x, imfs, k_out, r, std::move(stats), stop);
  if (opts.ensemble_std) {
    d.imf_std = Eigen::Map<const Eigen::MatrixXd>(stds.data(), static_cast<Eigen::Index>(n),
                                                  static_cast<Eigen::Index>(k_out));
  }
  return d;
}

}  // namespace

Decomposition ceemdan(std::span<const double> x, const EnsembleOptions& opts) {
  return complete_ensemble(x, opts, Variant::ceemdan, "hht::ceemdan");
}

Decomposition iceemdan(std::span<const double> x, const EnsembleOptions& opts) {
  return complete_ensemble(x, opts, Variant::iceemdan, "hht::iceemdan");
}

}  // namespace sift::hht
