// SPDX-License-Identifier: GPL-2.0-or-later
// `sift study OUTDIR`: every result of the paper that Sift computes, regenerated into one
// folder (figures as PNG, numbers as CSV/JSON, report.md with the paper's numbers beside
// Sift's). The stages live in cli/study/.
#include "study/study.hpp"

#include <fmt/core.h>

#include <memory>
#include <thread>

#include "app/command.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/progress.hpp"

namespace {

namespace study = sift::cli::study;

struct Args {
  std::string outdir;
  std::string config;  // empty: the built-in Table 1-3 parameters
  std::vector<std::string> only;
  bool quick = false;
  bool force = false;
  bool list = false;
  unsigned threads = 0;
  std::uint64_t seed = 1;
};

void run(const Args& a, const sift::cli::Globals& g) {
  if (a.list) {
    for (const auto& s : study::stages()) fmt::print("{:<12} {}\n", s.name, s.title);
    return;
  }
  if (a.outdir.empty())
    throw sift::cli::InputError(
        "study: OUTDIR is required (sift study OUTDIR; --list shows the stages)");
  study::Options o;
  o.quick = a.quick;
  o.threads = a.threads;
  o.seed = a.seed;
  o.config_path = a.config;
  o.params = sift::cli::load_powertrain(a.config);
  o.command_line = g.command_line;
  study::run_study(a.outdir, o, a.only, a.force, sift::io::Progress::wanted(g.quiet));
  if (!g.quiet) fmt::print("study written to {} (report.md, summary.json)\n", a.outdir);
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "study",
      "Regenerate the paper's results into OUTDIR: Table 2, modes and sensitivities, engine "
      "torque and clutch pressures, the 1->6 shift sequence and the HHT/STFT of the 2->3 "
      "shift, engine sweeps and Table 4, the Campbell diagram and the absorber study; figures "
      "as PNG, numbers as CSV/JSON, report.md beside the paper's numbers");
  cmd->add_option("OUTDIR", a->outdir,
                  "Folder to create (must not exist or be empty; see --force). Written under a "
                  "temporary name and renamed into place when every stage has succeeded");
  cmd->add_option("--config", a->config, "Powertrain configuration (JSON)")->capture_default_str();
  cmd->add_option("--only", a->only, "Run only these stages (comma-separated; --list shows them)")
      ->delimiter(',');
  cmd->add_flag("--quick", a->quick,
                "Shortened runs (seconds instead of minutes) for smoke tests; numbers are coarser");
  cmd->add_flag("--force", a->force,
                "Replace OUTDIR if it exists (only once the new study is complete)");
  cmd->add_flag("--list", a->list, "List the stages and exit");
  cmd->add_option("--threads", a->threads, "Threads for the noise-assisted EMD (0 = all cores)")
      ->check(sift::cli::Range(0U, 1024U))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the noise-assisted EMD")->capture_default_str();
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::Registrar reg{"study", 60, &setup};

}  // namespace
