// SPDX-License-Identifier: GPL-2.0-or-later
// Workaround 3 of 3 for Debian's SUNDIALS (built at -O0; SIFT_CVODE_WORKAROUNDS): dense output
// y(t) made from CVODE's own Nordsieck array, the same bits as CVodeGetDky(t, 0).
//
// Why: at a 10 kHz output rate there are two output rows per step, and CVodeGetDky's -O0
// argument checks and coefficient loops cost about a tenth of a sweep (docs/performance.md).
// CVodeGetDky(t, 0) is y(t) = Σ_{j=0..q} s^j·zn[j], s = (t − tn)/h, computed as one
// N_VLinearCombination over (zn[q], …, zn[0]) with the coefficients (s^q, …, s, 1), each s^j a
// product of j factors s. Called once into a vector whose linear-combination operation notes
// its arguments, it names CVODE's Nordsieck vectors (allocated once per integrator and updated
// in place). Each output row after that is the same combination made here, bit for bit. Every
// 256th row is also computed by CVodeGetDky and compared; a mismatch (a SUNDIALS whose
// internals differ) switches this off for good and falls back to CVodeGetDky.
//
// This file makes no CVODE call: the integrator (integrator.cpp) answers through DkySource.
#pragma once

#include <nvector/nvector_serial.h>

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace sift::sim::detail {

/// What the dense output needs from the integrator, which owns every CVODE call.
class DkySource {
 public:
  /// CVodeGetDky(t, 0) into the vector given to NordsieckOutput; throws on failure.
  virtual void get_dky(double t) = 0;
  /// tn, h and q of the last internal step (CVodeGetCurrentTime, -GetLastStep, -GetLastOrder).
  virtual void last_step(double& tn, double& h, int& q) = 0;
  virtual ~DkySource() = default;

 protected:
  DkySource() = default;
  DkySource(const DkySource&) = default;
  DkySource& operator=(const DkySource&) = default;
};

class NordsieckOutput {
 public:
  static constexpr int kMaxNordsieck = 6;  // BDF order <= 5

  /// `dky` (a serial vector with Sift's vector ops, vector_ops.hpp) is where CVodeGetDky
  /// writes; its linear-combination operation is replaced by one that notes its arguments
  /// while a CVodeGetDky of this object runs. `n` is the state size.
  NordsieckOutput(N_Vector dky, std::size_t n);

  /// Forgets tn, h and q: call after every CVODE step.
  void new_step() noexcept { step_known_ = false; }
  /// False once a mismatch with CVodeGetDky switched the Nordsieck path off.
  [[nodiscard]] bool on() const noexcept { return on_; }
  /// How often the Nordsieck path disagreed with CVodeGetDky (0 or 1).
  [[nodiscard]] long fallbacks() const noexcept { return fallbacks_; }
  /// Fallbacks of every NordsieckOutput of the process so far (a diagnostic for tests).
  [[nodiscard]] static long total_fallbacks() noexcept;

  /// y(t), t within the last step, into `out` (size n).
  void evaluate(double t, DkySource& src, std::span<double> out);

  struct Probe {
    std::array<N_Vector, kMaxNordsieck> zn{};  // zn[j], j = 0..count-1
    int count = 0;
  };

 private:
  void get_dky(double t, DkySource& src);

  N_Vector dky_;
  std::size_t n_;
  Probe probe_;  // CVODE's zn[0..count-1], once named by a probed CVodeGetDky
  bool on_ = true;
  bool step_known_ = false;  // tn, h, q of the last step read (reset by every step)
  double tn_ = 0.0, h_ = 0.0;
  int q_ = 0;
  long calls_ = 0, fallbacks_ = 0;
  std::vector<double> reference_;  // CVodeGetDky's answer for the periodic comparison
  int (*combine_)(int, sunrealtype*, N_Vector*, N_Vector) = nullptr;  // the sized kernel
};

}  // namespace sift::sim::detail
