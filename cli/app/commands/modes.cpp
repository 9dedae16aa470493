// SPDX-License-Identifier: GPL-2.0-or-later
// `sift modes`: natural frequencies, damping ratios (the paper's −Re/Im and the usual −Re/|λ|)
// and mode shapes of the DCT powertrain per gear, from the complex eigenproblem of Eq. 6-7.
#include "sift/sim/modes.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/powertrain_config.hpp"
#include "pipeline/simulation.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/dual_clutch.hpp"

namespace {

namespace sim = sift::sim;
using nlohmann::json;

struct Args {
  sift::cli::PowertrainArgs powertrain;
  sift::cli::AbsorberArgs absorber;
  std::string gear = "all";
  double rpm = 1500.0;
  bool json = false;
  bool shapes = false;
};

void run(const Args& a, const sift::cli::Command* cmd, const sift::cli::Globals& g) {
  const sift::cli::ModesReport r = sift::cli::modes_report(a.powertrain, a.absorber, a.gear, a.rpm);
  if (a.json) {
    json out = r.json;
    out["provenance"] = sift::io::to_json(sift::cli::provenance(cmd, g));
    fmt::print("{}\n", out.dump(2));
    return;
  }
  for (const sift::cli::GearModes& gm : r.gears) {
    const sim::LinearModel& lin = gm.model;
    const auto& modes = gm.modes;
    fmt::print("gear {} ({} variant); DOFs {}\n", gm.gear, r.variant, fmt::join(lin.dofs, " "));
    fmt::print("{:>4} {:>12} {:>10} {:>10} {:>13} {:>13}\n", "mode", "freq_Hz", "-Re/Im_%",
               "-Re/|l|_%", "Re(l)_1/s", "Im(l)_rad/s");
    for (std::size_t k = 0; k < modes.size(); ++k) {
      const sim::Mode& m = modes[k];
      const std::string paper = m.rigid ? "-"
                                : std::isfinite(m.damping_paper)
                                    ? fmt::format("{:.3f}", 100.0 * m.damping_paper)
                                    : "inf";
      fmt::print("{:>4} {:>12.4f} {:>10} {:>10.3f} {:>13.5g} {:>13.5g}\n", k + 1, m.frequency,
                 paper, 100.0 * m.damping, m.eigenvalue.real(), m.eigenvalue.imag());
    }
    if (a.shapes) {
      fmt::print("mode shapes (largest entry 1; real part, |imag| < 0.01 unless shown):\n{:>6}",
                 "dof");
      for (std::size_t k = 0; k < modes.size(); ++k) fmt::print(" {:>10}", k + 1);
      fmt::print("\n");
      for (std::size_t d = 0; d < lin.dofs.size(); ++d) {
        fmt::print("{:>6}", lin.dofs[d]);
        for (const auto& m : modes) {
          const auto v = m.shape(static_cast<Eigen::Index>(d));
          if (std::abs(v.imag()) < 0.01) {
            fmt::print(" {:>10.4f}", v.real());
          } else {
            fmt::print(" {:>10}", fmt::format("{:.3f}{:+.3f}i", v.real(), v.imag()));
          }
        }
        fmt::print("\n");
      }
    }
    fmt::print("\n");
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "modes",
      "Natural frequencies Im(l)/2pi, damping ratios -Re/Im (the paper's) and -Re/|l|, and mode "
      "shapes of the DCT powertrain per gear (complex eigenproblem, paper Eq. 6-7)");
  sift::cli::add_powertrain_options(cmd, a->powertrain);
  sift::cli::add_absorber_options(cmd, a->absorber);
  cmd->add_option("--gear", a->gear, "Gear 1..6 or all");
  cmd->add_option("--rpm", a->rpm, "Engine speed at which an rpm-following absorber is tuned")
      ->check(sift::cli::PositiveUpTo(1e5));
  cmd->add_flag("--shapes", a->shapes, "Print the mode shapes too (always in --json)");
  cmd->add_flag("--json", a->json,
                "Print JSON: per gear the DOFs and per mode frequency_hz, damping_paper, "
                "damping (ratios, not %), eigenvalue [re, im], rigid, shape {dof: [re, im]}");
  cmd->callback([a, cmd, &g] { run(*a, cmd, g); });
}

const sift::cli::Registrar reg{"modes", 40, &setup};

}  // namespace
