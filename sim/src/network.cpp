// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/sim/network.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "check.hpp"
#include "check_text.hpp"

namespace sift::sim {

using detail::fail;
using detail::fail_text;
using detail::format_value;
using detail::require;
using detail::require_text;

double Schedule::at(double t) const noexcept {
  if (points.empty()) return 0.0;
  if (t <= points.front().first) return points.front().second;
  if (t >= points.back().first) return points.back().second;
  const auto it = std::upper_bound(points.begin(), points.end(), t,
                                   [](double v, const auto& p) { return v < p.first; });
  const auto& [t1, v1] = *it;
  const auto& [t0, v0] = *(it - 1);
  return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

void Schedule::validate(const char* what) const {
  for (std::size_t i = 0; i < points.size(); ++i) {
    require_text(std::isfinite(points[i].first) && std::isfinite(points[i].second),
                 std::string(what) + "[" + format_value(i) + "] is not finite");
    if (i > 0) {
      require_text(points[i].first > points[i - 1].first,
                   std::string(what) + "[" + format_value(i) + "]: times must increase");
    }
  }
}

double Clutch::capacity(double t) const noexcept {
  return friction_coefficient * std::max(0.0, pressure.at(t)) * area * mean_radius *
         static_cast<double>(surfaces);
}

std::pair<double, double> AbsorberTuning::frequency_at(double rpm) const noexcept {
  switch (scheme) {
    case TuningScheme::fixed:
      return {frequency, 0.0};
    case TuningScheme::follow:
      return {order * rpm / 60.0, order / 60.0};
    case TuningScheme::modified: {
      const double f_lo = 0.7 * order * rpm_low / 60.0;
      const double f_hi = 1.3 * order * rpm_high / 60.0;
      const double slope = (f_hi - f_lo) / (rpm_high - rpm_low);
      return {f_lo + slope * (rpm - rpm_low), slope};
    }
    case TuningScheme::table: {
      if (table.empty()) return {0.0, 0.0};
      if (rpm <= table.front().first) return {table.front().second, 0.0};
      if (rpm >= table.back().first) return {table.back().second, 0.0};
      const auto it = std::upper_bound(table.begin(), table.end(), rpm,
                                       [](double v, const auto& p) { return v < p.first; });
      const auto& [r1, f1] = *it;
      const auto& [r0, f0] = *(it - 1);
      const double slope = (f1 - f0) / (r1 - r0);
      return {f0 + slope * (rpm - r0), slope};
    }
  }
  return {0.0, 0.0};
}

void AbsorberTuning::validate() const {
  constexpr const char* where = "sim::AbsorberTuning";
  switch (scheme) {
    case TuningScheme::fixed:
      require(frequency > 0.0 && std::isfinite(frequency), where, "tuning.frequency", frequency,
              "not in (0, inf)");
      break;
    case TuningScheme::follow:
      require(order > 0.0 && std::isfinite(order), where, "tuning.order", order, "not in (0, inf)");
      break;
    case TuningScheme::modified:
      require(order > 0.0 && std::isfinite(order), where, "tuning.order", order, "not in (0, inf)");
      require(rpm_low > 0.0 && rpm_high > rpm_low && std::isfinite(rpm_high), where,
              "tuning.rpm_low", rpm_low,
              "must satisfy 0 < rpm_low < rpm_high = " + format_value(rpm_high));
      break;
    case TuningScheme::table:
      require_text(!table.empty(), std::string(where) + ": tuning.table is empty");
      for (std::size_t i = 0; i < table.size(); ++i) {
        const std::string row = "tuning.table[" + format_value(i) + "]";
        require(table[i].second > 0.0 && std::isfinite(table[i].second), where, row + ".frequency",
                table[i].second, "must be > 0");
        if (i > 0) {
          require(table[i].first > table[i - 1].first, where, row + ".rpm", table[i].first,
                  "must increase");
        }
      }
      break;
  }
}

double Absorber::stiffness_at(double rpm) const noexcept {
  const double w = 2.0 * std::numbers::pi * tuning.frequency_at(rpm).first;
  return w * w * inertia;
}

namespace {

std::string label(const char* kind, std::size_t i, const std::string& name) {
  return std::string(kind) + "[" + format_value(i) + "]" + (name.empty() ? "" : " (" + name + ")");
}

void require_ratio(double r, const std::string& where, const char* field) {
  require(std::isfinite(r) && r != 0.0, where, field, r, "must be finite, non-zero");
}

}  // namespace

void Network::validate() const {
  require_text(!nodes.empty(), "sim::Network: nodes is empty");
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto where = "sim::Network: " + label("nodes", i, nodes[i].name);
    require_text(!nodes[i].name.empty(), where + ": name is empty");
    require_text(index.emplace(nodes[i].name, i).second, where + ": name is not unique");
    require(nodes[i].inertia > 0.0 && std::isfinite(nodes[i].inertia), where, "inertia",
            nodes[i].inertia, "not in (0, inf)");
  }
  const auto known = [&](const std::string& n, const std::string& where, const char* field) {
    require(index.count(n) == 1, where, field, "'" + n + "'", "is not a node");
  };
  for (std::size_t i = 0; i < shafts.size(); ++i) {
    const auto& s = shafts[i];
    const auto where = "sim::Network: " + label("shafts", i, s.name);
    require_text(!s.name.empty(), where + ": name is empty");
    known(s.from, where, "from");
    known(s.to, where, "to");
    require(s.stiffness >= 0.0 && std::isfinite(s.stiffness), where, "stiffness", s.stiffness,
            "not in [0, inf)");
    require(s.damping >= 0.0 && std::isfinite(s.damping), where, "damping", s.damping,
            "not in [0, inf)");
    require_ratio(s.ratio_from, where, "ratio_from");
    require_ratio(s.ratio_to, where, "ratio_to");
  }
  std::map<std::string, std::string> master_of;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const auto& m = meshes[i];
    const auto where = "sim::Network: " + label("meshes", i, m.node);
    known(m.node, where, "node");
    known(m.master, where, "master");
    require_text(m.node != m.master, where + ": node is its own master");
    require_text(master_of.emplace(m.node, m.master).second, where + ": node is meshed twice");
    require_ratio(m.ratio, where, "ratio");
  }
  for (const auto& [node, master] : master_of) {
    std::string cur = master;
    for (std::size_t hops = 0; master_of.count(cur) != 0; ++hops) {
      require_text(hops <= meshes.size(),
                   "sim::Network: meshes form a cycle through '" + node + "'");
      cur = master_of.at(cur);
    }
  }
  for (std::size_t i = 0; i < clutches.size(); ++i) {
    const auto& c = clutches[i];
    const auto where = "sim::Network: " + label("clutches", i, c.name);
    require_text(!c.name.empty(), where + ": name is empty");
    known(c.from, where, "from");
    known(c.to, where, "to");
    require(c.friction_coefficient >= 0.0 && std::isfinite(c.friction_coefficient), where,
            "friction_coefficient", c.friction_coefficient, "must be in [0, inf)");
    require(c.area >= 0.0 && std::isfinite(c.area), where, "area", c.area, "must be in [0, inf)");
    require(c.mean_radius >= 0.0 && std::isfinite(c.mean_radius), where, "mean_radius",
            c.mean_radius, "must be in [0, inf)");
    require(c.surfaces >= 1, where, "surfaces", c.surfaces, "not in [1, inf)");
    c.pressure.validate((where + ": pressure").c_str());
    for (const auto& [t, p] : c.pressure.points) {
      require(p >= 0.0, where, "pressure", p, "at t = " + format_value(t) + " is negative");
    }
  }
  for (std::size_t i = 0; i < absorbers.size(); ++i) {
    const auto& a = absorbers[i];
    const auto where = "sim::Network: " + label("absorbers", i, a.name);
    require_text(!a.name.empty(), where + ": name is empty");
    require_text(index.emplace(a.name, nodes.size() + i).second,
                 where + ": name clashes with a node or absorber");
    known(a.node, where, "node");
    require(a.inertia > 0.0 && std::isfinite(a.inertia), where, "inertia", a.inertia,
            "not in (0, inf)");
    require(a.damping >= 0.0 && std::isfinite(a.damping), where, "damping", a.damping,
            "not in [0, inf)");
    try {
      a.tuning.validate();
    } catch (const std::invalid_argument& e) {
      fail_text(where + ": " + e.what());
    }
  }
}

NodeRef LinearModel::ref(const std::string& name) const {
  for (std::size_t i = 0; i < node_names.size(); ++i) {
    if (node_names[i] == name) {
      return i < nodes.size() ? nodes[i] : NodeRef{absorber_dofs[i - nodes.size()], 1.0};
    }
  }
  fail("sim::LinearModel", "name", "'" + name + "'", "is not a node or absorber");
}

namespace {

/// Node index -> (DOF, factor) after eliminating the meshes; also which node is meshed.
struct Reduction {
  std::vector<NodeRef> refs;
  std::vector<std::string> dofs;
  std::vector<const Mesh*> own_mesh;
};

Reduction reduce(const Network& net) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < net.nodes.size(); ++i) index[net.nodes[i].name] = i;
  Reduction r;
  r.own_mesh.assign(net.nodes.size(), nullptr);
  for (const auto& m : net.meshes) r.own_mesh[index.at(m.node)] = &m;
  std::vector<std::size_t> dof_of(net.nodes.size(), 0);
  for (std::size_t i = 0; i < net.nodes.size(); ++i) {
    if (r.own_mesh[i] == nullptr) {
      dof_of[i] = r.dofs.size();
      r.dofs.push_back(net.nodes[i].name);
    }
  }
  r.refs.resize(net.nodes.size());
  for (std::size_t i = 0; i < net.nodes.size(); ++i) {
    double factor = 1.0;
    std::size_t cur = i;
    while (r.own_mesh[cur] != nullptr) {
      factor *= r.own_mesh[cur]->ratio;
      cur = index.at(r.own_mesh[cur]->master);
    }
    r.refs[i] = {dof_of[cur], factor};
  }
  return r;
}

double reflected(double inertia, const NodeRef& ref, const Mesh* own, InertiaVariant v) {
  if (v == InertiaVariant::paper && own != nullptr && own->paper_linear) {
    return inertia * std::abs(ref.factor);
  }
  return inertia * ref.factor * ref.factor;
}

}  // namespace

LinearModel assemble(const Network& net, const AssembleOptions& opts) {
  net.validate();
  const Reduction red = reduce(net);
  LinearModel m;
  m.dofs = red.dofs;
  m.nodes = red.refs;
  for (const auto& n : net.nodes) m.node_names.push_back(n.name);
  for (const auto& a : net.absorbers) {
    m.absorber_dofs.push_back(m.dofs.size());
    m.dofs.push_back(a.name);
    m.node_names.push_back(a.name);
  }
  const auto n = static_cast<Eigen::Index>(m.dofs.size());
  m.M = Eigen::MatrixXd::Zero(n, n);
  m.C = Eigen::MatrixXd::Zero(n, n);
  m.K = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < net.nodes.size(); ++i) {
    const auto d = static_cast<Eigen::Index>(red.refs[i].dof);
    m.M(d, d) += reflected(net.nodes[i].inertia, red.refs[i], red.own_mesh[i], opts.variant);
  }
  const auto node_ref = [&](const std::string& name) { return m.ref(name); };
  Eigen::VectorXd v(n);
  for (const auto& s : net.shafts) {
    v.setZero();
    const NodeRef a = node_ref(s.from);
    const NodeRef b = node_ref(s.to);
    v(static_cast<Eigen::Index>(b.dof)) += s.ratio_to * b.factor;
    v(static_cast<Eigen::Index>(a.dof)) -= s.ratio_from * a.factor;
    m.K.noalias() += s.stiffness * v * v.transpose();
    m.C.noalias() += s.damping * v * v.transpose();
  }
  for (std::size_t j = 0; j < net.absorbers.size(); ++j) {
    const auto& a = net.absorbers[j];
    const auto d = static_cast<Eigen::Index>(m.absorber_dofs[j]);
    const NodeRef base = node_ref(a.node);
    v.setZero();
    v(d) += 1.0;
    v(static_cast<Eigen::Index>(base.dof)) -= base.factor;
    m.M(d, d) += a.inertia;
    m.K.noalias() += a.stiffness_at(opts.rpm) * v * v.transpose();
    m.C.noalias() += a.damping * v * v.transpose();
  }
  return m;
}

Eigen::MatrixXd mass_derivative(const Network& net, const LinearModel& model, std::size_t node,
                                InertiaVariant variant) {
  require(node < net.nodes.size(), "sim::mass_derivative", "node", node,
          "out of range [0, " + format_value(net.nodes.size()) + ")");
  const auto n = static_cast<Eigen::Index>(model.size());
  Eigen::MatrixXd dM = Eigen::MatrixXd::Zero(n, n);
  const Reduction red = reduce(net);
  const auto d = static_cast<Eigen::Index>(red.refs[node].dof);
  dM(d, d) = reflected(1.0, red.refs[node], red.own_mesh[node], variant);
  return dM;
}

}  // namespace sift::sim
