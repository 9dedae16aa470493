// SPDX-License-Identifier: GPL-2.0-or-later
// The FFTW backend: the only file of Sift that includes fftw3.h.
//
// Plans are made with FFTW_UNALIGNED and on scratch arrays, then executed with FFTW's new-array
// interface (fftw_execute_dft_r2c & co.) on the caller's buffers. The FFTW manual ("New-array
// Execute Functions", "Thread safety") guarantees that this is valid for any buffer of the
// planned size, in/out-of-place and alignment matching the plan, and that execution may run
// concurrently; only the planner (creation, destruction, wisdom) needs the global mutex.
#include "sift/fft/plan.hpp"

#include <fftw3.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "check.hpp"
#include "planner_lock.hpp"

namespace sift::fft {
namespace {

using cplx = std::complex<double>;

unsigned planner_flags(Rigor rigor) {
  return (rigor == Rigor::measure ? FFTW_MEASURE : FFTW_ESTIMATE) | FFTW_UNALIGNED;
}

int checked_length(std::size_t n, const char* where) {
  detail::require(n >= 1 && n <= static_cast<std::size_t>(std::numeric_limits<int>::max()), where,
                  "n", n, "not in [1, 2^31)");
  return static_cast<int>(n);
}

/// Scratch arrays for planning only (FFTW_MEASURE overwrites them).
template <typename T>
struct FftwArray {
  explicit FftwArray(std::size_t count) : p(static_cast<T*>(fftw_malloc(sizeof(T) * count))) {
    if (p == nullptr) throw std::runtime_error("fft: fftw_malloc failed while planning");
  }
  FftwArray(const FftwArray&) = delete;
  FftwArray& operator=(const FftwArray&) = delete;
  ~FftwArray() { fftw_free(p); }
  T* p;
};

/// What the planner has done in this process, and where its first wisdom comes from; guarded
/// by the planner mutex.
struct PlannerState {
  std::function<std::string()> wisdom_source;
  bool source_consulted = false;
  PlannerCounts counts;
};
PlannerState& planner_state() {
  static PlannerState state;
  return state;
}

/// One FFTW plan, made by `make` (a call of an fftw_plan_* function with `flags`); throws if
/// FFTW gives none. Requires the planner mutex. Before the process's first plan the wisdom
/// source, if any, is consulted once.
template <typename Make>
fftw_plan make_plan(unsigned flags, const char* what, Make&& make) {
  PlannerState& st = planner_state();
  if (!st.source_consulted) {
    st.source_consulted = true;
    if (st.wisdom_source) {
      const std::string wisdom = st.wisdom_source();
      // Text that is not wisdom changes nothing (FFTW restores its table): plan afresh.
      if (!wisdom.empty()) (void)fftw_import_wisdom_from_string(wisdom.c_str());
    }
  }
  fftw_plan p = std::forward<Make>(make)();
  if (p == nullptr) throw std::runtime_error(std::string("fft: FFTW could not plan ") + what);
  ++((flags & FFTW_MEASURE) != 0 ? st.counts.measure : st.counts.estimate);
  return p;
}

void destroy(fftw_plan& p) noexcept {
  if (p != nullptr) fftw_destroy_plan(p);
  p = nullptr;
}

fftw_complex* as_fftw(cplx* p) noexcept { return reinterpret_cast<fftw_complex*>(p); }
// FFTW's execute functions take non-const pointers; out-of-place r2c/c2c never write their
// input, and the c2r plans are made with FFTW_PRESERVE_INPUT.
fftw_complex* as_fftw(const cplx* p) noexcept { return as_fftw(const_cast<cplx*>(p)); }

template <typename A, typename B>
bool overlaps(std::span<A> a, std::span<B> b) noexcept {
  const auto a0 = reinterpret_cast<std::uintptr_t>(a.data());
  const auto b0 = reinterpret_cast<std::uintptr_t>(b.data());
  return a0 < b0 + b.size_bytes() && b0 < a0 + a.size_bytes();
}

double forward_scale(Scaling s, std::size_t n) {
  return s == Scaling::ortho ? 1.0 / std::sqrt(static_cast<double>(n)) : 1.0;
}
double inverse_scale(Scaling s, std::size_t n) {
  switch (s) {
    case Scaling::none:
      return 1.0;
    case Scaling::backward:
      return 1.0 / static_cast<double>(n);
    case Scaling::ortho:
      return 1.0 / std::sqrt(static_cast<double>(n));
  }
  return 1.0;
}

template <typename T>
void scale_in_place(std::span<T> v, double factor) {
  if (factor == 1.0) return;
  for (auto& x : v) x *= factor;
}

/// The checks every execute call makes: a live plan and exact buffer sizes.
void check_buffers(bool live, const char* where, std::size_t in, std::size_t in_expected,
                   std::size_t out, std::size_t out_expected) {
  detail::require(live, where, "plan", "moved-from", "is empty");
  detail::require_size(in, in_expected, where, "in");
  detail::require_size(out, out_expected, where, "out");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
struct RealPlan::Impl {
  fftw_plan r2c = nullptr;  // made with the plan
  // The inverse plan is made on the first inverse() call (forward-only users such as the STFT
  // never pay its planning time): once, under the planner mutex, then read-only.
  mutable std::once_flag c2r_once;
  mutable fftw_plan c2r = nullptr;
  std::size_t n;
  unsigned flags;
  /// Requires the planner mutex to be held by the caller.
  Impl(std::size_t size, Rigor rigor) : n(size), flags(planner_flags(rigor)) {
    const int len = checked_length(n, "fft::RealPlan");
    FftwArray<double> re(n);
    FftwArray<fftw_complex> sp(n / 2 + 1);
    r2c = make_plan(flags, "a real forward transform",
                    [&] { return fftw_plan_dft_r2c_1d(len, re.p, sp.p, flags); });
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    std::lock_guard lock(detail::planner_mutex());
    destroy(r2c);
    destroy(c2r);
  }
  fftw_plan inverse_plan() const {
    std::call_once(c2r_once, [this] {
      std::lock_guard lock(detail::planner_mutex());
      FftwArray<double> re(n);
      FftwArray<fftw_complex> sp(n / 2 + 1);
      c2r = make_plan(flags, "a real inverse transform", [&] {
        return fftw_plan_dft_c2r_1d(static_cast<int>(n), sp.p, re.p, flags | FFTW_PRESERVE_INPUT);
      });
    });
    return c2r;
  }
};

RealPlan::RealPlan(std::size_t n, Rigor rigor) : n_(n) {
  std::lock_guard lock(detail::planner_mutex());
  impl_ = std::make_unique<Impl>(n, rigor);
}
RealPlan::RealPlan(std::unique_ptr<Impl> impl, std::size_t n) noexcept
    : impl_(std::move(impl)), n_(n) {}
RealPlan::RealPlan(RealPlan&&) noexcept = default;
RealPlan& RealPlan::operator=(RealPlan&&) noexcept = default;
RealPlan::~RealPlan() = default;

void RealPlan::forward(std::span<const double> in, std::span<cplx> out, Scaling s) const {
  check_buffers(impl_ != nullptr, "fft::RealPlan::forward", in.size(), n_, out.size(),
                spectrum_size());
  detail::require(!overlaps(in, out), "fft::RealPlan::forward", "out", "overlapping in",
                  "must not overlap the input");
  fftw_execute_dft_r2c(impl_->r2c, const_cast<double*>(in.data()), as_fftw(out.data()));
  scale_in_place(out, forward_scale(s, n_));
}

void RealPlan::inverse(std::span<const cplx> in, std::span<double> out, Scaling s) const {
  check_buffers(impl_ != nullptr, "fft::RealPlan::inverse", in.size(), spectrum_size(), out.size(),
                n_);
  detail::require(!overlaps(in, out), "fft::RealPlan::inverse", "out", "overlapping in",
                  "must not overlap the input");
  fftw_execute_dft_c2r(impl_->inverse_plan(), as_fftw(in.data()), out.data());
  scale_in_place(out, inverse_scale(s, n_));
}

// ---------------------------------------------------------------------------------------------
struct ComplexPlan::Impl {
  fftw_plan fwd = nullptr, inv = nullptr;  // out of place, made with the plan
  // In-place plans are made on first in-place use (most callers never run in place, and each
  // plan costs planner time): once, under the planner mutex, then read-only.
  mutable std::once_flag in_place_once;
  mutable fftw_plan fwd_in = nullptr, inv_in = nullptr;
  std::size_t n;
  unsigned flags;
  /// Requires the planner mutex to be held by the caller.
  Impl(std::size_t size, Rigor rigor) : n(size), flags(planner_flags(rigor)) {
    const int len = checked_length(n, "fft::ComplexPlan");
    FftwArray<fftw_complex> a(n), b(n);
    try {
      fwd = make_plan(flags, "a complex forward",
                      [&] { return fftw_plan_dft_1d(len, a.p, b.p, FFTW_FORWARD, flags); });
      inv = make_plan(flags, "a complex inverse",
                      [&] { return fftw_plan_dft_1d(len, a.p, b.p, FFTW_BACKWARD, flags); });
    } catch (...) {
      release();
      throw;
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  void release() noexcept {
    destroy(fwd);
    destroy(inv);
    destroy(fwd_in);
    destroy(inv_in);
  }
  ~Impl() {
    std::lock_guard lock(detail::planner_mutex());
    release();
  }
  void make_in_place_plans() const {
    std::lock_guard lock(detail::planner_mutex());
    const int len = static_cast<int>(n);
    FftwArray<fftw_complex> a(n);
    if (fwd_in == nullptr)  // a retry after a failed call_once keeps what was made
      fwd_in = make_plan(flags, "in-place fwd",
                         [&] { return fftw_plan_dft_1d(len, a.p, a.p, FFTW_FORWARD, flags); });
    if (inv_in == nullptr)
      inv_in = make_plan(flags, "in-place inv",
                         [&] { return fftw_plan_dft_1d(len, a.p, a.p, FFTW_BACKWARD, flags); });
  }
  void run(bool forward, std::span<const cplx> in, std::span<cplx> out, const char* where) const {
    detail::require(in.data() == out.data() || !overlaps(in, out), where, "out",
                    "partially overlapping in", "must be the input itself or disjoint from it");
    const bool in_place = in.data() == out.data();
    if (in_place) std::call_once(in_place_once, [this] { make_in_place_plans(); });
    fftw_plan p = forward ? (in_place ? fwd_in : fwd) : (in_place ? inv_in : inv);
    fftw_execute_dft(p, as_fftw(in.data()), as_fftw(out.data()));
  }
};

ComplexPlan::ComplexPlan(std::size_t n, Rigor rigor) : n_(n) {
  std::lock_guard lock(detail::planner_mutex());
  impl_ = std::make_unique<Impl>(n, rigor);
}
ComplexPlan::ComplexPlan(std::unique_ptr<Impl> impl, std::size_t n) noexcept
    : impl_(std::move(impl)), n_(n) {}
ComplexPlan::ComplexPlan(ComplexPlan&&) noexcept = default;
ComplexPlan& ComplexPlan::operator=(ComplexPlan&&) noexcept = default;
ComplexPlan::~ComplexPlan() = default;

void ComplexPlan::forward(std::span<const cplx> in, std::span<cplx> out, Scaling s) const {
  check_buffers(impl_ != nullptr, "fft::ComplexPlan::forward", in.size(), n_, out.size(), n_);
  impl_->run(true, in, out, "fft::ComplexPlan::forward");
  scale_in_place(out, forward_scale(s, n_));
}

void ComplexPlan::inverse(std::span<const cplx> in, std::span<cplx> out, Scaling s) const {
  check_buffers(impl_ != nullptr, "fft::ComplexPlan::inverse", in.size(), n_, out.size(), n_);
  impl_->run(false, in, out, "fft::ComplexPlan::inverse");
  scale_in_place(out, inverse_scale(s, n_));
}

// ---------------------------------------------------------------------------------------------
// Plan cache. Lookups and planning happen under the planner mutex; the cache object is created
// after that mutex, so it is destroyed before it at exit (plan destructors lock it).
namespace {

using CacheKey = std::tuple<std::size_t, Rigor>;
struct PlanCache {
  std::map<CacheKey, std::shared_ptr<const RealPlan>> real;
  std::map<CacheKey, std::shared_ptr<const ComplexPlan>> complex;
};

PlanCache& plan_cache() {
  static std::mutex& ensure_mutex_outlives_cache = detail::planner_mutex();
  (void)ensure_mutex_outlives_cache;
  static PlanCache cache;
  return cache;
}

}  // namespace

std::shared_ptr<const RealPlan> cached_real_plan(std::size_t n, Rigor rigor) {
  PlanCache& cache = plan_cache();
  std::lock_guard lock(detail::planner_mutex());
  auto& slot = cache.real[CacheKey{n, rigor}];
  if (!slot) {
    auto impl = std::make_unique<RealPlan::Impl>(n, rigor);  // throws for n == 0
    slot.reset(new RealPlan(std::move(impl), n));
  }
  return slot;
}

std::shared_ptr<const ComplexPlan> cached_complex_plan(std::size_t n, Rigor rigor) {
  PlanCache& cache = plan_cache();
  std::lock_guard lock(detail::planner_mutex());
  auto& slot = cache.complex[CacheKey{n, rigor}];
  if (!slot) {
    auto impl = std::make_unique<ComplexPlan::Impl>(n, rigor);
    slot.reset(new ComplexPlan(std::move(impl), n));
  }
  return slot;
}

std::size_t plan_cache_size() {
  PlanCache& cache = plan_cache();
  std::lock_guard lock(detail::planner_mutex());
  return cache.real.size() + cache.complex.size();
}

void clear_plan_cache() {
  PlanCache dropped;  // destroyed after the lock is released: plan destructors take it
  PlanCache& cache = plan_cache();
  std::lock_guard lock(detail::planner_mutex());
  std::swap(dropped, cache);
}

// ---------------------------------------------------------------------------------------------
std::string export_wisdom() {
  std::lock_guard lock(detail::planner_mutex());
  char* text = fftw_export_wisdom_to_string();
  if (text == nullptr) throw std::runtime_error("fft::export_wisdom: FFTW returned no wisdom");
  std::string out(text);
  std::free(text);  // FFTW manual: the string is allocated with malloc, freed by the caller
  return out;
}

bool import_wisdom(const std::string& wisdom) {
  std::lock_guard lock(detail::planner_mutex());
  return fftw_import_wisdom_from_string(wisdom.c_str()) != 0;
}

void forget_wisdom() {
  std::lock_guard lock(detail::planner_mutex());
  fftw_forget_wisdom();
}

void set_wisdom_source(std::function<std::string()> source) {
  std::lock_guard lock(detail::planner_mutex());
  PlannerState& st = planner_state();
  if (st.source_consulted) return;
  st.wisdom_source = std::move(source);
}

PlannerCounts planner_counts() {
  std::lock_guard lock(detail::planner_mutex());
  return planner_state().counts;
}

// ---------------------------------------------------------------------------------------------
std::vector<cplx> rfft(std::span<const double> x) {
  detail::require(!x.empty(), "fft::rfft", "x.size()", x.size(), "not in [1, inf)");
  const auto plan = cached_real_plan(x.size());
  std::vector<cplx> out(plan->spectrum_size());
  plan->forward(x, out);
  return out;
}

std::vector<double> irfft(std::span<const cplx> spectrum, std::size_t n) {
  detail::require(n >= 1, "fft::irfft", "n", n, "not in [1, inf)");
  detail::require_size(spectrum.size(), n / 2 + 1, "fft::irfft", "spectrum");
  const auto plan = cached_real_plan(n);
  std::vector<double> out(n);
  plan->inverse(spectrum, out);
  return out;
}

std::vector<cplx> fft(std::span<const cplx> x) {
  detail::require(!x.empty(), "fft::fft", "x.size()", x.size(), "not in [1, inf)");
  std::vector<cplx> out(x.size());
  cached_complex_plan(x.size())->forward(x, out);
  return out;
}

std::vector<cplx> ifft(std::span<const cplx> x) {
  detail::require(!x.empty(), "fft::ifft", "x.size()", x.size(), "not in [1, inf)");
  std::vector<cplx> out(x.size());
  cached_complex_plan(x.size())->inverse(x, out);
  return out;
}

std::vector<double> rfft_frequencies(std::size_t n, double sample_rate) {
  detail::require(n >= 1, "fft::rfft_frequencies", "n", n, "not in [1, inf)");
  detail::require(std::isfinite(sample_rate) && sample_rate > 0.0, "fft::rfft_frequencies",
                  "sample_rate", sample_rate, "not in (0, inf)");
  std::vector<double> f(n / 2 + 1);
  for (std::size_t k = 0; k < f.size(); ++k)
    f[k] = static_cast<double>(k) * sample_rate / static_cast<double>(n);
  return f;
}

// ---------------------------------------------------------------------------------------------
namespace {
constexpr std::array kScalingNames{detail::Named<Scaling>{"none", Scaling::none},
                                   detail::Named<Scaling>{"backward", Scaling::backward},
                                   detail::Named<Scaling>{"ortho", Scaling::ortho}};
constexpr std::array kRigorNames{detail::Named<Rigor>{"estimate", Rigor::estimate},
                                 detail::Named<Rigor>{"measure", Rigor::measure}};
}  // namespace

std::string to_string(Scaling s) { return detail::name_of(kScalingNames, s); }
Scaling parse_scaling(std::string_view name) {
  return detail::value_of(kScalingNames, name, "fft::parse_scaling");
}
std::string to_string(Rigor r) { return detail::name_of(kRigorNames, r); }
Rigor parse_rigor(std::string_view name) {
  return detail::value_of(kRigorNames, name, "fft::parse_rigor");
}

}  // namespace sift::fft
