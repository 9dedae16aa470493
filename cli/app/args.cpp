// SPDX-License-Identifier: GPL-2.0-or-later
// The one file (with main.cpp) that compiles CLI11.
#include "app/args.hpp"

#include <CLI/CLI.hpp>

namespace sift::cli {

Option* Option::check(const Check& c) {
  switch (c.kind) {
    case Check::Kind::positive:
      opt_->check(CLI::PositiveNumber);
      break;
    case Check::Kind::non_negative:
      opt_->check(CLI::NonNegativeNumber);
      break;
    case Check::Kind::integer_range:
      opt_->check(CLI::Range(static_cast<long long>(c.lo), static_cast<long long>(c.hi)));
      break;
    case Check::Kind::real_range:
      opt_->check(CLI::Range(c.lo, c.hi));
      break;
    case Check::Kind::member:
      opt_->check(CLI::IsMember(c.names));
      break;
  }
  return this;
}

Option* Option::required(bool value) {
  opt_->required(value);
  return this;
}

Option* Option::delimiter(char sep) {
  opt_->delimiter(sep);
  return this;
}

Option* Option::capture_default_str() {
  opt_->capture_default_str();
  return this;
}

Option* Option::excludes(const std::string& other) {
  opt_->excludes(other);
  return this;
}

Command* Command::add_subcommand(const std::string& name, const std::string& description) {
  return &subcommands_.emplace_back(app_->add_subcommand(name, description));
}

Option* Command::keep(CLI::Option* opt) { return &options_.emplace_back(opt); }

Option* Command::add_option(const std::string& name, std::string& target, const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, double& target, const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, int& target, const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, unsigned& target, const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, unsigned long& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<std::string>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<double>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<unsigned>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<unsigned long>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<long long>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<std::string>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<double>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<int>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<unsigned long>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}

Option* Command::add_flag(const std::string& name, bool& target, const std::string& help) {
  return keep(app_->add_flag(name, target, help));
}

void Command::require_subcommand(int n) { app_->require_subcommand(n); }

void Command::callback(std::function<void()> run) { app_->callback(std::move(run)); }

std::vector<std::pair<std::string, std::string>> Command::parameters() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const CLI::Option* opt : app_->get_options()) {
    std::string name = opt->get_single_name();
    if (name.empty() || name == "help") continue;
    std::string value;
    if (opt->count() > 0) {
      const auto& res = opt->results();
      for (std::size_t i = 0; i < res.size(); ++i) value += (i ? " " : "") + res[i];
      if (res.empty()) value = "true";
    } else {
      value = opt->get_default_str();
      if (value.empty()) value = opt->get_type_size() == 0 ? "false" : "(unset)";
    }
    out.emplace_back(std::move(name), std::move(value));
  }
  return out;
}

}  // namespace sift::cli
