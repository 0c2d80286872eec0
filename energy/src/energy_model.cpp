#include "pickopt/energy/energy_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pickopt/core/errors.hpp"
#include "pickopt/energy/joint_weights.hpp"

namespace pickopt::energy {
namespace {

constexpr double kJoulesPerWh = 3600;
constexpr double kDeg = 180.0 / M_PI;

void check_dwell(double dwell_s) {
  if (!(std::isfinite(dwell_s) && dwell_s >= 0))
    throw InputError({"", 0, "dwell_s"}, std::to_string(dwell_s), "dwell time out of range", ">= 0 s (finite)");
}

}  // namespace

void gauss_legendre(int n, double* nodes, double* weights) {
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;  // Bonnet's recursion (k + 1) P_{k+1} = (2k + 1) x P_k - k P_{k-1}
      for (int k = 1; k < n; ++k) {
        const double p2 = ((2 * k + 1) * x * p1 - k * p0) / (k + 1);
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    nodes[i] = x;
    weights[i] = 2 / ((1 - x * x) * dp * dp);
  }
}

void validate(const EnergyOptions& opt, const InputError::Where& where) {
  if (opt.quadrature_points < 1 || opt.quadrature_points > 8) {
    InputError::Where w = where;
    w.key = where.key.empty() ? "quadrature_points" : where.key + ".quadrature_points";
    throw InputError(w, std::to_string(opt.quadrature_points), "Gauss-Legendre point count out of range", "[1, 8]");
  }
}

DynamicsEnergyModel::DynamicsEnergyModel(const RobotModel& robot, const EnergyOptions& options)
    : robot_(robot), options_(options), dynamics_(robot, options.dynamics) {
  validate(options);
  const auto n = static_cast<Eigen::Index>(robot.dof());
  resistance_ohm_ = JointVector::Zero(n);
  output_torque_constant_nm_a_ = JointVector::Zero(n);
  inverse_kg_ = JointVector::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointSpec& js = robot.joints[static_cast<std::size_t>(i)];
    if (js.motor.torque_constant_nm_a > 0) inverse_kg_[i] = 1 / (js.motor.torque_constant_nm_a * js.gear_ratio);
    if (!options.copper_loss || js.motor.winding_resistance_ohm == 0) continue;
    if (!(js.motor.torque_constant_nm_a > 0))
      throw InputError({robot.source.empty() ? robot.name : robot.source, 0,
                        "joints[" + std::to_string(i) + "].motor.torque_constant_nm_a"},
                       "0", "joint '" + js.name + "' has a winding resistance but no torque constant: the copper loss needs both",
                       "> 0 Nm/A (motor side), or resistance_ohm 0 (no copper loss)");
    resistance_ohm_[i] = js.motor.winding_resistance_ohm;
    output_torque_constant_nm_a_[i] = js.motor.torque_constant_nm_a * js.gear_ratio;  // current = tau / (K gear_ratio)
  }
  idle_power_w_ = options.idle_power ? robot.idle_power_w : 0;
  gauss_legendre(options.quadrature_points, nodes_.data(), weights_.data());
}

MoveEnergy DynamicsEnergyModel::move(const JointVector& from, const JointVector& to, const MotionOptions& motion) const {
  const SegmentTrajectory trajectory(robot_, from, to, motion);
  MoveEnergy e;
  e.model = name();
  e.duration_s = trajectory.duration_s();
  const auto bounds = trajectory.phase_boundaries_s();
  const auto n = static_cast<Eigen::Index>(robot_.dof());
  const bool shared_bus = options_.regeneration == Regeneration::SharedBus;
  e.cubic_load = JointVector::Zero(n);
  JointState st;
  for (std::size_t k = 0; k + 1 < bounds.size(); ++k) {
    const double half = (bounds[k + 1] - bounds[k]) / 2, mid = (bounds[k + 1] + bounds[k]) / 2;
    for (int p = 0; p < options_.quadrature_points; ++p) {
      trajectory.sample(mid + half * nodes_[static_cast<std::size_t>(p)], st);
      const JointVector tau = dynamics_.torques(st.q, st.qd, st.qdd);
      double mech = 0, positive = 0, copper = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double pm = tau[i] * st.qd[i];
        mech += pm;
        positive += std::max(pm, 0.0);
        if (resistance_ohm_[i] > 0) {
          const double current = tau[i] / output_torque_constant_nm_a_[i];
          copper += resistance_ohm_[i] * current * current;
        }
      }
      // P = P0 + sum_i [tau_i qd_i + R_i (tau_i / (K_i g_i))^2], clipped at 0 on the bus or per joint.
      const double power = shared_bus ? std::max(idle_power_w_ + mech + copper, 0.0) : idle_power_w_ + positive + copper;
      const double w = half * weights_[static_cast<std::size_t>(p)];
      e.energy_j += w * power;
      e.mechanical_work_j += w * mech;
      e.positive_mechanical_work_j += w * positive;
      e.copper_loss_j += w * copper;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double t = std::abs(tau[i]), current = tau[i] * inverse_kg_[i];
        e.cubic_load[i] += w * std::abs(st.qd[i]) * t * t * t;
        e.current_sq_a2s += w * current * current;
      }
    }
  }
  e.idle_j = idle_power_w_ * e.duration_s;
  e.energy_wh = e.energy_j / kJoulesPerWh;
  return e;
}

MoveEnergy DynamicsEnergyModel::hold(const JointVector& q, double dwell_s) const {
  check_dwell(dwell_s);
  const JointVector tau = dynamics_.gravity_torques(q);
  double copper = 0, current_sq = 0;  // static: R (tau / (K g))^2 + P0, no mechanical power
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    if (resistance_ohm_[i] > 0) {
      const double current = tau[i] / output_torque_constant_nm_a_[i];
      copper += resistance_ohm_[i] * current * current;
    }
    current_sq += tau[i] * inverse_kg_[i] * tau[i] * inverse_kg_[i];
  }
  MoveEnergy e;
  e.model = name();
  e.duration_s = dwell_s;
  e.cubic_load = JointVector::Zero(tau.size());  // standing still turns no gear
  e.copper_loss_j = copper * dwell_s;
  e.current_sq_a2s = current_sq * dwell_s;
  e.idle_j = idle_power_w_ * dwell_s;
  e.energy_j = e.copper_loss_j + e.idle_j;
  e.energy_wh = e.energy_j / kJoulesPerWh;
  return e;
}

MaProxyEnergyModel::MaProxyEnergyModel(const RobotModel& robot) : robot_(robot), weights_(rated_power_weights(robot)) {}

MoveEnergy MaProxyEnergyModel::move(const JointVector& from, const JointVector& to, const MotionOptions& motion) const {
  MoveEnergy e;
  e.model = name();
  e.duration_s = segment_time(robot_, from, to, motion).time_s;
  for (Eigen::Index i = 0; i < from.size(); ++i) e.weighted_rotation_deg += weights_[i] * std::abs(to[i] - from[i]) * kDeg;  // Ma et al. 2023, Table 3 weights
  return e;
}

MoveEnergy MaProxyEnergyModel::hold(const JointVector&, double dwell_s) const {
  check_dwell(dwell_s);
  MoveEnergy e;
  e.model = name();
  e.duration_s = dwell_s;
  return e;
}

std::vector<std::string> energy_model_names() { return {"dynamics", "ma-proxy"}; }

std::unique_ptr<EnergyModel> make_energy_model(const std::string& name, const RobotModel& robot, const EnergyOptions& options,
                                               const InputError::Where& where) {
  if (name == "dynamics") return std::make_unique<DynamicsEnergyModel>(robot, options);
  if (name == "ma-proxy") return std::make_unique<MaProxyEnergyModel>(robot);
  throw InputError(where, name, "unknown energy model", "dynamics, ma-proxy");
}

}  // namespace pickopt::energy
