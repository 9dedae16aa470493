// SPDX-License-Identifier: GPL-2.0-or-later
// `sift study OUTDIR`: the paper's results regenerated end to end. The study is a list of
// stages (Table 2 and the modes, the excitation, the shifts and their HHT, the sweeps and
// Table 4, the Campbell diagram, the absorber study); each stage is one function in its own
// file of cli/study/ that computes its numbers from the libraries, writes its figures
// (PNG) and tables (CSV/JSON) through the Context, and adds its section, with the paper's
// numbers beside Sift's, to the report.
//
// The command writes everything into a temporary folder beside OUTDIR and renames it into
// place only when every stage has succeeded, so a failed or interrupted study never leaves a
// folder that looks complete.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sift/io/table.hpp"
#include "sift/plot/figure.hpp"
#include "sift/sim/dual_clutch.hpp"

namespace sift::cli::study {

struct Options {
  /// Full study (minutes) or quick (seconds: shorter sweeps, coarser output rates, smaller
  /// ensembles) for tests and smoke runs. Stages read their durations from duration().
  bool quick = false;
  unsigned threads = 0;    ///< ensemble threads, 0 = all cores
  std::uint64_t seed = 1;  ///< noise-assisted EMD
  sim::dual_clutch::Parameters
      params{};              ///< the powertrain (samples/dct_powertrain.json or built in)
  std::string config_path;   ///< where params came from ("" = built-in Table 1-3)
  std::string command_line;  ///< recorded in every CSV header and in summary.json
};

/// The report, in Markdown: one section per stage with tables of the paper's numbers beside
/// Sift's and links to the figures.
class Report {
 public:
  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);
  /// A Markdown table; every row has header.size() cells.
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  /// An image link to a figure the stage wrote (relative to OUTDIR).
  void figure(const std::string& file, const std::string& caption);
  [[nodiscard]] const std::string& markdown() const noexcept { return text_; }

 private:
  std::string text_;
};

/// What a stage works with. Files are named relative to the study folder; every write is
/// atomic and recorded in files().
class Context {
 public:
  Context(std::filesystem::path dir, Options opts);

  [[nodiscard]] const Options& options() const noexcept { return opts_; }
  [[nodiscard]] const sim::dual_clutch::Parameters& params() const noexcept { return opts_.params; }
  /// `full` seconds in a full study, `quick` in a quick one.
  [[nodiscard]] double duration(double full, double quick) const noexcept {
    return opts_.quick ? quick : full;
  }

  /// Absolute path for `name` (sub-folders are created); records the name.
  [[nodiscard]] std::string path(const std::string& name);
  /// CSV with the provenance header (the study's command line, the stage and `parameters`).
  void csv(const std::string& name, const io::Table& t,
           const std::vector<std::pair<std::string, std::string>>& parameters = {});
  void png(const std::string& name, const plot::Figure& fig, int width = 1200, int height = 700);
  void json(const std::string& name, const nlohmann::json& j);

  /// This stage's numbers in summary.json: results()["<stage>"] is set by the runner to what
  /// the stage puts here.
  [[nodiscard]] nlohmann::json& results() noexcept { return results_; }
  [[nodiscard]] Report& report() noexcept { return report_; }
  /// Fraction of the current stage done, [0, 1] (drives the progress bar).
  void progress(double fraction) const {
    if (progress_) progress_(fraction);
  }

  [[nodiscard]] const std::vector<std::string>& files() const noexcept { return files_; }

  // Set by the runner.
  void begin_stage(const std::string& name, std::function<void(double)> progress);
  [[nodiscard]] nlohmann::json take_results();

 private:
  std::filesystem::path dir_;
  Options opts_;
  std::string stage_;
  Report report_;
  nlohmann::json results_ = nlohmann::json::object();
  std::function<void(double)> progress_;
  std::vector<std::string> files_;
};

/// One stage. `weight` is its share of the progress bar (about its run time in seconds).
struct Stage {
  const char* name;  ///< used by --only and as the key in summary.json
  const char* title;
  double weight;
  void (*run)(Context&);
};

/// The stages in the order the study runs them.
[[nodiscard]] const std::vector<Stage>& stages();

// The stages (one file each in cli/study/, stage_*.cpp).
void modes_stage(Context& c);       ///< Table 2 (both variants), Fig. 2, Fig. 3-8
void excitation_stage(Context& c);  ///< Fig. 9, Fig. 10
void shift_stage(Context& c);       ///< Fig. 11, Fig. 12 (HHT and STFT of the 2 -> 3 shift)
void sweep_stage(Context& c);       ///< Fig. 13-14, Table 4 (physical and paper-literal)
void campbell_stage(Context& c);    ///< Fig. 15
void absorber_stage(Context& c);    ///< Fig. 16-23, Fig. 18/19, the reductions table

/// Runs the selected stages (all when `only` is empty) into OUTDIR as described above.
/// Throws InputError for an unknown stage name or an unusable OUTDIR; a stage's failure
/// propagates after the temporary folder is removed.
void run_study(const std::filesystem::path& outdir, const Options& opts,
               const std::vector<std::string>& only, bool force, bool show_progress);

// Shared by the stages.

/// A number for a report table: `digits` decimals, "—" for NaN.
[[nodiscard]] std::string num(double v, int digits = 2);
/// Signed percentage change from `before` to `after` (negative = reduction), "—" if undefined.
[[nodiscard]] std::string percent_change(double before, double after, int digits = 1);

}  // namespace sift::cli::study
