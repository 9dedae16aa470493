// SPDX-License-Identifier: GPL-2.0-or-later
// `sift stft IN -o OUT.csv|OUT.npy`: the short-time Fourier transform of one channel.
// CSV: header `time_s,<f0>,<f1>,...`, one row per frame, |Z| in the chosen scaling (dB with
// --db), or `time_s,re_<f0>,im_<f0>,...` with --complex. NPY: the frames x bins matrix (frames x
// 2 bins, re/im interleaved, with --complex) and `<OUT>.json` with the axes and provenance.
// Conventions: docs/conventions-fft.md.
#include "sift/fft/stft.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/fft_settings.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "sift/io/atomic_file.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace fft = sift::fft;
using sift::cli::InputError;

struct Args {
  sift::cli::InputArgs in;
  std::string output;
  std::string preset = "default";
  std::optional<std::size_t> frame, nfft;
  sift::cli::HopArgs hop;
  sift::cli::WindowArgs window;
  bool no_center = false;
  std::optional<std::string> padding;
  bool pad_end = false;
  std::optional<std::string> detrend;
  std::optional<std::string> scaling;
  bool db = false;
  bool complex = false;
  double fmin = 0.0;
  std::optional<double> fmax;
  std::string wisdom;
  sift::cli::PlotArgs plot;
  std::string rpm_column;
  std::vector<double> orders{2.0, 4.0};
};

/// The speed at each frame time, linearly interpolated from an rpm column sampled with x.
std::vector<double> rpm_at(const std::vector<double>& rpm, double fs, double t0,
                           const std::vector<double>& times) {
  std::vector<double> out;
  out.reserve(times.size());
  for (const double t : times) {
    const double u = std::clamp((t - t0) * fs, 0.0, static_cast<double>(rpm.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(u), rpm.size() - 1);
    const std::size_t j = std::min(i + 1, rpm.size() - 1);
    const double w = u - static_cast<double>(i);
    out.push_back((1.0 - w) * rpm[i] + w * rpm[j]);
  }
  return out;
}

fft::StftOptions make_options(const Args& a, double fs) {
  fft::StftOptions o =
      a.preset == "scipy" ? fft::StftOptions::scipy(a.frame.value_or(256), fs) : fft::StftOptions{};
  o.sample_rate = fs;
  if (a.frame) o.frame_size = *a.frame;
  if (const auto hop = sift::cli::resolve_hop(a.hop, o.frame_size, "--frame")) {
    o.hop_size = *hop;
    o.overlap = 0;
  } else if (o.hop_size > o.frame_size) {
    throw InputError(fmt::format(
        "--frame {} is shorter than the default hop of {} samples: give --hop (e.g. --hop {})",
        o.frame_size, o.hop_size, std::max<std::size_t>(1, o.frame_size / 4)));
  }
  if (a.nfft) o.nfft = *a.nfft;
  sift::cli::check_nfft(o.nfft, o.frame_size, "--frame");
  sift::cli::apply_window(a.window, o.window);
  if (a.no_center) o.center = false;
  if (a.padding) o.padding = *a.padding == "zeros" ? fft::Padding::zeros : fft::Padding::reflect;
  if (a.pad_end) o.pad_end = true;
  if (a.detrend) o.detrend = *a.detrend == "constant" ? fft::Detrend::constant : fft::Detrend::none;
  o.validate();  // std::invalid_argument naming the field: exit 2
  return o;
}

/// Bins [first, last) whose frequency lies in [fmin, fmax].
std::pair<std::size_t, std::size_t> band_bins(const std::vector<double>& freqs, double fmin,
                                              double fmax) {
  std::size_t first = freqs.size(), last = 0;
  for (std::size_t b = 0; b < freqs.size(); ++b)
    if (freqs[b] >= fmin && freqs[b] <= fmax) {
      first = std::min(first, b);
      last = b + 1;
    }
  if (first >= last)
    throw InputError(
        fmt::format("--fmin {} / --fmax {}: no frequency bin in that band (bins are "
                    "{} Hz apart up to {} Hz)",
                    fmin, fmax, freqs.size() > 1 ? freqs[1] : 0.0, freqs.back()));
  return {first, last};
}

/// 20 log10 (amplitudes) or 10 log10 (powers), floored at 1e-30 of the unit.
double to_db(double v, bool amplitude) {
  const double floored = std::max(v, 1e-30);
  return (amplitude ? 20.0 : 10.0) * std::log10(floored);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// --wisdom FILE: plan with FFTW_MEASURE, starting from the wisdom in FILE when it exists.
void import_wisdom_file(const std::string& path) {
  if (path.empty() || !std::filesystem::exists(path)) return;
  if (!fft::import_wisdom(sift::io::read_text_file(path))) {
    throw InputError(fmt::format("{}: not FFTW wisdom (delete it to start afresh)", path));
  }
}

void export_wisdom_file(const std::string& path) {
  if (path.empty()) return;
  sift::io::AtomicFile f(path);
  f.stream() << fft::export_wisdom();
  f.commit();
}

/// The band's cells, frames x (bins * per_bin) (the CSV rows): |Z| in the scaling (dB with
/// --db), or re, im of each bin with --complex; and, for the picture, the band's magnitudes
/// before dB (empty when nothing is drawn).
struct BandCells {
  std::size_t first = 0, frames = 0, bins = 0, per_bin = 1;
  fft::RowMatrix<double> cells;
  fft::RowMatrix<double> linear;
};

BandCells complex_cells(const fft::Spectrogram& z, const Args& a) {
  const auto [first, last] = band_bins(z.freqs, a.fmin, a.fmax.value_or(z.freqs.back()));
  BandCells out;
  out.first = first;
  out.frames = z.frames();
  out.bins = last - first;
  out.per_bin = 2;
  const std::size_t frames = out.frames, bins = out.bins;
  out.cells.resize(static_cast<Eigen::Index>(frames), static_cast<Eigen::Index>(2 * bins));
  double* cell = out.cells.data();
  for (std::size_t k = 0; k < frames; ++k)
    for (std::size_t b = 0; b < bins; ++b) {
      const auto v = z.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(first + b));
      *cell++ = v.real();
      *cell++ = v.imag();
    }
  return out;
}

/// The cells of a magnitude spectrogram, taken over without a copy when they are the whole of
/// it in its own unit (the default): the spectrogram is the result.
BandCells magnitude_cells(fft::MagnitudeSpectrogram&& m, fft::SpectrumScaling scaling,
                          const Args& a, bool picture) {
  const auto [first, last] = band_bins(m.freqs, a.fmin, a.fmax.value_or(m.freqs.back()));
  BandCells out;
  out.first = first;
  out.frames = static_cast<std::size_t>(m.values.rows());
  out.bins = last - first;
  const auto f = static_cast<Eigen::Index>(first), nb = static_cast<Eigen::Index>(out.bins);
  const bool whole = first == 0 && nb == m.values.cols();
  if (picture) out.linear = m.values.middleCols(f, nb);
  if (whole && !a.db) {
    out.cells = std::move(m.values);
    return out;
  }
  const bool amplitude = fft::is_amplitude(scaling);
  out.cells = m.values.middleCols(f, nb);
  if (a.db) {
    for (double& v : out.cells.reshaped()) v = to_db(v, amplitude);
  }
  return out;
}

/// The picture: a time-frequency map, or with --rpm-column a Campbell map (frames placed at the
/// engine speed of their centre, the orders drawn over).
void draw(const Args& a, const sift::io::Signal& sig, const sift::io::Channel& ch,
          const fft::StftOptions& opts, fft::SpectrumScaling scaling, const BandCells& c,
          const std::vector<double>& times, const std::vector<double>& freqs) {
  if (a.complex) throw InputError("--complex has no picture: drop --png/--svg or --complex");
  namespace plot = sift::plot;
  const bool amplitude = fft::is_amplitude(scaling);
  plot::Panel p = sift::cli::time_frequency_panel(
      sift::cli::time_frequency_map(c.linear, times, freqs,
                                    amplitude ? plot::ZScale::amplitude_db : plot::ZScale::power_db,
                                    a.plot, fft::to_string(scaling) + " (dB)"),
      fmt::format("{} {} / hop {}", fft::to_string(opts.window.kind), opts.frame_size, opts.hop()));
  if (!a.rpm_column.empty()) {
    const auto rpm = sift::io::select_channel(sig, a.rpm_column).samples;
    std::vector<double> x = rpm_at(rpm, ch.sample_rate, ch.start_time.value_or(0.0), times);
    for (std::size_t k = 1; k < x.size(); ++k) {
      if (!(x[k] > x[k - 1])) {
        throw InputError(fmt::format(
            "--rpm-column {}: the speed must rise from frame to frame for an rpm map (it "
            "does not near t = {:.3f} s); use a run-up, or drop --rpm-column",
            a.rpm_column, times[k]));
      }
    }
    p.heatmap->x = x;
    p.x.label = "engine speed (rpm)";
    p.lines = plot::engine_order_lines(a.orders, x.front(), x.back());
  }
  sift::cli::write_plot({.title = a.plot.title.empty() ? "STFT of " + ch.name : a.plot.title,
                         .panels = {std::move(p)}},
                        a.plot);
}

/// OUT.npy: the cells as a matrix, and OUT.npy.json with the axes and provenance.
void write_npy_result(const Args& a, const sift::io::Channel& ch, const fft::StftOptions& opts,
                      const BandCells& c, const std::vector<double>& times,
                      const std::vector<double>& freqs, const std::string& unit,
                      const sift::io::Provenance& prov) {
  sift::io::write_npy(a.output, c.cells, /*nan_is_missing=*/a.in.allow_nonfinite);
  sift::io::write_json(
      a.output + ".json",
      {{"layout", a.complex ? "frames x (2 bins): re, im of each bin in turn" : "frames x bins"},
       {"values", unit},
       {"times_s", times},
       {"freqs_hz", freqs},
       {"sample_rate", ch.sample_rate},
       {"frame_size", opts.frame_size},
       {"hop", opts.hop()},
       {"nfft", opts.fft_size()},
       {"provenance", sift::io::to_json(prov)}});
}

/// OUT.csv: time_s, then one column per bin (re_/im_ pairs with --complex).
void write_csv_result(const Args& a, const BandCells& c, const std::vector<double>& times,
                      const std::vector<double>& freqs, const sift::io::Provenance& prov) {
  sift::io::Table t;
  t.names.push_back("time_s");
  t.columns.push_back(times);
  for (std::size_t b = 0; b < c.bins; ++b)
    for (std::size_t j = 0; j < c.per_bin; ++j) {
      const std::string f = fmt::format("{}", freqs[b]);
      t.names.push_back(a.complex ? (j == 0 ? "re_" : "im_") + f : f);
      std::vector<double> col(c.frames);
      const double* cells = c.cells.data();
      for (std::size_t k = 0; k < c.frames; ++k) col[k] = cells[(k * c.bins + b) * c.per_bin + j];
      t.columns.push_back(std::move(col));
    }
  t.nan_is_missing = a.in.allow_nonfinite;  // NaN samples, let through, give NaN cells
  sift::io::write_csv(a.output, t, prov);
}

void run(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  if (a.output.empty() && !a.plot.wanted()) {
    throw InputError("nothing to write: give -o OUT.csv|OUT.npy and/or --png/--svg");
  }
  const bool npy = ends_with(a.output, ".npy");
  if (!a.output.empty()) {
    if (!npy && !ends_with(a.output, ".csv"))
      throw InputError(fmt::format("{}: write the STFT as .csv or .npy", a.output));
    sift::io::check_writable(a.output);
  }
  sift::cli::check_plot_outputs(a.plot);
  if (!a.wisdom.empty()) sift::io::check_writable(a.wisdom);
  sift::io::ReadOptions ro;
  ro.sample_rate = a.in.sample_rate;
  ro.allow_nonfinite = a.in.allow_nonfinite;
  const sift::io::Signal sig = sift::io::read_signal(a.in.path, ro);
  const auto ch = sift::io::select_channel(sig, a.in.channel);
  if (!a.rpm_column.empty() && !a.plot.wanted()) {
    throw InputError("--rpm-column draws an rpm-frequency (Campbell) map: add --png or --svg");
  }
  fft::StftOptions opts = make_options(a, ch.sample_rate);
  // A frame given longer than the signal is refused; the default one is zero-padded.
  if (a.frame) sift::cli::check_frame(*a.frame, ch.samples.size(), "--frame", ch.path);
  if (!a.wisdom.empty()) {
    opts.rigor = fft::Rigor::measure;
    import_wisdom_file(a.wisdom);
  }
  const fft::SpectrumScaling scaling =
      fft::parse_spectrum_scaling(a.scaling.value_or(a.preset == "scipy" ? "magnitude" : "peak"));
  if (a.complex && (a.db || a.scaling))
    throw InputError("--complex writes the complex STFT (scipy scaling): drop --db/--scaling");
  // The spectrogram, its magnitudes, the band's cells, the table or matrix written, the picture.
  sift::cli::check_stft_memory(
      ch.samples.size(), opts, 5.0,
      fmt::format("--frame {} --hop {} --nfft {}", opts.frame_size, opts.hop(), opts.fft_size()));

  // The complex STFT is kept only when it is the output (--complex): magnitudes are computed
  // frame by frame, the same numbers as fft::magnitude(fft::stft(...)) without the complex
  // matrix of twice their size.
  std::vector<double> times, freqs_all;
  BandCells c;
  if (a.complex) {
    const fft::Spectrogram z = fft::stft(ch.samples, opts);
    times = z.times;
    freqs_all = z.freqs;
    if (z.frames() > 0) c = complex_cells(z, a);
  } else {
    fft::MagnitudeSpectrogram m = fft::spectrogram(ch.samples, opts, scaling);
    times = std::move(m.times);
    freqs_all = m.freqs;
    if (m.values.rows() > 0) c = magnitude_cells(std::move(m), scaling, a, a.plot.wanted());
  }
  export_wisdom_file(a.wisdom);
  if (times.empty())
    throw InputError(fmt::format("{}: {} samples give no frame of {} (use --pad-end)", ch.path,
                                 ch.samples.size(), opts.frame_size));

  const auto band_begin = freqs_all.begin() + static_cast<std::ptrdiff_t>(c.first);
  const std::vector<double> freqs(band_begin, band_begin + static_cast<std::ptrdiff_t>(c.bins));
  if (ch.start_time) {
    for (double& t : times) t += *ch.start_time;
  }
  if (a.plot.wanted()) draw(a, sig, ch, opts, scaling, c, times, freqs);
  if (a.output.empty()) return;
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);
  if (npy) {
    const std::string unit = a.complex ? "complex (Z = DFT(w x) / sum(w))"
                                       : fft::to_string(scaling) + (a.db ? " dB" : "");
    write_npy_result(a, ch, opts, c, times, freqs, unit, prov);
  } else {
    write_csv_result(a, c, times, freqs, prov);
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "stft", "Short-time Fourier transform: |Z| per frame and bin (docs/conventions-fft.md)");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in, sift::cli::NonFinite::allowed);
  cmd->add_option("-o,--output", a->output, "OUT.csv (time_s,<f0>,<f1>,...) or OUT.npy (+ .json)");
  sift::cli::add_plot_options(cmd, a->plot);
  cmd->add_option("--rpm-column", a->rpm_column,
                  "With --png/--svg: draw an rpm-frequency (Campbell) map, frames placed at the "
                  "speed in this column (e.g. rpm of a `sift simulate sweep` trace)");
  cmd->add_option("--orders", a->orders, "Engine-order lines over the Campbell map")
      ->delimiter(',')
      ->check(sift::cli::PositiveUpTo(1000.0));
  cmd->add_option("--wisdom", a->wisdom,
                  "Plan with FFTW_MEASURE, reading and updating FFTW wisdom in FILE (faster "
                  "repeated runs; results agree to rounding)");
  cmd->add_option("--preset", a->preset,
                  "default | scipy (scipy.signal.stft's defaults; magnitudes then equal "
                  "abs(scipy.signal.stft(x, fs, nperseg=FRAME)[2]).T)")
      ->check(sift::cli::IsMember({"default", "scipy"}));
  cmd->add_option("--frame", a->frame, "Frame (window) length in samples [default 1024; scipy 256]")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  sift::cli::add_hop_options(cmd, a->hop, "--frame", "default 256; scipy frame/2");
  cmd->add_option("--nfft", a->nfft, "DFT length >= frame (zero padding) [default frame]")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  sift::cli::add_window_options(cmd, a->window, true);
  cmd->add_flag("--no-center", a->no_center, "Frames start at sample 0 instead of being centred");
  cmd->add_option("--padding", a->padding, "Centring pad: zeros | reflect [reflect; scipy zeros]")
      ->check(sift::cli::IsMember({"zeros", "reflect"}));
  cmd->add_flag("--pad-end", a->pad_end, "Zero-fill the tail to keep the last partial frame");
  cmd->add_option("--detrend", a->detrend, "none | constant (subtract each frame's mean) [none]")
      ->check(sift::cli::IsMember({"none", "constant"}));
  cmd->add_option("--scaling", a->scaling,
                  "peak | rms | power | psd | magnitude [peak; scipy magnitude]")
      ->check(sift::cli::IsMember({"peak", "rms", "power", "psd", "magnitude"}));
  cmd->add_flag("--db", a->db, "Decibels: 20 log10 of amplitudes, 10 log10 of power/psd");
  cmd->add_flag("--complex", a->complex, "Write the complex STFT (real and imaginary parts)");
  cmd->add_option("--fmin", a->fmin, "Lowest frequency written, Hz [0]")
      ->check(sift::cli::NonNegativeNumber);
  cmd->add_option("--fmax", a->fmax, "Highest frequency written, Hz [fs/2]")
      ->check(sift::cli::NonNegativeNumber);
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"stft", 20, &setup};

}  // namespace
