// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/budget.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <string_view>
#include <thread>

#include "sift/io/limits.hpp"

namespace sift::cli {
namespace {

constexpr double kDouble = 8.0;
/// One EMD worker's scratch (envelopes, knots, the candidate IMF), in signal lengths of
/// doubles: 20, measured (an EMD of 10^6 samples peaks at 61 signal lengths with 18 IMFs).
constexpr double kWorkspace = 20.0;

/// floor(log2 n) - 1, at least 1 (the automatic IMF count).
std::size_t automatic_imfs(std::size_t n) {
  std::size_t log2 = 0;
  for (std::size_t m = n; m > 1; m >>= 1) ++log2;
  return log2 > 2 ? log2 - 1 : 1;
}

/// Items of a comma-separated list ("50,35", "orders:4,2").
std::size_t list_items(std::string_view s) {
  if (s.starts_with("orders:")) s.remove_prefix(7);
  return s.empty() ? 0 : 1 + static_cast<std::size_t>(std::count(s.begin(), s.end(), ','));
}

bool is_ensemble(const EmdArgs& a) {
  return a.method == "eemd" || a.method == "ceemdan" || a.method == "iceemdan";
}

double threads_of(const EmdArgs& a) {
  const std::size_t hw = std::max(1U, std::thread::hardware_concurrency());
  return static_cast<double>(a.threads == 0 ? hw : a.threads);
}

/// The sparse spectrum of n samples (24 bytes an entry; with --spread a sample may fill several
/// bins) and `dense_maps` dense steps x bins copies of it.
double spectrum_bytes(std::size_t n, std::size_t imfs, const SpectrumArgs& s, double dense_maps) {
  const std::size_t decimation =
      s.decimate > 0 ? s.decimate : std::max<std::size_t>(1, (n + 1999) / 2000);
  const double steps = static_cast<double>((n + decimation - 1) / decimation);
  const auto bins = static_cast<double>(s.bins);
  const auto len = static_cast<double>(n);
  const double entries =
      static_cast<double>(imfs) * std::min(len * (s.spread ? 8.0 : 1.0), steps * bins) * 24.0;
  return entries + steps * bins * kDouble * dense_maps;
}

}  // namespace

std::size_t imf_bound(std::size_t n, const EmdArgs& a) {
  std::size_t k = automatic_imfs(n) + 2;  // EMD stores up to two more than the automatic count
  if (!a.mask.empty() && a.mask != "zc" && a.mask != "auto") k = list_items(a.mask);
  if (a.max_imfs && *a.max_imfs > 0) k = is_ensemble(a) ? *a.max_imfs : std::min(k, *a.max_imfs);
  return std::max<std::size_t>(k, 1);
}

double decomposition_bytes(std::size_t n, const EmdArgs& a) {
  const auto len = static_cast<double>(n) * kDouble;
  const auto k = static_cast<double>(imf_bound(n, a));
  const double table = k + 2.0;  // time, the IMFs and the residue, as written
  const double mask = a.mask.empty() ? 0.0 : 2.0 * static_cast<double>(a.mask_phases);
  if (!is_ensemble(a)) return len * (k + 2.0 + table + kWorkspace + mask);
  const auto members = static_cast<double>(a.ensemble);
  const double slots = std::min(members, 3.0 * threads_of(a));  // states in flight
  if (a.method == "eemd") {
    // The sums of the members' IMFs, and per state its own IMFs, signal and residue.
    return len * (k + slots * (kWorkspace + k + 2.0 + mask) + k + table);
  }
  // CEEMDAN keeps every member's noise residue for the whole run.
  return len * (members + slots * (kWorkspace + 3.0 + mask) + k + table + 2.0);
}

void check_decomposition_memory(std::size_t n, const EmdArgs& a, const std::string& input) {
  const double bytes = decomposition_bytes(n, a);
  if (is_ensemble(a)) {
    io::check_memory(bytes,
                     fmt::format("--method {} --ensemble {} --threads {} on {} ({} samples)",
                                 a.method, a.ensemble, a.threads, input, n),
                     a.method == "eemd"
                         ? "give a smaller --ensemble or fewer --threads, or a shorter signal"
                         : "give a smaller --ensemble (every member's noise is kept), or a "
                           "shorter signal");
    return;
  }
  io::check_memory(bytes, fmt::format("the {} of {} ({} samples)", a.method, input, n),
                   "give a shorter signal");
}

double hilbert_bytes(std::size_t n, std::size_t imfs, const SpectrumArgs& s, double dense_maps) {
  const auto len = static_cast<double>(n);
  const auto k = static_cast<double>(imfs);
  // Amplitude, phase and frequency per sample and IMF (and a flag byte), the analytic signal's
  // FFT buffers.
  const double instantaneous = len * k * (3.0 * kDouble + 1.0) + 6.0 * len * kDouble;
  return len * k * kDouble + instantaneous + spectrum_bytes(n, imfs, s, dense_maps);
}

void check_hilbert_memory(std::size_t n, const EmdArgs& e, const SpectrumArgs& s,
                          double dense_maps) {
  const std::size_t decimation =
      s.decimate > 0 ? s.decimate : std::max<std::size_t>(1, (n + 1999) / 2000);
  const std::size_t steps = (n + decimation - 1) / decimation;
  io::check_memory(hilbert_bytes(n, imf_bound(n, e), s, dense_maps),
                   fmt::format("the Hilbert spectrum (--bins {}, --decimate {}: {} steps x {} "
                               "bins of {} samples)",
                               s.bins, decimation, steps, s.bins, n),
                   "give fewer --bins or a larger --decimate");
}

void check_blockwise_memory(std::size_t n, std::size_t extended, const EmdArgs& e,
                            const SpectrumArgs& s, double dense_maps) {
  const std::size_t k = imf_bound(extended, e);
  const std::size_t decimation =
      s.decimate > 0 ? s.decimate : std::max<std::size_t>(1, (n + 1999) / 2000);
  // One block's decomposition and attributes, and the spectrum of the whole signal.
  SpectrumArgs whole = s;
  whole.decimate = decimation;
  const double bytes = decomposition_bytes(extended, e) + hilbert_bytes(extended, k, whole, 0.0) +
                       spectrum_bytes(n, k, whole, dense_maps);
  io::check_memory(bytes,
                   fmt::format("the block-wise Hilbert spectrum (blocks of {} samples with their "
                               "overlaps; --bins {}, --decimate {}: {} steps of {} samples)",
                               extended, s.bins, decimation, (n + decimation - 1) / decimation, n),
                   "give fewer --bins, a larger --decimate or a shorter --block");
}

double stft_bytes(std::size_t n, const fft::StftOptions& o, double real_maps) {
  const auto frames = static_cast<double>(fft::frame_count(n, o));  // validates o
  const auto cells = frames * static_cast<double>(o.bins());
  const auto nfft = static_cast<double>(o.fft_size());
  // Per frame: the window, the frame buffer and the FFT plan's input, output and scratch.
  return cells * 2.0 * kDouble + cells * kDouble * real_maps +
         static_cast<double>(o.frame_size) * kDouble + nfft * 6.0 * kDouble;
}

void check_stft_memory(std::size_t n, const fft::StftOptions& o, double real_maps,
                       const std::string& options) {
  const double bytes = stft_bytes(n, o, real_maps);
  io::check_memory(bytes,
                   fmt::format("{} on {} samples ({} frames x {} bins)", options, n,
                               fft::frame_count(n, o), o.bins()),
                   "give a larger hop, a shorter frame or DFT length, or a shorter signal");
}

void check_table_memory(double rows, double columns, double copies, const std::string& what,
                        const std::string& hint) {
  io::check_memory(rows * columns * copies * kDouble, what, hint);
}

}  // namespace sift::cli
