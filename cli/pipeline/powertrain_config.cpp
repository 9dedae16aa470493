// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/powertrain_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "pipeline/errors.hpp"
#include "pipeline/parse_name.hpp"
#include "sift/io/json.hpp"
#include "sift/io/quote.hpp"

namespace sift::cli {

namespace {

using nlohmann::json;
namespace dual_clutch = sim::dual_clutch;

/// Allowed range of a number.
enum class Range { positive, non_negative, finite, unit_interval, slope };

const char* type_name(const json& j) { return io::json_type_name(j); }

/// A plausible range of a physical parameter, several decades around the paper's Table 1
/// values, so that a typo (1e-300, 4e20) is an error here and not a garbage modes table.
struct Plausible {
  double lo, hi;
  const char* unit;
};
// Table 1: J 0.0075..100 kg m^2 (clutch hubs 0.005, absorber 0.08).
constexpr Plausible kInertia{1e-6, 1e5, "kg m^2"};
// Table 1: K 2e3..1e5 N m/rad.
constexpr Plausible kStiffness{1.0, 1e9, "N m/rad"};
// Table 1: C 20, 50 N m s/rad (absorber 1.23); 0 is allowed (no damping).
constexpr Plausible kDamping{0.0, 1e6, "N m s/rad"};
// Table 2: ratios 0.76..4.12.
constexpr Plausible kRatio{1e-2, 1e2, ""};

/// Walks one document, remembering the file name for the messages.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw InputError(fmt::format("{}: {}: {}", io::printable(file_), io::printable(path), problem));
  }

  /// Checks that j is an object whose keys are all in `allowed` ("_comment" always is).
  void object(const json& j, const std::string& path,
              std::initializer_list<const char*> allowed) const {
    if (!j.is_object()) fail(path, fmt::format("expected an object, got {}", type_name(j)));
    for (const auto& item : j.items()) {
      const std::string& key = item.key();
      if (key == "_comment") continue;
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(join(path, key.size() > 80 ? key.substr(0, 80) + "..." : key),
             fmt::format("unknown key (expected one of: {})", list));
      }
    }
  }

  [[nodiscard]] double number(const json& j, const std::string& path, Range r) const {
    if (!j.is_number()) fail(path, fmt::format("expected a number, got {}", type_name(j)));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");  // (the parser refuses 1e999 already)
    switch (r) {
      case Range::positive:
        if (!(v > 0.0)) fail(path, fmt::format("must be > 0, got {}", v));
        break;
      case Range::non_negative:
        if (!(v >= 0.0)) fail(path, fmt::format("must be >= 0, got {}", v));
        break;
      case Range::unit_interval:
        if (!(v >= 0.0 && v < 1.0)) fail(path, fmt::format("must be in [0, 1), got {}", v));
        break;
      case Range::slope:
        if (!(std::abs(v) < 0.5 * std::numbers::pi)) {
          fail(path, fmt::format("must be in (-pi/2, pi/2) rad, got {}", v));
        }
        break;
      case Range::finite:
        break;
    }
    return v;
  }

  /// obj[key] into `out` when present.
  void field(const json& obj, const std::string& path, const char* key, double& out,
             Range r) const {
    const auto it = obj.find(key);
    if (it != obj.end()) out = number(*it, join(path, key), r);
  }

  /// A physical parameter: a finite number within `range` (both ends included).
  [[nodiscard]] double physical(const json& j, const std::string& path,
                                const Plausible& range) const {
    const double v = number(j, path, Range::finite);
    if (!(v >= range.lo && v <= range.hi)) {
      throw InputError(
          fmt::format("{}: {} = {:g}{}{} is outside {}..{:.0e}{}", io::printable(file_),
                      io::printable(path), v, *range.unit ? " " : "", range.unit,
                      range.lo == 0.0 ? std::string("0") : fmt::format("{:.0e}", range.lo),
                      range.hi, *range.unit ? fmt::format(" {}", range.unit) : std::string()));
    }
    return v;
  }
  void field(const json& obj, const std::string& path, const char* key, double& out,
             const Plausible& range) const {
    const auto it = obj.find(key);
    if (it != obj.end()) out = physical(*it, join(path, key), range);
  }

  void field(const json& obj, const std::string& path, const char* key, int& out,
             int minimum) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return;
    const std::string p = join(path, key);
    if (!it->is_number_integer()) {
      fail(p, fmt::format("expected an integer, got {}",
                          it->is_number() ? "a fraction" : type_name(*it)));
    }
    constexpr long long kMax = 1000000;
    if (it->is_number_unsigned() && it->get<unsigned long long>() > kMax) {
      fail(p,
           fmt::format("must be in {}..{}, got {}", minimum, kMax, it->get<unsigned long long>()));
    }
    const auto v = it->get<long long>();
    if (v < minimum || v > kMax)
      fail(p, fmt::format("must be in {}..{}, got {}", minimum, kMax, v));
    out = static_cast<int>(v);
  }

  void field(const json& obj, const std::string& path, const char* key, std::string& out) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return;
    if (!it->is_string()) {
      fail(join(path, key), fmt::format("expected a string, got {}", type_name(*it)));
    }
    const auto& v = it->get_ref<const std::string&>();
    // Names reach messages and outputs: refuse control characters (a "\u001b" escape decodes
    // to a raw ESC) rather than carry them.
    if (io::printable(v) != v) {
      fail(join(path, key),
           fmt::format("{} holds control characters; use plain text", io::quoted(v)));
    }
    out = v;
  }

  [[nodiscard]] const json* array(const json& obj, const std::string& path, const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return nullptr;
    if (!it->is_array()) {
      fail(join(path, key), fmt::format("expected an array, got {}", type_name(*it)));
    }
    return &*it;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return fmt::format("{}[{}]", path, i);
  }

 private:
  std::string file_;
};

void read_engine(const Reader& rd, const json& j, sim::EngineTorque& e) {
  const std::string path = "engine";
  rd.object(j, path, {"mean_torque", "harmonics", "excitation"});
  rd.field(j, path, "mean_torque", e.mean, Range::finite);
  if (const json* hs = rd.array(j, path, "harmonics")) {
    e.harmonics.clear();
    for (std::size_t i = 0; i < hs->size(); ++i) {
      const std::string hp = Reader::index(path + ".harmonics", i);
      const json& h = (*hs)[i];
      rd.object(h, hp, {"order", "amplitude"});
      if (!h.contains("order") || !h.contains("amplitude")) {
        rd.fail(hp, "needs both 'order' and 'amplitude'");
      }
      sim::Harmonic harmonic;
      rd.field(h, hp, "order", harmonic.order, Range::positive);
      rd.field(h, hp, "amplitude", harmonic.amplitude, Range::non_negative);
      e.harmonics.push_back(harmonic);
    }
  }
  std::string phase;
  rd.field(j, path, "excitation", phase);
  if (!phase.empty()) {
    const auto v = parse_name(sim::parse_excitation_phase, phase);
    if (!v) {
      rd.fail(path + ".excitation",
              fmt::format("{} is not physical or paper_literal", io::quoted(phase)));
    }
    e.phase = *v;
  }
}

void read_absorber(const Reader& rd, const json& j, sim::Absorber& a) {
  const std::string path = "absorber";
  rd.object(j, path, {"name", "node", "inertia", "damping", "tuning"});
  rd.field(j, path, "name", a.name);
  if (a.name.empty()) rd.fail(path + ".name", "must not be empty");
  rd.field(j, path, "node", a.node);
  rd.field(j, path, "inertia", a.inertia, kInertia);
  rd.field(j, path, "damping", a.damping, kDamping);
  const auto it = j.find("tuning");
  if (it == j.end()) return;
  const std::string tp = path + ".tuning";
  auto& t = a.tuning;
  rd.object(*it, tp, {"scheme", "frequency", "order", "rpm_low", "rpm_high", "table"});
  std::string scheme;
  rd.field(*it, tp, "scheme", scheme);
  if (!scheme.empty()) {
    const auto v = parse_name(sim::parse_tuning_scheme, scheme);
    if (!v) {
      rd.fail(tp + ".scheme",
              fmt::format("{} is not fixed, follow, modified or table", io::quoted(scheme)));
    }
    t.scheme = *v;
  }
  rd.field(*it, tp, "frequency", t.frequency, Range::positive);
  rd.field(*it, tp, "order", t.order, Range::positive);
  rd.field(*it, tp, "rpm_low", t.rpm_low, Range::positive);
  rd.field(*it, tp, "rpm_high", t.rpm_high, Range::positive);
  if (const json* tab = rd.array(*it, tp, "table")) {
    t.table.clear();
    for (std::size_t i = 0; i < tab->size(); ++i) {
      const std::string rp = Reader::index(tp + ".table", i);
      const json& row = (*tab)[i];
      if (!row.is_array() || row.size() != 2) rd.fail(rp, "expected [rpm, Hz]");
      t.table.emplace_back(rd.number(row[0], rp + "[0]", Range::positive),
                           rd.number(row[1], rp + "[1]", Range::positive));
    }
  }
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    rd.fail(tp, io::printable(e.what()));
  }
}

dual_clutch::Parameters from_document(const json& doc, const std::string& name);

}  // namespace

sim::dual_clutch::Parameters load_powertrain(const std::string& config) {
  return config.empty() ? sim::dual_clutch::Parameters{} : read_powertrain_config(config);
}

std::string powertrain_source(const std::string& config) {
  return config.empty() ? std::string("built-in (Table 1-3)") : config;
}

dual_clutch::Parameters parse_powertrain_config(const std::string& text, const std::string& name) {
  return from_document(io::parse_json(text, name), name);
}

dual_clutch::Parameters read_powertrain_config(const std::string& path) {
  return from_document(io::read_json_file(path), path);
}

namespace {

dual_clutch::Parameters from_document(const json& doc, const std::string& name) {
  const Reader rd(name);
  dual_clutch::Parameters p;
  if (!doc.is_object()) rd.fail("(top level)", "expected an object");
  rd.object(doc, "",
            {"inertias", "stiffnesses", "dampings", "gears", "road_load", "engine", "clutch",
             "absorber"});
  if (const auto it = doc.find("inertias"); it != doc.end()) {
    rd.object(*it, "inertias", {"J1", "J2", "J3A", "J3B", "J4", "J5A", "J5B", "J5C", "J6"});
    const std::pair<const char*, double*> fields[] = {
        {"J1", &p.J1},   {"J2", &p.J2},   {"J3A", &p.J3A}, {"J3B", &p.J3B}, {"J4", &p.J4},
        {"J5A", &p.J5A}, {"J5B", &p.J5B}, {"J5C", &p.J5C}, {"J6", &p.J6}};
    for (const auto& [key, dst] : fields) rd.field(*it, "inertias", key, *dst, kInertia);
  }
  if (const auto it = doc.find("stiffnesses"); it != doc.end()) {
    rd.object(*it, "stiffnesses", {"K1", "K2", "K3", "K4", "K5"});
    const std::pair<const char*, double*> fields[] = {
        {"K1", &p.K1}, {"K2", &p.K2}, {"K3", &p.K3}, {"K4", &p.K4}, {"K5", &p.K5}};
    for (const auto& [key, dst] : fields) rd.field(*it, "stiffnesses", key, *dst, kStiffness);
  }
  if (const auto it = doc.find("dampings"); it != doc.end()) {
    rd.object(*it, "dampings", {"C1", "C2"});
    rd.field(*it, "dampings", "C1", p.C1, kDamping);
    rd.field(*it, "dampings", "C2", p.C2, kDamping);
  }
  if (const json* gears = rd.array(doc, "", "gears")) {
    if (gears->empty()) rd.fail("gears", "must list at least one gear");
    p.gears.clear();
    for (std::size_t g = 0; g < gears->size(); ++g) {
      const std::string gp = Reader::index("gears", g);
      const json& r = (*gears)[g];
      rd.object(r, gp, {"i1", "i2", "i3"});
      for (const char* key : {"i1", "i2", "i3"}) {
        if (!r.contains(key)) rd.fail(Reader::join(gp, key), "missing");
      }
      dual_clutch::GearRatios ratios;
      rd.field(r, gp, "i1", ratios.i1, kRatio);
      rd.field(r, gp, "i2", ratios.i2, kRatio);
      rd.field(r, gp, "i3", ratios.i3, kRatio);
      p.gears.push_back(ratios);
    }
  }
  if (const auto it = doc.find("road_load"); it != doc.end()) {
    const std::string path = "road_load";
    auto& r = p.road;
    rd.object(*it, path,
              {"rolling_coefficient", "vehicle_mass", "gravity", "slope", "drag_coefficient",
               "air_density", "frontal_area", "rolling_radius"});
    rd.field(*it, path, "rolling_coefficient", r.rolling_coefficient, Range::unit_interval);
    rd.field(*it, path, "vehicle_mass", r.vehicle_mass, Range::positive);
    rd.field(*it, path, "gravity", r.gravity, Range::positive);
    rd.field(*it, path, "slope", r.slope, Range::slope);
    rd.field(*it, path, "drag_coefficient", r.drag_coefficient, Range::non_negative);
    rd.field(*it, path, "air_density", r.air_density, Range::non_negative);
    rd.field(*it, path, "frontal_area", r.frontal_area, Range::non_negative);
    rd.field(*it, path, "rolling_radius", r.rolling_radius, Range::positive);
  }
  if (const auto it = doc.find("engine"); it != doc.end()) read_engine(rd, *it, p.engine);
  if (const auto it = doc.find("clutch"); it != doc.end()) {
    const std::string path = "clutch";
    auto& c = p.clutch;
    rd.object(*it, path,
              {"friction_coefficient", "area", "mean_radius", "surfaces", "hub_inertia",
               "pressure_full", "pressure_fill", "torque_phase", "inertia_phase", "apply_ramp"});
    rd.field(*it, path, "friction_coefficient", c.friction_coefficient, Range::positive);
    rd.field(*it, path, "area", c.area, Range::positive);
    rd.field(*it, path, "mean_radius", c.mean_radius, Range::positive);
    rd.field(*it, path, "surfaces", c.surfaces, 1);
    rd.field(*it, path, "hub_inertia", c.hub_inertia, kInertia);
    rd.field(*it, path, "pressure_full", c.pressure_full, Range::positive);
    rd.field(*it, path, "pressure_fill", c.pressure_fill, Range::non_negative);
    rd.field(*it, path, "torque_phase", c.torque_phase, Range::positive);
    rd.field(*it, path, "inertia_phase", c.inertia_phase, Range::positive);
    rd.field(*it, path, "apply_ramp", c.apply_ramp, Range::positive);
  }
  if (const auto it = doc.find("absorber"); it != doc.end()) read_absorber(rd, *it, p.absorber);
  try {
    p.validate();  // anything the field checks above cannot see
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", io::printable(name), io::printable(e.what())));
  }
  return p;
}

}  // namespace

json powertrain_to_json(const dual_clutch::Parameters& p) {
  json gears = json::array();
  for (const auto& g : p.gears) gears.push_back({{"i1", g.i1}, {"i2", g.i2}, {"i3", g.i3}});
  json harmonics = json::array();
  for (const auto& h : p.engine.harmonics) {
    harmonics.push_back({{"order", h.order}, {"amplitude", h.amplitude}});
  }
  const auto& r = p.road;
  const auto& c = p.clutch;
  const auto& t = p.absorber.tuning;
  const std::string scheme = sim::to_string(t.scheme);
  json table = json::array();
  for (const auto& [rpm, hz] : t.table) table.push_back({rpm, hz});
  return {{"inertias",
           {{"J1", p.J1},
            {"J2", p.J2},
            {"J3A", p.J3A},
            {"J3B", p.J3B},
            {"J4", p.J4},
            {"J5A", p.J5A},
            {"J5B", p.J5B},
            {"J5C", p.J5C},
            {"J6", p.J6}}},
          {"stiffnesses", {{"K1", p.K1}, {"K2", p.K2}, {"K3", p.K3}, {"K4", p.K4}, {"K5", p.K5}}},
          {"dampings", {{"C1", p.C1}, {"C2", p.C2}}},
          {"gears", gears},
          {"road_load",
           {{"rolling_coefficient", r.rolling_coefficient},
            {"vehicle_mass", r.vehicle_mass},
            {"gravity", r.gravity},
            {"slope", r.slope},
            {"drag_coefficient", r.drag_coefficient},
            {"air_density", r.air_density},
            {"frontal_area", r.frontal_area},
            {"rolling_radius", r.rolling_radius}}},
          {"engine",
           {{"mean_torque", p.engine.mean},
            {"harmonics", harmonics},
            {"excitation", sim::to_string(p.engine.phase)}}},
          {"clutch",
           {{"friction_coefficient", c.friction_coefficient},
            {"area", c.area},
            {"mean_radius", c.mean_radius},
            {"surfaces", c.surfaces},
            {"hub_inertia", c.hub_inertia},
            {"pressure_full", c.pressure_full},
            {"pressure_fill", c.pressure_fill},
            {"torque_phase", c.torque_phase},
            {"inertia_phase", c.inertia_phase},
            {"apply_ramp", c.apply_ramp}}},
          {"absorber",
           {{"name", p.absorber.name},
            {"node", p.absorber.node},
            {"inertia", p.absorber.inertia},
            {"damping", p.absorber.damping},
            {"tuning",
             {{"scheme", scheme},
              {"frequency", t.frequency},
              {"order", t.order},
              {"rpm_low", t.rpm_low},
              {"rpm_high", t.rpm_high},
              {"table", table}}}}}};
}

sim::InertiaVariant variant_of(const std::string& name) {
  if (const auto v = parse_name(sim::parse_inertia_variant, name)) return *v;
  throw InputError(fmt::format("--variant {}: use consistent or paper", io::quoted(name)));
}

std::vector<int> parse_gears(const std::string& text, const dual_clutch::Parameters& p,
                             const std::string& option) {
  const int count = static_cast<int>(p.gears.size());
  std::vector<int> out;
  if (text == "all") {
    for (int g = 1; g <= count; ++g) out.push_back(g);
    return out;
  }
  int g = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), g);
  if (ec != std::errc() || ptr != text.data() + text.size() || g < 1 || g > count) {
    throw InputError(
        fmt::format("{} '{}': give a gear from 1 to {} or 'all'", option, text, count));
  }
  out.push_back(g);
  return out;
}

void apply_absorber(const AbsorberArgs& args, dual_clutch::Parameters& p, double rpm_low,
                    double rpm_high) {
  auto& a = p.absorber;
  auto& t = a.tuning;
  if (args.scheme == "off") {
    a.node.clear();
    return;
  }
  if (!args.node.empty()) {
    // The node must be one of the model's: checked here, in the option's words.
    dual_clutch::Parameters bare = p;
    bare.absorber.node.clear();
    std::vector<std::string> names;
    for (const auto& n : dual_clutch::gear_network(bare, 1).nodes) names.push_back(n.name);
    if (std::find(names.begin(), names.end(), args.node) == names.end()) {
      throw InputError(fmt::format("--absorber {}: not a node of the powertrain; use one of {}",
                                   io::quoted(args.node), fmt::join(names, ", ")));
    }
    a.node = args.node;
  }
  if (a.node.empty() && (!args.scheme.empty() || args.order > 0.0 || args.frequency > 0.0)) {
    throw InputError(
        "--scheme/--order/--freq need --absorber NODE (or an absorber node in the "
        "configuration)");
  }
  if (!args.scheme.empty()) t.scheme = sim::parse_tuning_scheme(args.scheme);  // "off" is above
  if (args.order > 0.0) t.order = args.order;
  if (args.frequency > 0.0) t.frequency = args.frequency;
  if (!args.node.empty() && args.scheme.empty() && args.frequency > 0.0) {
    t.scheme = sim::TuningScheme::fixed;
  }
  if (rpm_low > 0.0 && rpm_high > rpm_low) {
    t.rpm_low = rpm_low;
    t.rpm_high = rpm_high;
  }
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("absorber: {}", e.what()));
  }
}

RpmRange parse_rpm(const std::string& text, const std::string& option) {
  const auto value = [&](std::string_view s) {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v) ||
        !(v > 0.0)) {
      throw InputError(
          fmt::format("{} '{}': '{}' is not a speed in rpm (> 0); write R or "
                      "FROM:TO, e.g. 1500:4500",
                      option, text, s));
    }
    if (v > kMaxRpm) {
      throw InputError(fmt::format("{} '{}': {} rpm is above the {:g} rpm a simulation may take",
                                   option, text, s, kMaxRpm));
    }
    return v;
  };
  const std::string_view sv(text);
  const auto colon = sv.find(':');
  RpmRange r;
  if (colon == std::string_view::npos) {
    r.from = r.to = value(sv);
  } else {
    r.from = value(sv.substr(0, colon));
    r.to = value(sv.substr(colon + 1));
    r.ramp = true;
  }
  return r;
}

sim::Coordinate parse_coordinate(const std::string& text) {
  const auto dash = text.find('-');
  sim::Coordinate c;
  c.a = text.substr(0, dash);
  if (dash != std::string::npos) c.b = text.substr(dash + 1);
  if (c.a.empty() || (dash != std::string::npos && c.b.empty())) {
    throw InputError(fmt::format("coordinate '{}': write NODE or NODE-NODE, e.g. J2-J1", text));
  }
  return c;
}

}  // namespace sift::cli
