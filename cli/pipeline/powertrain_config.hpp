// SPDX-License-Identifier: GPL-2.0-or-later
// The powertrain configuration file (samples/dct_powertrain.json, installed as an example) read
// into sift::sim::dual_clutch::Parameters, and the command-line options shared by the sim commands
// (`modes`, `sensitivity`, `frf`, `simulate`, `campbell`, `bench sim`) that select or override
// parts of it.
//
// JSON layout (every key optional; a missing one keeps the Table 1-3 default; unknown keys are
// errors; "_comment" is allowed in any object). Physical parameters must lie in a plausible
// range, several decades around Table 1-2 (a typo like 1e-300 is refused, not solved):
//   inertias   {J1, J2, J3A, J3B, J4, J5A, J5B, J5C, J6}          kg·m², 1e-6..1e5
//   stiffnesses {K1, K2, K3, K4, K5}                               N·m/rad, 1..1e9
//   dampings   {C1, C2}                                            N·m·s/rad, 0..1e6
//   gears      [{i1, i2, i3}, ...]                                 0.01..100, replaces the list
// (clutch.hub_inertia and absorber.inertia as inertias, absorber.damping as dampings).
//   road_load  {rolling_coefficient, vehicle_mass, gravity, slope, drag_coefficient,
//               air_density, frontal_area, rolling_radius}        (sim::RoadLoad)
//   engine     {mean_torque, harmonics: [{order, amplitude}], excitation: physical|paper_literal}
//   clutch     {friction_coefficient, area, mean_radius, surfaces, hub_inertia, pressure_full,
//               pressure_fill, torque_phase, inertia_phase, apply_ramp}
//               (sim::dual_clutch::ClutchData)
//   absorber   {name, node, inertia, damping,
//               tuning: {scheme: fixed|follow|modified|table, frequency, order, rpm_low,
//                        rpm_high, table: [[rpm, Hz], ...]}}
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/network.hpp"

namespace sift::cli {

/// Reads and checks a configuration file. Throws io::Error "FILE: line L, column C: problem"
/// for malformed JSON (a number out of a double's range included) and InputError
/// "FILE: json.path: problem" for unknown keys, wrong types and values out of range; nothing
/// of nlohmann-json's own exception text, and every echoed byte printable (io::printable).
[[nodiscard]] sim::dual_clutch::Parameters read_powertrain_config(const std::string& path);
/// The same from text already in memory; `name` is used in the messages.
[[nodiscard]] sim::dual_clutch::Parameters parse_powertrain_config(const std::string& text,
                                                                   const std::string& name);
/// Parameters in the layout above (read_powertrain_config reads it back unchanged).
[[nodiscard]] nlohmann::json powertrain_to_json(const sim::dual_clutch::Parameters& p);

// --- command-line options shared by the sim commands ---

/// --config FILE and --variant consistent|paper.
struct PowertrainArgs {
  std::string config;  ///< empty: the built-in Table 1-3 parameters
  std::string variant = "consistent";
};
/// The parameters `config` names: the built-in Table 1-3 ones when empty, else the file's.
[[nodiscard]] sim::dual_clutch::Parameters load_powertrain(const std::string& config);
/// What the outputs record as the configuration: the file, or "built-in (Table 1-3)".
[[nodiscard]] std::string powertrain_source(const std::string& config);
[[nodiscard]] sim::InertiaVariant variant_of(const std::string& name);

/// "all" or a 1-based gear number of the configuration; throws InputError naming `option`.
[[nodiscard]] std::vector<int> parse_gears(const std::string& text,
                                           const sim::dual_clutch::Parameters& p,
                                           const std::string& option);

/// --absorber NODE, --scheme, --order, --freq: put the configuration's absorber on a node.
struct AbsorberArgs {
  std::string node;  ///< empty: none (unless the configuration sets one)
  std::string scheme;
  double order = 0.0;      ///< 0: keep the configuration's
  double frequency = 0.0;  ///< Hz; 0: keep the configuration's
};
/// Applies the options to p.absorber; `rpm_low`/`rpm_high` set the modified scheme's range
/// when > 0. Throws InputError for --scheme without --absorber and similar misuse.
void apply_absorber(const AbsorberArgs& args, sim::dual_clutch::Parameters& p, double rpm_low = 0.0,
                    double rpm_high = 0.0);

/// The highest engine speed an option may give, rpm (order 4 at 1e5 rpm is 6.7 kHz).
inline constexpr double kMaxRpm = 1e5;

/// An engine speed option: "R" (constant, ramp false) or "FROM:TO" in rpm, each in (0, kMaxRpm].
struct RpmRange {
  double from = 0.0, to = 0.0;
  bool ramp = false;
};
/// Throws InputError naming `option` when malformed.
[[nodiscard]] RpmRange parse_rpm(const std::string& text, const std::string& option);

/// "A-B" -> θ_A − θ_B, "A" -> θ_A (node or absorber names; split at the first '-').
[[nodiscard]] sim::Coordinate parse_coordinate(const std::string& text);

}  // namespace sift::cli
