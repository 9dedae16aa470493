// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/decompose.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>
#include <vector>

#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "sift/hht/angle_domain.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/presets.hpp"
#include "sift/io/progress.hpp"
#include "sift/io/quote.hpp"

namespace sift::cli {
namespace {

// Comma-separated numbers of a --stop value; InputError naming the whole spec otherwise.
std::vector<double> numbers_of(const std::string& list, const std::string& spec) {
  std::vector<double> out;
  for (const ListedNumber& v : parse_number_list(
           list, [](double) { return true; },
           [&](std::string_view item) {
             return InputError(fmt::format("--stop '{}': '{}' is not a number", spec, item));
           })) {
    out.push_back(v.value);
  }
  return out;
}

void apply_stop_rule(const std::string& spec, hht::SiftingOptions& s) {
  const auto colon = spec.find(':');
  const auto usage = [&] {
    return InputError(fmt::format(
        "--stop '{}': write fixed:N, snumber:S, fixh:S, sd:THRESHOLD, rilling:THETA1,THETA2,ALPHA "
        "or pyemd:STD_THR",
        spec));
  };
  if (colon == std::string::npos || colon + 1 == spec.size()) throw usage();
  const std::string kind = spec.substr(0, colon);
  const std::vector<double> v = numbers_of(spec.substr(colon + 1), spec);
  const bool whole = v.size() == 1 && v[0] >= 1.0 && v[0] == std::floor(v[0]);
  if (whole && v[0] > kMaxSiftings && (kind == "fixed" || kind == "snumber" || kind == "fixh")) {
    throw InputError(fmt::format(
        "--stop '{}': {} siftings is more than the {} an IMF may take; give {}:N with N <= {}",
        spec, v[0], kMaxSiftings, kind, kMaxSiftings));
  }
  // The rules' ranges, in the option's words (the library's own check names its fields).
  const auto refuse = [&](const std::string& what) {
    return InputError(fmt::format("--stop '{}': {}", spec, what));
  };
  if ((kind == "pyemd" || kind == "sd") && v.size() == 1 && !(v[0] > 0.0)) {
    throw refuse("the threshold must be above 0 (sd:0.2 is usual)");
  }
  if (kind == "rilling" && v.size() == 3) {
    if (!(v[0] > 0.0)) throw refuse("THETA1 must be above 0 (emd.m's is rilling:0.05,0.5,0.05)");
    if (!(v[1] >= v[0])) throw refuse("THETA2 must be at least THETA1");
    if (!(v[2] >= 0.0 && v[2] <= 1.0)) throw refuse("ALPHA must be in [0, 1]");
  }
  if (kind == "fixed" && whole) {
    s.rule = hht::StopRule::fixed;
    s.fixed_siftings = static_cast<unsigned>(v[0]);
    s.max_siftings = std::max(s.max_siftings, s.fixed_siftings);
  } else if (kind == "snumber" && whole) {
    s.rule = hht::StopRule::s_number;
    s.s_number = static_cast<unsigned>(v[0]);
  } else if (kind == "fixh" && whole) {
    s.rule = hht::StopRule::fix_h;
    s.s_number = static_cast<unsigned>(v[0]);
  } else if (kind == "pyemd" && v.size() == 1) {
    s.rule = hht::StopRule::pyemd;
    s.sd_threshold = v[0];
  } else if (kind == "sd" && v.size() == 1) {
    s.rule = hht::StopRule::cauchy_sd;
    s.sd_threshold = v[0];
  } else if (kind == "rilling" && v.size() == 3) {
    s.rule = hht::StopRule::rilling;
    s.theta1 = v[0];
    s.theta2 = v[1];
    s.alpha = v[2];
  } else {
    throw usage();
  }
}

template <class E>
E pick(const std::string& option, const std::string& value,
       std::initializer_list<std::pair<const char*, E>> names) {
  std::string known;
  for (const auto& [name, e] : names) {
    if (value == name) return e;
    known += known.empty() ? name : std::string(", ") + name;
  }
  throw InputError(fmt::format("{} '{}': use one of {}", option, value, known));
}

}  // namespace

hht::EmdOptions emd_options(const EmdArgs& a) {
  const auto known = hht::preset_names();
  if (std::find(known.begin(), known.end(), a.preset) == known.end()) {
    throw InputError(fmt::format("--preset {}: not a preset; use one of {}", io::quoted(a.preset),
                                 fmt::join(known, ", ")));
  }
  hht::EmdOptions eo = hht::preset(a.preset);
  if (a.max_imfs) eo.max_imfs = *a.max_imfs;
  if (a.max_siftings) eo.sifting.max_siftings = *a.max_siftings;
  if (!a.stop.empty()) apply_stop_rule(a.stop, eo.sifting);
  if (!a.spline.empty()) {
    eo.spline = pick<hht::Spline>("--spline", a.spline,
                                  {{"not-a-knot", hht::Spline::not_a_knot},
                                   {"natural", hht::Spline::natural},
                                   {"pchip", hht::Spline::pchip},
                                   {"akima", hht::Spline::akima}});
  }
  if (!a.boundary.empty()) {
    eo.boundary = pick<hht::Boundary>("--boundary", a.boundary,
                                      {{"mirror", hht::Boundary::mirror},
                                       {"linear", hht::Boundary::linear_extrapolation},
                                       {"none", hht::Boundary::none},
                                       {"antisymmetric", hht::Boundary::antisymmetric}});
  }
  eo.validate();
  return eo;
}

void warn_if_suspect(const hht::Decomposition& d, const Globals& g) {
  if (g.quiet) return;
  if (d.energy_leak > 1.5) {
    fmt::print(stderr,
               "sift: warning: energy leak {:.2f} (sum of component energies over the signal's): "
               "IMFs cancel each other; try --preset rilling or --stop rilling:0.05,0.5,0.05\n",
               d.energy_leak);
  }
  std::size_t capped = 0, first = 0;
  for (std::size_t k = 0; k < d.stats.size(); ++k) {
    if (!d.stats[k].converged) {
      if (capped++ == 0) first = k;
    }
  }
  if (capped > 0) {
    fmt::print(stderr,
               "sift: warning: {} IMF(s) hit the sifting cap (first: IMF {} after {} siftings) "
               "without meeting the stop rule; raise --max-siftings or try --stop sd:0.2\n",
               capped, first + 1, d.stats[first].siftings);
  }
}

nlohmann::json decomposition_summary(const hht::Decomposition& d) {
  nlohmann::json imfs = nlohmann::json::array();
  for (std::size_t k = 0; k < d.stats.size(); ++k) {
    const auto& s = d.stats[k];
    const std::size_t extrema = s.maxima + s.minima;
    const std::size_t gap =
        extrema > s.zero_crossings ? extrema - s.zero_crossings : s.zero_crossings - extrema;
    imfs.push_back({{"imf", k + 1},
                    {"siftings", s.siftings},
                    {"stop", std::string(hht::to_string(s.stop))},
                    {"converged", s.converged},
                    {"maxima", s.maxima},
                    {"minima", s.minima},
                    {"zero_crossings", s.zero_crossings},
                    {"is_imf", gap <= 1},
                    {"energy_share", s.energy_share}});
  }
  return {{"imf_count", d.size()},
          {"stop", std::string(hht::to_string(d.stop))},
          {"all_converged", d.all_converged()},
          {"orthogonality_index", d.orthogonality_index},
          {"orthogonality_index_definition",
           "Huang et al. 1998: sum_{j!=k} <c_j,c_k> / sum x^2 over IMFs and residue (signed)"},
          {"orthogonality_emdm", d.orthogonality_emdm},
          {"orthogonality_emdm_definition",
           "emd.m io(): 0.5 sum_{j!=k} |<c_j,c_k>| / sum x^2 over IMFs and residue"},
          {"energy_leak", d.energy_leak},
          {"non_imfs", d.non_imfs},
          {"reconstruction_error", d.reconstruction_error},
          {"imfs", imfs}};
}

namespace {

constexpr std::string_view kOrders = "orders:";

// The positive numbers of a comma-separated list; InputError naming the --mask value otherwise.
std::vector<double> mask_numbers(const std::string& spec, std::string_view list, const char* what) {
  std::vector<double> out;
  for (const ListedNumber& v : parse_number_list(
           list, [](double x) { return x > 0.0; },
           [&](std::string_view item) {
             return InputError(
                 fmt::format("--mask '{}': '{}' is not {}; write auto, zc, F1,F2,... in Hz or "
                             "orders:O1,O2,...",
                             spec, item, what));
           })) {
    out.push_back(v.value);
  }
  return out;
}

hht::MaskOptions mask_options(const EmdArgs& a, double fs, std::span<const double> rpm) {
  hht::MaskOptions m;
  m.amplitude = a.mask_amplitude;
  m.phases = a.mask_phases;
  m.refinements = a.mask_refinements;
  m.adaptive = a.mask_rule.empty() ? a.preset != "emd" : a.mask_rule == "adaptive";
  if (a.mask == "zc") return m;
  if (a.mask == "auto") {
    m.automatic = true;
    return m;
  }
  const std::string_view spec(a.mask);
  if (spec.starts_with(kOrders)) {
    m.orders = mask_numbers(a.mask, spec.substr(kOrders.size()), "an engine order above 0");
    // The shaft angle, rad, by the trapezoid rule from the speed, and each order's mask
    // frequency against Nyquist.
    const std::size_t n = rpm.size();
    m.shaft_angle.assign(n, 0.0);
    const double k = 2.0 * std::numbers::pi / 60.0 / fs;
    for (std::size_t i = 1; i < n; ++i) {
      m.shaft_angle[i] = m.shaft_angle[i - 1] + k * 0.5 * (rpm[i - 1] + rpm[i]);
    }
    double top = 0.0;
    for (double r : rpm) top = std::max(top, std::abs(r));
    for (double o : m.orders) {
      if (o * top / 60.0 >= fs / 2.0) {
        throw InputError(fmt::format(
            "--mask '{}': order {} at {} rpm is {} Hz, at or above Nyquist ({} Hz); drop the "
            "order or give a trace sampled faster",
            a.mask, o, top, o * top / 60.0, fs / 2.0));
      }
    }
    m.max_imfs = m.orders.size();
    if (a.mask_domain == "angle") {
      for (std::size_t i = 1; i < n; ++i) {
        if (!(rpm[i] > 0.0) || !(rpm[i - 1] > 0.0)) {
          throw InputError(fmt::format(
              "--mask-domain angle: the shaft speed is {} rpm at sample {}; the angle domain "
              "needs a turning shaft throughout (use --mask-domain time)",
              rpm[rpm[i] > 0.0 ? i - 1 : i], rpm[i] > 0.0 ? i - 1 : i));
        }
      }
    }
    return m;
  }
  for (double hz : mask_numbers(a.mask, spec, "a frequency above 0 Hz")) {
    if (!(hz < fs / 2.0)) {
      throw InputError(fmt::format(
          "--mask '{}': {} Hz is at or above Nyquist ({} Hz); give frequencies below it", a.mask,
          hz, fs / 2.0));
    }
    m.frequencies.push_back(hz / fs);
  }
  m.max_imfs = m.frequencies.size();
  return m;
}

}  // namespace

bool wants_rpm(const EmdArgs& a) noexcept { return std::string_view(a.mask).starts_with(kOrders); }

std::vector<double> mask_rpm(const EmdArgs& a, const io::Signal& sig, const io::Channel& ch) {
  if (!wants_rpm(a)) return {};
  return shaft_speed(a, sig, ch);
}

std::vector<double> shaft_speed(const EmdArgs& a, const io::Signal& sig, const io::Channel& ch) {
  if (a.rpm_column.empty()) {
    throw InputError(fmt::format(
        "--mask {} follows the shaft speed: name its column with --rpm-column (of {}, or of "
        "--rpm-file FILE)",
        a.mask, ch.path));
  }
  io::Channel r;
  if (a.rpm_file.empty()) {
    r = io::select_channel(sig, a.rpm_column);
  } else {
    r = io::select_channel(io::read_signal(a.rpm_file), a.rpm_column);
    if (r.samples.size() != ch.samples.size() ||
        std::abs(r.sample_rate - ch.sample_rate) > 1e-9 * ch.sample_rate) {
      throw InputError(fmt::format(
          "{}: --rpm-column {} has {} samples at {} Hz, {} has {} at {} Hz; they must match",
          a.rpm_file, a.rpm_column, r.samples.size(), r.sample_rate, ch.path, ch.samples.size(),
          ch.sample_rate));
    }
  }
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    if (!std::isfinite(r.samples[i])) {
      throw InputError(
          fmt::format("{}: --rpm-column {} is not finite at sample {}", r.path, a.rpm_column, i));
    }
  }
  return std::move(r.samples);
}

DecompositionInput load_decomposition_input(const InputArgs& in, const EmdArgs& a) {
  if (!wants_rpm(a)) return {load_input(in), {}};
  io::ReadOptions ro;
  ro.sample_rate = in.sample_rate;
  ro.allow_nonfinite = in.allow_nonfinite;
  const io::Signal sig = io::read_signal(in.path, ro);
  DecompositionInput d{io::select_channel(sig, in.channel), {}};
  d.rpm = mask_rpm(a, sig, d.channel);
  return d;
}

hht::Decomposition decompose(std::span<const double> x, const EmdArgs& a, const Globals& g,
                             double fs, std::span<const double> rpm) {
  enum class Kind { emd, eemd, ceemdan, iceemdan };
  const Kind kind = pick<Kind>("--method", a.method,
                               {{"emd", Kind::emd},
                                {"eemd", Kind::eemd},
                                {"ceemdan", Kind::ceemdan},
                                {"iceemdan", Kind::iceemdan}});
  const hht::EmdOptions eo = emd_options(a);
  if (wants_rpm(a) && rpm.size() != x.size()) {
    throw InputError(fmt::format("--mask {}: the shaft speed has {} values for {} samples", a.mask,
                                 rpm.size(), x.size()));
  }
  // Order masks as fixed masks on the signal resampled to uniform angle: --mask-domain angle,
  // or auto (the default) for plain masked EMD on a shaft that turns throughout, where it
  // measured better than the time domain (docs/conventions-emd.md#masked-sifting). Ensembles
  // stay in the time domain: their noise, added on the resampled grid, left the masked IMFs
  // without the orders (correlation 0.00 with them on the sweep test).
  const bool turning = std::all_of(rpm.begin(), rpm.end(), [](double r) { return r > 0.0; });
  if (wants_rpm(a) && a.mask_domain == "angle" && kind != Kind::emd) {
    throw InputError(
        fmt::format("--mask-domain angle works with --method emd only (the ensembles' noise on the "
                    "resampled grid loses the orders); give --mask-domain time for --method {}",
                    a.method));
  }
  const bool angle = wants_rpm(a) && (a.mask_domain == "angle" ||
                                      (a.mask_domain == "auto" && kind == Kind::emd && turning));
  if (kind == Kind::emd) {
    hht::Decomposition d =
        a.mask.empty() ? hht::emd(x, eo)
        : angle        ? hht::in_angle_domain(x, mask_options(a, fs, rpm),
                                              [&eo](std::span<const double> y, const hht::MaskOptions& m) {
                                         return hht::mask_emd(y, eo, m);
                                       })
                       : hht::mask_emd(x, eo, mask_options(a, fs, rpm));
    warn_if_suspect(d, g);
    return d;
  }
  // The progress callback counts members (EEMD) or members x stages; the bar's total is an
  // upper bound for the latter (the automatic IMF count).
  std::size_t stages = 1;
  for (std::size_t m = x.size(); m > 3; m >>= 1) ++stages;
  const std::size_t total = kind == Kind::eemd ? a.ensemble : a.ensemble * stages;
  io::Progress bar(a.method, total, io::Progress::wanted(g.quiet));
  hht::EnsembleOptions o{
      .emd = eo,
      .ensemble_size = a.ensemble,
      .noise_strength = a.noise,
      .seed = a.seed,
      .threads = a.threads,
      .progress = [&bar](std::size_t done, std::size_t) { bar.update(done); },
      .mask = a.mask.empty() ? std::nullopt : std::optional(mask_options(a, fs, rpm))};
  hht::Decomposition d = kind == Kind::eemd      ? hht::eemd(x, o)
                         : kind == Kind::ceemdan ? hht::ceemdan(x, o)
                                                 : hht::iceemdan(x, o);
  bar.finish();
  warn_if_suspect(d, g);
  return d;
}

hht::InstantaneousOptions instantaneous_options(const SpectrumArgs& a, double fs) {
  hht::InstantaneousOptions o;
  try {
    o.method = hht::parse_frequency_method(a.if_method);
  } catch (const std::invalid_argument&) {
    throw InputError(fmt::format("--if '{}': use analytic, nht, dq or gzc", a.if_method));
  }
  o.sample_rate = fs;
  return o;
}

fft::RowMatrix<double> smoothed(fft::RowMatrix<double> map, const SmoothArgs& a) {
  if (!a.wanted()) return map;  // moved out: a map of the output's size is not copied
  return hht::gaussian_smooth(map, a.time, a.freq);
}

hht::HilbertSpectrumOptions spectrum_options(const SpectrumArgs& a, std::size_t n) {
  hht::HilbertSpectrumOptions o;
  o.grid = {a.fmin, a.fmax, a.bins, a.log ? hht::FrequencyScale::log : hht::FrequencyScale::linear};
  if (a.log && a.fmin <= 0.0) throw InputError("--log needs --fmin above 0 Hz");
  o.value = pick<hht::SpectrumValue>(
      "--value", a.value,
      {{"energy", hht::SpectrumValue::energy}, {"amplitude", hht::SpectrumValue::amplitude}});
  o.decimation = a.decimate > 0 ? a.decimate : std::max<std::size_t>(1, (n + 1999) / 2000);
  o.exclude = a.keep_unreliable ? std::uint8_t{0} : hht::kUnreliable;
  o.spread = a.spread;
  return o;
}

HhtRun run_hht(const io::Channel& ch, const EmdArgs& e, const SpectrumArgs& s, const Globals& g,
               std::span<const double> rpm, double dense_maps) {
  const auto io = instantaneous_options(s, ch.sample_rate);
  const auto so = spectrum_options(s, ch.samples.size());
  if (so.grid.fmax != 0.0 && so.grid.fmax <= so.grid.fmin) {
    throw InputError(fmt::format("--fmax {} must be above --fmin {}", so.grid.fmax, so.grid.fmin));
  }
  check_decomposition_memory(ch.samples.size(), e, ch.path);
  check_hilbert_memory(ch.samples.size(), e, s, dense_maps);
  HhtRun r;
  r.decomposition = decompose(ch.samples, e, g, ch.sample_rate, rpm);
  r.instantaneous = hht::instantaneous(r.decomposition, io);
  r.spectrum = hht::hilbert_spectrum(r.instantaneous, so);
  return r;
}

BlockPlan block_plan(std::size_t n, double fs, const EmdArgs& e, const SpectrumArgs& s,
                     const std::string& unsupported) {
  BlockPlan p;
  if (s.block == "off") return p;
  const bool forced = s.block != "auto";
  double seconds = 0.0;
  if (forced) {
    const auto v = parse_number_list(
        s.block, [](double x) { return x > 0.0 && std::isfinite(x); },
        [&](std::string_view) {
          return InputError(fmt::format(
              "--block '{}': write auto, off or the seconds kept per block (above 0)", s.block));
        });
    if (v.size() != 1) {
      throw InputError(fmt::format(
          "--block '{}': write auto, off or the seconds kept per block (above 0)", s.block));
    }
    seconds = v.front().value;
  }
  // What the blocks cannot do: a reason from the command, or from the decomposition.
  std::string why = unsupported;
  if (why.empty() && wants_rpm(e)) why = "--mask " + e.mask + " (order masks follow the run)";
  if (why.empty() && (e.mask == "zc" || e.mask == "auto")) {
    why = "--mask " + e.mask + " (each block would choose its own masks)";
  }
  if (!forced && (n <= kBlockwiseAbove || !why.empty())) return p;
  if (!why.empty()) {
    throw InputError(
        fmt::format("--block {}: {} is not done block-wise; give --block off", s.block, why));
  }
  const auto samples_of = [fs](double sec) {
    return static_cast<std::size_t>(std::llround(std::min(sec * fs, 1e15)));
  };
  p.blockwise = true;
  p.options.block = forced ? std::max<std::size_t>(1, samples_of(seconds)) : kBlockInterior;
  p.options.overlap =
      s.block_overlap > 0.0 ? std::max<std::size_t>(1, samples_of(s.block_overlap)) : kBlockOverlap;
  const std::size_t reach = hht::blockwise_imfs(p.options.overlap);
  if (!e.mask.empty()) {
    p.options.imfs = imf_bound(n, e);  // one per mask
  } else if (e.max_imfs && *e.max_imfs > 0) {
    if (*e.max_imfs > reach) {
      throw InputError(fmt::format(
          "--max-imfs {}: a block overlap of {} samples holds {} IMFs (floor(log2 overlap)); "
          "give a longer --block-overlap or fewer IMFs",
          *e.max_imfs, p.options.overlap, reach));
    }
    p.options.imfs = *e.max_imfs;
  } else {
    p.options.imfs = reach;
  }
  return p;
}

hht::HilbertSpectrum run_blockwise(io::ChannelReader& in, const EmdArgs& e, const SpectrumArgs& s,
                                   const Globals& g, const BlockPlan& plan, double dense_maps) {
  const std::size_t n = in.size();
  const double fs = in.sample_rate();
  const auto io = instantaneous_options(s, fs);
  const auto so = spectrum_options(s, n);
  if (so.grid.fmax != 0.0 && so.grid.fmax <= so.grid.fmin) {
    throw InputError(fmt::format("--fmax {} must be above --fmin {}", so.grid.fmax, so.grid.fmin));
  }
  const hht::BlockwiseOptions& bo = plan.options;
  const std::size_t extended = std::min(n, bo.block + 2 * bo.overlap);
  EmdArgs per_block = e;
  per_block.max_imfs = bo.imfs;
  check_blockwise_memory(n, extended, per_block, s, dense_maps);
  io::Progress bar("blocks", (n + bo.block - 1) / bo.block, io::Progress::wanted(g.quiet));
  hht::BlockwiseOptions o = bo;
  o.progress = [&bar](std::size_t done, std::size_t) { bar.update(done); };
  Globals quiet = g;
  quiet.quiet = true;  // no bar or warning per block: one line for the run below
  std::size_t capped = 0, capped_blocks = 0, first_capped = 0;
  auto spectrum = hht::blockwise_hilbert_spectrum(
      n, [&in](std::size_t first, std::span<double> out) { in.read(first, out); },
      [&](std::span<const double> x, std::size_t first, std::size_t imfs) {
        EmdArgs b = per_block;
        b.max_imfs = imfs;
        b.seed = e.seed + first;
        hht::Decomposition d = decompose(x, b, quiet, fs);
        const auto k = static_cast<std::size_t>(std::count_if(
            d.stats.begin(), d.stats.end(), [](const hht::ImfStats& st) { return !st.converged; }));
        if (k > 0 && capped_blocks++ == 0) first_capped = first;
        capped += k;
        return d;
      },
      io, so, o);
  bar.finish();
  if (capped > 0 && !g.quiet) {
    fmt::print(stderr,
               "sift: warning: {} IMF(s) in {} block(s) hit the sifting cap (first in the block "
               "from {:.6g} s) without meeting the stop rule; raise --max-siftings or try "
               "--stop sd:0.2\n",
               capped, capped_blocks, static_cast<double>(first_capped) / fs);
  }
  return spectrum;
}

SpectrumRun spectrum_run(const InputArgs& in, const EmdArgs& e, const SpectrumArgs& s,
                         const Globals& g, double dense_maps) {
  SpectrumRun out;
  DecompositionInput input;
  if (s.block == "off" || wants_rpm(e)) {
    input = load_decomposition_input(in, e);
    // Refuses a forced --block for order masks.
    (void)block_plan(input.channel.samples.size(), input.channel.sample_rate, e, s);
  } else {
    io::ReadOptions ro;
    ro.sample_rate = in.sample_rate;
    ro.allow_nonfinite = in.allow_nonfinite;
    io::ChannelReader reader(in.path, ro, in.channel);
    const BlockPlan plan = block_plan(reader.size(), reader.sample_rate(), e, s);
    if (plan.blockwise) {
      out.spectrum = run_blockwise(reader, e, s, g, plan, dense_maps);
      out.imfs = plan.options.imfs;
      out.channel = reader.name();
      out.start_time = reader.start_time();
      out.blockwise = true;
      return out;
    }
    // Decomposed whole: read as load_input reads it (the held channel is that read).
    input.channel = reader.streamed() ? load_input(in) : reader.take();
  }
  HhtRun r = run_hht(input.channel, e, s, g, input.rpm, dense_maps);
  out.spectrum = std::move(r.spectrum);
  out.imfs = r.decomposition.size();
  out.channel = input.channel.name;
  out.start_time = input.channel.start_time;
  return out;
}

}  // namespace sift::cli
