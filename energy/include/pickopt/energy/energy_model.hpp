#pragma once
// Energy of one joint move and of a dwell (issue 11), behind one interface with two models picked by name:
//   dynamics  electrical energy from rigid-body dynamics along the synchronised trajectory (SegmentTrajectory):
//             P(t) = P0 + sum_i [tau_i qd_i + R_i (tau_i / (K_i gear_ratio_i))^2], K motor side, tau output side,
//             E = integral of max(P, 0) dt by Gauss-Legendre quadrature on every smooth phase of the profile;
//   ma-proxy  Ma et al. 2023's rated-power weighted rotation sum_i w_i |dtheta_i| (deg), the quantity their Tables
//             4-6 print; no energy (the energy fields stay 0).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot.hpp"
#include "pickopt/energy/dynamics.hpp"
#include "pickopt/energy/motion_time.hpp"

namespace pickopt::energy {

/// What happens to the power a joint gives back while braking.
enum class Regeneration {
  SharedBus,  ///< the joints share a DC bus: clip the summed electrical power at 0 (braking joints feed the others)
  PerJoint,   ///< no exchange: clip each joint's mechanical power tau_i qd_i at 0 before summing
};

struct EnergyOptions {
  Regeneration regeneration = Regeneration::SharedBus;
  int quadrature_points = 6;  ///< Gauss-Legendre points per smooth phase, 1..8
  bool copper_loss = true;    ///< R (tau / (K gear_ratio))^2 (needs K > 0 wherever R > 0)
  bool idle_power = true;     ///< RobotModel::idle_power_w (P0)
  DynamicsOptions dynamics;   ///< gravity, payload, rotor inertia, friction
};
/// InputError at `where` (key quadrature_points) when quadrature_points is outside 1..8.
void validate(const EnergyOptions& opt, const InputError::Where& where = {"option", 0, ""});

/// Energy of one move or dwell and its parts. The parts are integrated without clipping, so with regeneration
/// clipping at work energy_j can be less than positive-power parts summed and more than the net parts summed.
struct MoveEnergy {
  std::string model;                      ///< "dynamics" or "ma-proxy"
  double energy_j = 0;                    ///< integral of the clipped electrical power
  double energy_wh = 0;                   ///< energy_j / 3600
  double duration_s = 0;
  double mechanical_work_j = 0;           ///< integral of sum tau_i qd_i (net, signed)
  double positive_mechanical_work_j = 0;  ///< integral of sum max(tau_i qd_i, 0)
  double copper_loss_j = 0;               ///< integral of sum R_i (tau_i / (K_i gear_ratio_i))^2
  double current_sq_a2s = 0;              ///< integral of sum (tau_i / (K_i gear_ratio_i))^2 over the joints with K_i > 0
                                          ///< (whatever R): the copper term's quantity of `pickopt energy fit`
  double idle_j = 0;                      ///< P0 duration_s
  double weighted_rotation_deg = 0;       ///< ma-proxy: sum w_i |dtheta_i| (Ma et al. 2023, Tables 4-6); 0 for dynamics
  /// dynamics: per joint integral |qd_i| |tau_i|^3 dt (rad Nm^3), the load term of the gear rating rule
  /// (wear.hpp, GearDamageModel), integrated with the energy from the same torques; empty for ma-proxy
  JointVector cubic_load;
};

class EnergyModel {
 public:
  virtual ~EnergyModel() = default;
  virtual const char* name() const = 0;
  /// A rest-to-rest synchronised move from -> to (throws as segment_time).
  virtual MoveEnergy move(const JointVector& from, const JointVector& to, const MotionOptions& motion) const = 0;
  /// Standing still at q for dwell_s seconds (InputError for a negative or non-finite dwell).
  virtual MoveEnergy hold(const JointVector& q, double dwell_s) const = 0;
};

/// The `dynamics` model. Builds its Dynamics once; move() allocates nothing per call beyond segment_time's
/// messages. InputError naming robot.source and joints[i].motor.torque_constant_nm_a when copper_loss is on and a
/// joint has R > 0 but K = 0, and as Dynamics(robot) (missing inertials, bad gear ratios). Not thread-safe.
class DynamicsEnergyModel final : public EnergyModel {
 public:
  DynamicsEnergyModel(const RobotModel& robot, const EnergyOptions& options = {});
  const char* name() const override { return "dynamics"; }
  MoveEnergy move(const JointVector& from, const JointVector& to, const MotionOptions& motion) const override;
  MoveEnergy hold(const JointVector& q, double dwell_s) const override;
  const Dynamics& dynamics() const { return dynamics_; }

 private:
  RobotModel robot_;
  EnergyOptions options_;
  Dynamics dynamics_;
  JointVector resistance_ohm_, output_torque_constant_nm_a_;  // R_i and K_i gear_ratio_i (0 = no copper loss)
  JointVector inverse_kg_;                                    // 1 / (K_i gear_ratio_i), 0 where K_i is unknown
  double idle_power_w_ = 0;
  std::array<double, 8> nodes_{}, weights_{};                 // Gauss-Legendre on [-1, 1]
};

/// The `ma-proxy` model: weights from rated_power_weights(robot) (Ma et al. 2023 Table 3), duration from
/// segment_time; the energy fields are 0.
class MaProxyEnergyModel final : public EnergyModel {
 public:
  explicit MaProxyEnergyModel(const RobotModel& robot);
  const char* name() const override { return "ma-proxy"; }
  MoveEnergy move(const JointVector& from, const JointVector& to, const MotionOptions& motion) const override;
  MoveEnergy hold(const JointVector& q, double dwell_s) const override;

 private:
  RobotModel robot_;
  Eigen::VectorXd weights_;
};

/// The registered names, in listing order: dynamics, ma-proxy.
std::vector<std::string> energy_model_names();
/// The model named `name`; InputError at `where` naming the bad value and the allowed names.
std::unique_ptr<EnergyModel> make_energy_model(const std::string& name, const RobotModel& robot,
                                               const EnergyOptions& options = {},
                                               const InputError::Where& where = {"option", 0, "energy_model"});

/// Gauss-Legendre nodes and weights on [-1, 1] for n = 1..8 points (Newton on P_n, to machine precision).
void gauss_legendre(int n, double* nodes, double* weights);

}  // namespace pickopt::energy
