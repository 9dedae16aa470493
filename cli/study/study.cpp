// SPDX-License-Identifier: GPL-2.0-or-later
// The study runner: the Context the stages write through, the Markdown report, and
// run_study, which builds everything in a temporary folder and renames it into place.
#include "study/study.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "pipeline/errors.hpp"
#include "sift/io/atomic_file.hpp"
#include "sift/io/progress.hpp"
#include "sift/io/writers.hpp"
#include "sift/plot/render.hpp"
#include "sift/version.hpp"

namespace sift::cli::study {

namespace fs = std::filesystem;

// ---- Report ----

void Report::heading(const std::string& text, int level) {
  if (!text_.empty()) text_ += '\n';
  text_ += std::string(static_cast<std::size_t>(std::max(1, level)), '#') + ' ' + text + "\n\n";
}

void Report::paragraph(const std::string& text) { text_ += text + "\n\n"; }

void Report::table(const std::vector<std::string>& header,
                   const std::vector<std::vector<std::string>>& rows) {
  const auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) s += ' ' + c + " |";
    return s + '\n';
  };
  text_ += line(header);
  text_ += line(std::vector<std::string>(header.size(), "---"));
  for (const auto& r : rows) {
    if (r.size() != header.size())
      throw std::logic_error(
          fmt::format("report table row has {} cells, header {}", r.size(), header.size()));
    text_ += line(r);
  }
  text_ += '\n';
}

void Report::figure(const std::string& file, const std::string& caption) {
  text_ += fmt::format("![{}]({})\n\n*{}*\n\n", caption, file, caption);
}

// ---- Context ----

Context::Context(fs::path dir, Options opts) : dir_(std::move(dir)), opts_(std::move(opts)) {}

std::string Context::path(const std::string& name) {
  const fs::path p = dir_ / name;
  io::AtomicFolder::create_folders(p.parent_path().string());
  files_.push_back(name);
  return p.string();
}

void Context::csv(const std::string& name, const io::Table& t,
                  const std::vector<std::pair<std::string, std::string>>& parameters) {
  io::Provenance prov{.command_line = opts_.command_line, .parameters = {{"stage", stage_}}};
  prov.parameters.insert(prov.parameters.end(), parameters.begin(), parameters.end());
  // The study's tables put the paper's numbers beside Sift's; NaN is a number the paper does
  // not give (or a case that does not arise), written as "nan".
  io::Table table = t;
  table.nan_is_missing = true;
  io::write_csv(path(name), table, prov);
}

void Context::png(const std::string& name, const plot::Figure& fig, int width, int height) {
  plot::render_png(fig, path(name), width, height);
}

void Context::json(const std::string& name, const nlohmann::json& j) {
  io::write_json(path(name), j);
}

void Context::begin_stage(const std::string& name, std::function<void(double)> progress) {
  stage_ = name;
  results_ = nlohmann::json::object();
  progress_ = std::move(progress);
}

nlohmann::json Context::take_results() { return std::exchange(results_, nlohmann::json::object()); }

// ---- shared formatting ----

std::string num(double v, int digits) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.{}f}", v, digits);
}

std::string percent_change(double before, double after, int digits) {
  if (!std::isfinite(before) || !std::isfinite(after) || before == 0.0) return "—";
  return fmt::format("{:+.{}f} %", 100.0 * (after - before) / before, digits);
}

// ---- the stages ----

const std::vector<Stage>& stages() {
  static const std::vector<Stage> all{
      {"modes", "Table 2, Fig. 2 and Fig. 3-8: modes and sensitivities", 1.0, &modes_stage},
      {"excitation", "Fig. 9 and Fig. 10: engine torque and clutch pressures", 1.0,
       &excitation_stage},
      {"shift", "Fig. 11 and Fig. 12: the shift sequence and the HHT of the 2 -> 3 shift", 20.0,
       &shift_stage},
      {"sweep", "Fig. 13-14 and Table 4: engine sweeps and the per-gear bands", 60.0, &sweep_stage},
      {"campbell", "Fig. 15: Campbell diagram and resonance points", 2.0, &campbell_stage},
      {"absorber", "Fig. 16-23: the absorber study", 40.0, &absorber_stage},
  };
  return all;
}

namespace {

std::string iso_time_now() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

void run_study(const fs::path& outdir_in, const Options& opts, const std::vector<std::string>& only,
               bool force, bool show_progress) {
  // Which stages.
  std::vector<const Stage*> chosen;
  for (const auto& name : only) {
    bool found = false;
    for (const auto& s : stages()) found = found || name == s.name;
    if (!found) {
      std::string known;
      for (const auto& s : stages()) known += std::string(known.empty() ? "" : ", ") + s.name;
      throw InputError(fmt::format("--only: unknown stage '{}' (stages: {})", name, known));
    }
  }
  for (const auto& s : stages()) {
    bool wanted = only.empty();
    for (const auto& name : only) wanted = wanted || name == s.name;
    if (wanted) chosen.push_back(&s);
  }

  // Where: built under a hidden name and moved into place only when complete (and, inside
  // the program's transaction, only when the whole command has succeeded).
  io::AtomicFolder folder(outdir_in.string(), force);
  const fs::path work(folder.work_path());
  {
    Context ctx(work, opts);
    double total_weight = 0.0;
    for (const Stage* s : chosen) total_weight += s->weight;
    io::Progress bar("study", 1000, show_progress);
    double done_weight = 0.0;

    nlohmann::json summary = {
        {"command", opts.command_line},
        {"sift_version", SIFT_VERSION_STRING},
        {"started", iso_time_now()},
        {"quick", opts.quick},
        {"seed", opts.seed},
        {"config", opts.config_path.empty() ? "built-in (Table 1-3)" : opts.config_path},
        {"stages", nlohmann::json::object()}};
    Report intro;
    intro.heading("Sift study: the paper's results regenerated", 1);
    intro.paragraph(fmt::format(
        "Generated by `{}` (Sift {}){}. Each section puts the paper's numbers beside Sift's; "
        "docs/reproduction.md explains every difference.",
        opts.command_line, SIFT_VERSION_STRING,
        opts.quick ? ", **quick mode** (shortened runs)" : ""));

    for (const Stage* s : chosen) {
      const double w = s->weight;
      ctx.begin_stage(s->name, [&bar, done_weight, w, total_weight](double f) {
        const double frac = (done_weight + w * std::clamp(f, 0.0, 1.0)) / total_weight;
        bar.update(static_cast<std::size_t>(1000.0 * frac));
      });
      const auto t0 = std::chrono::steady_clock::now();
      ctx.report().heading(s->title);
      s->run(ctx);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      nlohmann::json r = ctx.take_results();
      r["wall_s"] = secs;
      summary["stages"][s->name] = std::move(r);
      done_weight += w;
      bar.update(static_cast<std::size_t>(1000.0 * done_weight / total_weight));
    }
    bar.finish();

    summary["files"] = ctx.files();
    io::write_json((work / "summary.json").string(), summary);
    io::AtomicFile report((work / "report.md").string());
    report.stream() << intro.markdown() << ctx.report().markdown();
    report.commit();

    folder.commit();
  }
}

}  // namespace sift::cli::study
