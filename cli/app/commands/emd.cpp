// SPDX-License-Identifier: GPL-2.0-or-later
// `sift emd IN`: empirical mode decomposition (EMD, EEMD, CEEMDAN, ICEEMDAN) of one channel.
// Writes time_s, imf_1..imf_K, residue (CSV/NPY/WAV by extension) and, with --summary, the
// diagnostics as JSON. Ensembles draw a progress bar on stderr.
#include <fmt/core.h>

#include <chrono>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/decompose.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "sift/hht/decomposition.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace hht = sift::hht;

struct Args {
  sift::cli::InputArgs in;
  sift::cli::EmdArgs emd;
  std::string output;
  std::string summary;
  sift::cli::PlotArgs plot;
};

nlohmann::json summary_json(const hht::Decomposition& d, const Args& a, std::size_t n, double fs,
                            double seconds, const sift::io::Provenance& p) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : p.parameters) params[k] = v;
  nlohmann::json j = sift::cli::decomposition_summary(d);
  j.update({{"input", a.in.path},
            {"method", a.emd.method},
            {"preset", a.emd.preset},
            {"samples", n},
            {"sample_rate", fs},
            {"elapsed_s", seconds},
            {"provenance", {{"command_line", p.command_line}, {"parameters", params}}}});
  return j;
}

void run(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  (void)sift::cli::emd_options(a.emd);  // malformed options fail before the input is read
  if (a.output.empty() && !a.plot.wanted()) {
    throw sift::cli::InputError("nothing to write: give -o imfs.csv|.npy|.wav and/or --png/--svg");
  }
  if (!a.output.empty()) sift::io::check_writable(a.output);
  sift::cli::check_plot_outputs(a.plot);
  if (!a.summary.empty()) sift::io::check_writable(a.summary);
  const auto [ch, rpm] = sift::cli::load_decomposition_input(a.in, a.emd);
  const std::size_t n = ch.samples.size();
  sift::cli::check_decomposition_memory(n, a.emd, ch.path);
  const auto t0 = std::chrono::steady_clock::now();
  const hht::Decomposition d = sift::cli::decompose(ch.samples, a.emd, g, ch.sample_rate, rpm);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The result is written from where the decomposition left it: the table only points at it.
  std::vector<double> time(n);
  const double start = ch.start_time.value_or(0.0);
  for (std::size_t i = 0; i < n; ++i) time[i] = start + static_cast<double>(i) / ch.sample_rate;
  sift::io::TableView t;
  t.names.emplace_back("time_s");
  t.columns.emplace_back(time);
  for (std::size_t k = 0; k < d.size(); ++k) {
    t.names.push_back(fmt::format("imf_{}", k + 1));
    t.columns.push_back(d.imf(k));
  }
  t.names.emplace_back("residue");
  t.columns.emplace_back(d.residual.data(), static_cast<std::size_t>(d.residual.size()));
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);
  if (!a.output.empty()) sift::io::write_table(a.output, t, prov, ch.sample_rate);
  if (a.plot.wanted()) {
    sift::cli::write_plot(
        sift::cli::trace_stack(t, a.plot.title.empty()
                                      ? fmt::format("{} of {}", a.emd.method, ch.name)
                                      : a.plot.title),
        a.plot);
  }
  if (!a.summary.empty()) {
    sift::io::write_json(a.summary, summary_json(d, a, n, ch.sample_rate, seconds, prov));
  }
  if (!g.quiet) {
    fmt::print(stderr, "{}: {} IMFs + residue ({}), {:.3f} s{}\n", a.emd.method, d.size(),
               hht::to_string(d.stop), seconds,
               d.all_converged() ? "" : "; some IMFs hit the sifting cap");
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd =
      app.add_subcommand("emd", "Empirical mode decomposition: EMD, EEMD, CEEMDAN, ICEEMDAN");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in);
  sift::cli::add_emd_options(cmd, a->emd);
  cmd->add_option("-o,--output", a->output, "imfs.csv | imfs.npy | imfs.wav");
  a->plot.height = 900;
  sift::cli::add_plot_options(cmd, a->plot);
  cmd->add_option("--summary", a->summary, "Diagnostics as JSON");
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"emd", 30, &setup};

}  // namespace
