// SPDX-License-Identifier: GPL-2.0-or-later
// `sift marginal IN`: the marginal Hilbert spectrum of one channel, freq_hz,<value> per bin
// (time mean: for energy, the bins sum to the mean instantaneous energy), to -o or stdout.
// --energy FILE also writes the instantaneous energy against time (time_s,energy), and the
// energy inside --band LO:HI as a third column. --peaks K: instead of the spectrum, its K largest
// local maxima, rank,freq_hz,<value>,share (pipeline/tracks.hpp, marginal_peaks).
#include <fmt/core.h>

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/decompose.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/tracks.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace hht = sift::hht;

struct Args {
  sift::cli::InputArgs in;
  sift::cli::EmdArgs emd;
  sift::cli::SpectrumArgs spectrum;
  std::string band;
  std::string energy;
  std::optional<long long> peaks;
  std::string output;
};

constexpr long long kMaxPeaks = 1000;

// --peaks: rank,freq_hz,<value>,share, one row per maximum, largest first.
sift::io::Table peak_table(const hht::MarginalSpectrum& m, const hht::FrequencyGrid& grid,
                           std::size_t count, const std::string& value_name) {
  sift::io::Table t{{"rank", "freq_hz", value_name, "share"}, {{}, {}, {}, {}}};
  const auto peaks = sift::cli::marginal_peaks(m, grid, count);
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    t.columns[0].push_back(static_cast<double>(k + 1));
    t.columns[1].push_back(peaks[k].freq);
    t.columns[2].push_back(peaks[k].value);
    t.columns[3].push_back(peaks[k].share);
  }
  return t;
}

void run(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  if (!a.output.empty()) sift::io::check_writable(a.output);
  if (!a.energy.empty()) sift::io::check_writable(a.energy);
  if (!a.energy.empty() && a.spectrum.value != "energy") {
    throw sift::cli::InputError("--energy needs --value energy");
  }
  std::optional<sift::fft::Band> band;
  if (!a.band.empty()) band = sift::cli::parse_band(a.band, "--band");
  const auto r = sift::cli::spectrum_run(a.in, a.emd, a.spectrum, g);  // no dense map
  const auto m = hht::marginal_spectrum(r.spectrum);
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);
  const std::string value_name = a.spectrum.value;
  if (a.peaks) {
    const sift::io::Table t =
        peak_table(m, r.spectrum.grid, static_cast<std::size_t>(*a.peaks), value_name);
    if (a.output.empty()) {
      fmt::print("rank,freq_hz,{},share\n", value_name);
      for (std::size_t k = 0; k < t.rows(); ++k) {
        fmt::print("{},{:.17g},{:.17g},{:.17g}\n", k + 1, t.columns[1][k], t.columns[2][k],
                   t.columns[3][k]);
      }
    } else {
      sift::io::write_table(a.output, t, prov);
    }
  } else if (a.output.empty()) {
    fmt::print("freq_hz,{}\n", value_name);
    for (std::size_t b = 0; b < m.freqs.size(); ++b) {
      fmt::print("{:.17g},{:.17g}\n", m.freqs[b], m.values[b]);
    }
  } else {
    sift::io::write_table(a.output, {{"freq_hz", value_name}, {m.freqs, m.values}}, prov);
  }
  if (!a.energy.empty()) {
    sift::io::Table t{{"time_s", "energy"},
                      {r.spectrum.times, hht::instantaneous_energy(r.spectrum)}};
    for (double& v : t.columns[0]) v += r.start_time.value_or(0.0);
    if (band) {
      t.names.push_back("band_energy");
      t.columns.push_back(hht::band_energy(r.spectrum, *band));
    }
    sift::io::write_table(a.energy, t, prov);
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "marginal", "Marginal Hilbert spectrum (and instantaneous / band energy against time)");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in);
  sift::cli::add_emd_options(cmd, a->emd);
  sift::cli::add_spectrum_options(cmd, a->spectrum);
  cmd->add_option("--energy", a->energy,
                  "Also write time_s,energy[,band_energy] per time step to FILE");
  cmd->add_option("--band", a->band, "LO:HI in Hz for the band_energy column of --energy");
  cmd->add_option("--peaks", a->peaks,
                  "Write the K largest local maxima instead, K in [1, 1000]: "
                  "rank,freq_hz,<value>,share; freq_hz refined by parabolic interpolation over "
                  "the bin and its two neighbours, share = the bin's value over the sum of all "
                  "bins; fewer rows when there are fewer maxima")
      ->check(sift::cli::Range(1LL, kMaxPeaks));
  cmd->add_option("-o,--output", a->output, "marginal.csv | marginal.npy (default: stdout)");
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"marginal", 32, &setup};

}  // namespace
