// SPDX-License-Identifier: GPL-2.0-or-later
// FFT plans: immutable, move-only objects of fixed length, executed `const` on caller buffers.
// FFTW stays behind the pimpl (fft/src/plan.cpp is the only file that sees fftw3.h).
#pragma once

#include <complex>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sift::fft {

/// Scale applied by a transform (docs/conventions-fft.md, "FFT scaling"). Nothing is hidden:
/// - `none`: raw sums both ways, forward X_k = sum x_j e^{-2 pi i jk/n}, inverse without 1/n;
/// - `backward` (default, numpy's "backward"): forward unscaled, inverse multiplied by 1/n,
///   so inverse(forward(x)) == x;
/// - `ortho`: both directions multiplied by 1/sqrt(n) (unitary).
enum class Scaling { none, backward, ortho };

/// How hard FFTW searches for a fast algorithm when a plan is made.
/// `estimate` (FFTW_ESTIMATE) plans from FFTW's cost model without running anything (still 4-12 ms
/// per plan at 1e4-1e6 points, a fifth to an eighth of that from wisdom); `measure`
/// (FFTW_MEASURE) times candidate algorithms (milliseconds to seconds per size) and records the
/// result as wisdom.
enum class Rigor { estimate, measure };

/// "none", "backward", "ortho"; parse_scaling() is its inverse and throws std::invalid_argument
/// listing the names.
[[nodiscard]] std::string to_string(Scaling v);
[[nodiscard]] Scaling parse_scaling(std::string_view name);
/// "estimate", "measure"; parse_rigor() is its inverse and throws std::invalid_argument listing the
/// names.
[[nodiscard]] std::string to_string(Rigor v);
[[nodiscard]] Rigor parse_rigor(std::string_view name);

/// Real-to-complex / complex-to-real plan of fixed length n. The half spectrum has n/2+1 bins
/// (FFTW r2c layout, bin k at frequency k/n cycles per sample; no packed format).
/// Immutable after construction: forward()/inverse() are `const` and may be called concurrently
/// from any number of threads on any (unaligned) buffers. Input and output must not overlap.
/// The inverse's FFTW plan is made once, on the first inverse() call, under the planner mutex.
class RealPlan {
 public:
  /// n in [1, 2^31). Throws std::invalid_argument for n == 0, std::runtime_error if FFTW fails.
  explicit RealPlan(std::size_t n, Rigor rigor = Rigor::estimate);
  RealPlan(RealPlan&&) noexcept;
  RealPlan& operator=(RealPlan&&) noexcept;
  RealPlan(const RealPlan&) = delete;
  RealPlan& operator=(const RealPlan&) = delete;
  ~RealPlan();

  /// Transform length n.
  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  /// Number of half-spectrum bins, n/2 + 1.
  [[nodiscard]] std::size_t spectrum_size() const noexcept { return n_ / 2 + 1; }

  /// out[k] = scale * sum_j in[j] e^{-2 pi i jk/n}, k in [0, n/2]. Sizes must be n and n/2+1
  /// exactly (std::invalid_argument otherwise).
  void forward(std::span<const double> in, std::span<std::complex<double>> out,
               Scaling s = Scaling::backward) const;
  /// out[j] = scale * sum_k in[k] e^{+2 pi i jk/n} over the Hermitian extension of the n/2+1
  /// input bins. The imaginary parts of in[0] (and of in[n/2] for even n) are ignored. `in` is
  /// not modified (the plan is made with FFTW_PRESERVE_INPUT).
  void inverse(std::span<const std::complex<double>> in, std::span<double> out,
               Scaling s = Scaling::backward) const;

 private:
  struct Impl;  // holds the fftw_plan handles (defined in plan.cpp)
  RealPlan(std::unique_ptr<Impl> impl, std::size_t n) noexcept;
  friend std::shared_ptr<const RealPlan> cached_real_plan(std::size_t n, Rigor rigor);
  std::unique_ptr<Impl> impl_;
  std::size_t n_ = 0;
};

/// Complex-to-complex plan of fixed length n, forward (e^{-i}) and inverse (e^{+i}).
/// Same guarantees as RealPlan; in addition in == out (exactly the same buffer) is allowed and
/// runs in place (its FFTW plans are made once, on the first in-place call, under the planner
/// mutex). Partially overlapping buffers are rejected.
class ComplexPlan {
 public:
  /// n in [1, 2^31). Throws std::invalid_argument for n == 0, std::runtime_error if FFTW fails.
  explicit ComplexPlan(std::size_t n, Rigor rigor = Rigor::estimate);
  ComplexPlan(ComplexPlan&&) noexcept;
  ComplexPlan& operator=(ComplexPlan&&) noexcept;
  ComplexPlan(const ComplexPlan&) = delete;
  ComplexPlan& operator=(const ComplexPlan&) = delete;
  ~ComplexPlan();

  [[nodiscard]] std::size_t size() const noexcept { return n_; }

  /// out[k] = scale * sum_j in[j] e^{-2 pi i jk/n}; both spans of size n.
  void forward(std::span<const std::complex<double>> in, std::span<std::complex<double>> out,
               Scaling s = Scaling::backward) const;
  /// out[j] = scale * sum_k in[k] e^{+2 pi i jk/n}; both spans of size n.
  void inverse(std::span<const std::complex<double>> in, std::span<std::complex<double>> out,
               Scaling s = Scaling::backward) const;

 private:
  struct Impl;  // holds the fftw_plan handles (defined in plan.cpp)
  ComplexPlan(std::unique_ptr<Impl> impl, std::size_t n) noexcept;
  friend std::shared_ptr<const ComplexPlan> cached_complex_plan(std::size_t n, Rigor rigor);
  std::unique_ptr<Impl> impl_;
  std::size_t n_ = 0;
};

/// A shared, immutable plan from the process-wide cache, keyed by (kind, n, rigor). The first
/// call for a key plans (under the planner mutex); later calls return the same object.
/// Thread-safe. Plans stay cached until clear_plan_cache() or process exit.
[[nodiscard]] std::shared_ptr<const RealPlan> cached_real_plan(std::size_t n,
                                                               Rigor rigor = Rigor::estimate);
/// Complex counterpart of cached_real_plan().
[[nodiscard]] std::shared_ptr<const ComplexPlan> cached_complex_plan(std::size_t n,
                                                                     Rigor rigor = Rigor::estimate);
/// Number of plans currently held by the cache (both kinds).
[[nodiscard]] std::size_t plan_cache_size();
/// Drops the cache's references; plans still held by callers stay valid.
void clear_plan_cache();

/// FFTW's accumulated wisdom (what `measure` plans learnt) as text, for the caller to store.
[[nodiscard]] std::string export_wisdom();
/// Adds wisdom previously returned by export_wisdom(). Returns false (and changes nothing)
/// when the text is not valid FFTW wisdom. The library never touches files: the CLI reads and
/// writes the wisdom file.
[[nodiscard]] bool import_wisdom(const std::string& wisdom);
/// Forgets all accumulated wisdom (existing plans are unaffected).
void forget_wisdom();

/// Where the process's first wisdom comes from: `source` is called once, under the planner
/// lock, just before the first FFTW plan is made (never if none is), and the wisdom text it
/// returns is imported; "" or text that is not wisdom changes nothing. It must not call back
/// into sift::fft. Ignored once the first plan has been made. The library still touches no
/// files: the CLI's source reads its wisdom cache (docs/cli.md).
void set_wisdom_source(std::function<std::string()> source);

/// FFTW plans this process has made (every fftw_plan_* call, each direction and placement
/// counted), by rigor.
struct PlannerCounts {
  std::size_t estimate = 0;
  std::size_t measure = 0;
};
[[nodiscard]] PlannerCounts planner_counts();

/// One-sided spectrum of real x with cached plans: n/2+1 bins, unscaled (Scaling::backward).
[[nodiscard]] std::vector<std::complex<double>> rfft(std::span<const double> x);
/// Real signal of length n from its n/2+1 half-spectrum bins, multiplied by 1/n.
/// Throws std::invalid_argument unless spectrum.size() == n/2 + 1 and n >= 1.
[[nodiscard]] std::vector<double> irfft(std::span<const std::complex<double>> spectrum,
                                        std::size_t n);
/// Forward complex DFT (unscaled) with cached plans.
[[nodiscard]] std::vector<std::complex<double>> fft(std::span<const std::complex<double>> x);
/// Inverse complex DFT multiplied by 1/n with cached plans.
[[nodiscard]] std::vector<std::complex<double>> ifft(std::span<const std::complex<double>> x);

/// Frequencies of the n/2+1 half-spectrum bins of an n-point transform: k * sample_rate / n, Hz.
[[nodiscard]] std::vector<double> rfft_frequencies(std::size_t n, double sample_rate = 1.0);

}  // namespace sift::fft
