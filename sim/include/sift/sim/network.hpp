// SPDX-License-Identifier: GPL-2.0-or-later
// A general torsional network: inertias joined by shafts (stiffness, damping, a gear ratio at
// either end), rigid gear meshes (kinematic constraints that are eliminated), friction clutches
// and tuned absorbers. The linear part assembles into M, C, K over the independent
// coordinates (the degrees of freedom, DOFs). See docs/model.md.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sift::sim {

/// A rigid body on the network: one physical inertia.
struct Node {
  std::string name;      ///< unique, non-empty; DOFs and output columns are named after nodes
  double inertia = 0.0;  ///< kg·m², (0, inf)
};

/// An elastic shaft. Its twist is ratio_to·θ_to − ratio_from·θ_from (θ of the named nodes), so a
/// gear at either end is a ratio there; the shaft torque k·twist + c·d(twist)/dt pulls the two
/// ends together.
struct Shaft {
  std::string name;         ///< unique, non-empty (output columns `twist_<name>`)
  std::string from, to;     ///< node names
  double stiffness = 0.0;   ///< N·m/rad, [0, inf)
  double damping = 0.0;     ///< N·m·s/rad, [0, inf)
  double ratio_from = 1.0;  ///< (-inf, inf) \ {0}
  double ratio_to = 1.0;    ///< (-inf, inf) \ {0}
};

/// A rigid gear mesh: θ_node = ratio · θ_master. The node is eliminated; its inertia is
/// reflected onto the master as ratio²·J (kinematically consistent) or, for the `paper`
/// variant only and when `paper_linear` is set, as |ratio|·J (the printed Eq. 1, see docs).
struct Mesh {
  std::string node;           ///< the eliminated node
  std::string master;         ///< the node it follows (may itself be meshed: chains resolve)
  double ratio = 1.0;         ///< (-inf, inf) \ {0}
  bool paper_linear = false;  ///< reflect with |ratio| instead of ratio² in InertiaVariant::paper
};

/// How a meshed inertia is reflected: `consistent` = ratio² always; `paper` = as printed.
enum class InertiaVariant { consistent, paper };

/// "consistent", "paper"; parse_inertia_variant() is its inverse and throws std::invalid_argument
/// listing the names.
[[nodiscard]] std::string to_string(InertiaVariant v);
[[nodiscard]] InertiaVariant parse_inertia_variant(std::string_view name);

/// Piecewise linear function of time through (t, value) points, constant beyond the ends.
struct Schedule {
  std::vector<std::pair<double, double>> points;  ///< strictly increasing t; empty = 0
  [[nodiscard]] double at(double t) const noexcept;
  void validate(const char* what) const;
};

/// A friction clutch between two nodes. Slip speed ω_from − ω_to; while slipping it passes
/// T = μ·P(t)·A·r·n·sign(slip) from `from` to `to`; while stuck it passes whatever keeps the
/// slip at zero, as long as that stays within the capacity μ·P·A·r·n.
struct Clutch {
  std::string name;
  std::string from, to;
  double friction_coefficient = 0.3;  ///< μ, [0, inf)
  double area = 0.0;                  ///< friction area per surface, m², [0, inf)
  double mean_radius = 0.0;           ///< m, [0, inf)
  int surfaces = 2;                   ///< n, [1, inf)
  Schedule pressure;                  ///< Pa against s, each value [0, inf)
  bool initially_locked = false;      ///< start stuck if the capacity allows it
  [[nodiscard]] double capacity(double t) const noexcept;
};

/// How an absorber's natural frequency is chosen (k_A = (2π f)² J_A, Eq. 15 with f in Hz).
enum class TuningScheme {
  fixed,     ///< f = frequency
  follow,    ///< f = order · rpm / 60 (100 % following)
  modified,  ///< linear in rpm from 0.7·order·rpm_low/60 at rpm_low to 1.3·order·rpm_high/60
  table      ///< f(rpm) piecewise linear through `table` (rpm, Hz)
};

/// "fixed", "follow", "modified", "table"; parse_tuning_scheme() is its inverse and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(TuningScheme v);
[[nodiscard]] TuningScheme parse_tuning_scheme(std::string_view name);

struct AbsorberTuning {
  TuningScheme scheme = TuningScheme::fixed;
  double frequency = 100.0;  ///< Hz, (0, inf) (fixed)
  double order = 2.0;        ///< engine order followed, (0, inf) (follow, modified)
  double rpm_low = 1500.0;   ///< modified: lowest engine speed of the range, (0, rpm_high)
  double rpm_high = 4500.0;  ///< modified: highest engine speed
  std::vector<std::pair<double, double>> table{};  ///< (rpm, Hz), rpm increasing
  /// Natural frequency in Hz at an engine speed, and its slope d f / d rpm.
  [[nodiscard]] std::pair<double, double> frequency_at(double rpm) const noexcept;
  void validate() const;
};

/// A tuned vibration absorber: an extra inertia joined to `node` by k_A(t) and c_A.
struct Absorber {
  std::string name = "JA";  ///< becomes a DOF of this name
  std::string node;         ///< where it sits
  double inertia = 0.08;    ///< J_A, kg·m², (0, inf)
  double damping = 1.23;    ///< c_A, N·m·s/rad, [0, inf)
  AbsorberTuning tuning;
  /// k_A = (2π f)² J_A at an engine speed.
  [[nodiscard]] double stiffness_at(double rpm) const noexcept;
};

struct Network {
  std::vector<Node> nodes;
  std::vector<Shaft> shafts;
  std::vector<Mesh> meshes;
  std::vector<Clutch> clutches;
  std::vector<Absorber> absorbers;
  /// Throws std::invalid_argument naming the element and field ("shafts[2] (K3): stiffness").
  void validate() const;
};

/// A physical node expressed in the DOFs: θ_node = factor · q[dof].
struct NodeRef {
  std::size_t dof = 0;
  double factor = 1.0;
};

/// The linear part of a network over its DOFs (masters of meshes, then absorbers).
/// Clutches contribute nothing (a slipping clutch passes a torque independent of the motion).
struct LinearModel {
  std::vector<std::string> dofs;  ///< DOF names: unmeshed nodes in order, then absorbers
  Eigen::MatrixXd M, C, K;        ///< symmetric, dofs × dofs
  std::vector<NodeRef> nodes;     ///< one per Network::nodes entry, same order
  std::vector<std::size_t> absorber_dofs;
  [[nodiscard]] std::size_t size() const noexcept { return dofs.size(); }
  /// DOF reference of a node or absorber by name; throws std::invalid_argument if unknown.
  [[nodiscard]] NodeRef ref(const std::string& name) const;
  std::vector<std::string> node_names;  ///< Network::nodes names then absorber names
};

struct AssembleOptions {
  InertiaVariant variant = InertiaVariant::consistent;
  double rpm = 1500.0;  ///< engine speed at which absorber stiffnesses are evaluated
};

/// Eliminates the meshes and assembles M, C, K. Validates the network first.
[[nodiscard]] LinearModel assemble(const Network& net, const AssembleOptions& opts = {});

/// d M / d J_node: the change of the reduced mass matrix per unit of one physical inertia.
[[nodiscard]] Eigen::MatrixXd mass_derivative(const Network& net, const LinearModel& model,
                                              std::size_t node, InertiaVariant variant);

}  // namespace sift::sim
