#pragma once
// Energy predictors against the dynamics model, move by move (issue 11, the `moves` task): a batch of joint moves
// A -> B (random configurations inside the joint limits, or the segments of a picking scene), each evaluated in both
// directions by the `dynamics` energy model (energy_model.hpp) and by one predictor: Ma et al. 2023's weighted
// rotation (section 4.2.1, f = sum_i w_i |dtheta_i|), the motion time alone, or the unweighted rotation. The batch's
// statistics are Pearson correlations: predictor vs energy, time vs energy, the predictor given the time (partial r),
// and E(A -> B) vs E(B -> A) over the same pairs (gravity makes the energy asymmetric; every predictor here is not).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "pickopt/core/picking.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot.hpp"
#include "pickopt/energy/energy_model.hpp"
#include "pickopt/energy/motion_time.hpp"

namespace pickopt::experiments {

/// Pearson's r of two samples of equal size: cov(x, y) / (sd(x) sd(y)) by two-pass sums. NaN when the sizes differ,
/// there are fewer than 2 values, or either sample is constant (relative spread below 1e-12).
double pearson_r(std::span<const double> x, std::span<const double> y);

/// Partial correlation of x and y given z: (r_xy - r_xz r_yz) / sqrt((1 - r_xz^2)(1 - r_yz^2)). NaN when any r is
/// NaN or |r_xz| or |r_yz| is 1 to within 1e-12 (z explains x or y entirely: nothing is left to correlate).
double partial_r(std::span<const double> x, std::span<const double> y, std::span<const double> z);

/// One rest-to-rest move and the motion options of its segment (the pick segment is slowed, Ma et al. 2023 eq. 3).
struct JointMove {
  std::string kind;  ///< random, or a picking segment: start, approach, deliver, between
  JointVector from, to;
  energy::MotionOptions motion;
};

/// Uniform configurations: every joint independently uniform within range_deg of the middle of its limits, clipped
/// to the limits (a range of at least half the span: the whole limits). Each move draws A, then B, joint by joint.
/// InputError at key range_deg unless it is in (0, 360].
std::vector<JointMove> random_moves(const RobotModel& robot, double range_deg, std::size_t count, const energy::MotionOptions& motion,
                                    Rng& rng);

enum class BranchChoice {
  Nearest,  ///< the target waypoint's IK branch with the least sum_i |dtheta_i| from the start (as a planner would)
  Random,   ///< any branch of the target, uniformly
};

struct PickingMoveOptions {
  BranchChoice branch = BranchChoice::Nearest;
  double speed_ratio_k = 10;  ///< Ma et al. 2023 eq. 3: the approach (pre-pick -> pick) at the velocity limits / k
};

/// Segments of picking cycles (core/picking.hpp, Ma et al. 2023 Fig. 5) in the proportions of a plan that picks every
/// reachable fruit once: kind start (initial -> a pre-pick) with weight 1; approach (pre-pick -> pick of a fruit),
/// deliver (pick -> that fruit's drop-off, when the scene has drop-offs) and between (a drop-off -> another fruit's
/// pre-pick, or without drop-offs a pick -> another fruit's pre-pick; needs 2 fruits without drop-offs) with weight n,
/// the number of cycles. The start's configuration is a uniformly drawn branch of its waypoint (the initial
/// configuration for start), the target's as `options.branch` says. Moves of zero duration are drawn again.
/// InfeasibleError when the cycles are empty or no move of positive duration can be drawn.
std::vector<JointMove> picking_moves(const PickScene& scene, const PickCycles& cycles, const PickingMoveOptions& options,
                                     std::size_t count, const energy::MotionOptions& motion, Rng& rng);

/// The predictors a batch can be scored with, in listing order: ma-proxy, time, rotation.
std::vector<std::string> move_predictor_names();
/// One line on what a predictor is, and the unit of its value.
std::string move_predictor_summary(const std::string& name);
std::string move_predictor_unit(const std::string& name);

/// One move scored both ways.
struct MoveRecord {
  std::string kind;
  double value = 0, value_reverse = 0;        ///< the predictor of A -> B and of B -> A
  double time_s = 0;                          ///< synchronised motion time (the same both ways)
  double energy_j = 0, energy_reverse_j = 0;  ///< dynamics energy of A -> B and of B -> A
  double work_j = 0, work_reverse_j = 0;      ///< net mechanical work (signed) of A -> B and of B -> A
};

/// A batch's moves and statistics. Correlations that are undefined (see pearson_r, partial_r) are NaN.
struct MoveStudy {
  std::vector<MoveRecord> moves;
  double r_energy = 0;              ///< r(predictor, energy), A -> B
  double r_time_energy = 0;         ///< r(motion time, energy)
  double r_value_time = 0;          ///< r(predictor, motion time)
  double partial_r_given_time = 0;  ///< partial r(predictor, energy | motion time)
  double r_per_second = 0;          ///< r(predictor / time, energy / time): the predictor's rate against mean power
  double r_reverse = 0;             ///< r(E(A -> B), E(B -> A)) over the same pairs
  double r_asymmetry_work = 0;      ///< r(E(A -> B) - E(B -> A), W(A -> B) - W(B -> A)): how much of the asymmetry is work against gravity
  double energy_mean_j = 0, energy_min_j = 0, energy_max_j = 0, time_mean_s = 0;
  double negative_work_share = 0;   ///< share of moves A -> B whose net mechanical work is negative (the arm is lowered)
};

/// Score `moves` with `predictor` against the dynamics energy with `reference` options. InputError at key method for
/// an unknown predictor (naming the allowed ones), and as DynamicsEnergyModel (a robot without inertials).
MoveStudy study_moves(const RobotModel& robot, const std::vector<JointMove>& moves, const std::string& predictor,
                      const energy::EnergyOptions& reference = {});

}  // namespace pickopt::experiments
