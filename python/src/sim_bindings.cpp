// SPDX-License-Identifier: GPL-2.0-or-later
// sift._sift: the powertrain simulator through the CLI's own scenario code
// (pipeline/simulation.hpp), so a Python run and `sift simulate` give the same channels and
// the same manifest.
#include <pybind11/stl.h>

#include <string>
#include <utility>

#include "arrays.hpp"
#include "bindings.hpp"
#include "options.hpp"
#include "pipeline/simulation.hpp"

namespace sift::python {
namespace {

using cli::SimulationArgs;

// A table's columns as arrays by name, in the table's order, each taking over its column.
py::dict columns_of(io::Table&& t) {
  py::dict columns;
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    columns[py::str(t.names[c])] = vector_array(std::move(t.columns[c]));
  }
  return columns;
}

void set_powertrain(SimulationArgs& a, const std::string& key, const py::handle& v) {
  if (key == "config") a.powertrain.config = py::cast<std::string>(v);
  if (key == "variant") a.powertrain.variant = py::cast<std::string>(v);
  if (key == "absorber_node") a.absorber.node = py::cast<std::string>(v);
  if (key == "absorber_scheme") a.absorber.scheme = py::cast<std::string>(v);
  if (key == "absorber_order") a.absorber.order = py::cast<double>(v);
  if (key == "absorber_frequency") a.absorber.frequency = py::cast<double>(v);
}

template <class A>
Setters<A> powertrain_setters() {
  Setters<A> s;
  for (const char* key : {"config", "variant", "absorber_node", "absorber_scheme", "absorber_order",
                          "absorber_frequency"}) {
    s[key] = [k = std::string(key)](A& a, const py::handle& v) { set_powertrain(a, k, v); };
  }
  return s;
}

const Setters<SimulationArgs>& simulation_setters() {
  static const Setters<SimulationArgs> s = [] {
    Setters<SimulationArgs> m = powertrain_setters<SimulationArgs>();
    m["gear"] = field(&SimulationArgs::gear);
    m["from_gear"] = field(&SimulationArgs::from);
    m["to_gear"] = field(&SimulationArgs::to);
    m["gears"] = field(&SimulationArgs::gears);
    m["rpm"] = field(&SimulationArgs::rpm);
    m["duration"] = [](SimulationArgs& a, const py::handle& v) {
      a.duration = py::cast<double>(v);
    };
    m["shift_at"] = field(&SimulationArgs::shift_at);
    m["interval"] = [](SimulationArgs& a, const py::handle& v) {
      a.interval = py::cast<double>(v);
    };
    m["fs"] = field(&SimulationArgs::fs);
    m["excitation"] = field(&SimulationArgs::excitation);
    m["road"] = field(&SimulationArgs::road);
    m["rtol"] = [](SimulationArgs& a, const py::handle& v) { a.rtol = py::cast<double>(v); };
    m["atol"] = [](SimulationArgs& a, const py::handle& v) { a.atol = py::cast<double>(v); };
    m["integrator"] = field(&SimulationArgs::integrator);
    m["channels"] = field(&SimulationArgs::channels);
    return m;
  }();
  return s;
}

py::tuple simulate(const std::string& scenario, const py::dict& kwargs) {
  SimulationArgs a;
  a.scenario = scenario;
  apply(a, kwargs, simulation_setters(), "sift.sim");
  if (scenario != "sweep" && scenario != "shift" && scenario != "sequence" &&
      scenario != "steady") {
    throw std::invalid_argument("sift.sim: scenario '" + scenario +
                                "': use sweep, shift, sequence or steady");
  }
  const io::Provenance prov{.command_line = "sift.sim." + scenario, .parameters = {}};
  const cli::Globals quiet{.quiet = true, .command_line = {}};
  cli::Simulation s;
  {
    py::gil_scoped_release release;
    s = cli::simulate_trace(a, "", ".npy", prov, quiet);
  }
  return py::make_tuple(columns_of(std::move(s.table)), s.manifest.dump());
}

std::string modes(const std::string& gear, double rpm, const py::dict& kwargs) {
  SimulationArgs a;  // only its powertrain and absorber are read
  apply(a, kwargs, powertrain_setters<SimulationArgs>(), "sift.sim.modes");
  cli::ModesReport r;
  {
    py::gil_scoped_release release;
    r = cli::modes_report(a.powertrain, a.absorber, gear, rpm);
  }
  return r.json.dump();
}

const Setters<cli::FrfArgs>& frf_setters() {
  static const Setters<cli::FrfArgs> s = [] {
    Setters<cli::FrfArgs> m;
    const auto pt = powertrain_setters<SimulationArgs>();
    for (const auto& [key, set] : pt) {
      m[key] = [set = set](cli::FrfArgs& a, const py::handle& v) {
        SimulationArgs carrier;  // the powertrain setters write into a SimulationArgs
        carrier.powertrain = a.powertrain;
        carrier.absorber = a.absorber;
        set(carrier, v);
        a.powertrain = carrier.powertrain;
        a.absorber = carrier.absorber;
      };
    }
    m["gear"] = field(&cli::FrfArgs::gear);
    m["input"] = field(&cli::FrfArgs::input);
    m["output"] = field(&cli::FrfArgs::output_coordinate);
    m["quantity"] = field(&cli::FrfArgs::quantity);
    m["fmin"] = field(&cli::FrfArgs::fmin);
    m["fmax"] = field(&cli::FrfArgs::fmax);
    m["points"] = field(&cli::FrfArgs::points);
    m["log"] = field(&cli::FrfArgs::log);
    m["rpm"] = field(&cli::FrfArgs::rpm);
    return m;
  }();
  return s;
}

py::dict frf(const py::dict& kwargs) {
  cli::FrfArgs a;
  apply(a, kwargs, frf_setters(), "sift.sim.frf");
  cli::FrfTable t;
  {
    py::gil_scoped_release release;
    t = cli::frf_table(a);
  }
  return columns_of(std::move(t.table));
}

}  // namespace

void bind_sim(py::module_& m) {
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("options"));
  m.def("frf", &frf, py::arg("options"));
  m.def("modes", &modes, py::arg("gear"), py::arg("rpm"), py::arg("options"));
}

}  // namespace sift::python
