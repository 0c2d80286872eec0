// Joint-space picking plans (joint_plan.hpp): the state graph of the cycles, branch DP, Ma's multiple-weighting
// greedy, the exact subset DP and the sequencing-solver adapter.
#include "pickopt/solvers/joint_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"

namespace pickopt::solvers {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double checked(double c, const char* what) {
  if (!std::isfinite(c) || c < 0)
    throw InputError({"segment cost", 0, what}, format_number(c), "a segment cost must be finite and >= 0", "a cost >= 0");
  return c;
}
}  // namespace

SegmentCost weighted_joint_cost(const Eigen::VectorXd& weights) {
  return [weights](const JointVector& a, const JointVector& b, Segment) {
    return weighted_joint_distance(a, b, weights);  // Ma et al. 2023 4.2.1: sum_i w_i |theta_i - theta'_i|
  };
}

std::vector<std::size_t> JointPlan::order() const {
  std::vector<std::size_t> o;
  for (const auto& v : visits) o.push_back(v.cycle);
  return o;
}

JointPlanProblem::JointPlanProblem(const PickCycles& cycles, const JointVector& initial, SegmentCost cost)
    : JointPlanProblem(cycles, initial, [cost] { return cost; }, 1) {}

JointPlanProblem::JointPlanProblem(const PickCycles& cycles, const JointVector& initial, const SegmentCostFactory& make_cost, int threads)
    : pick_(cycles), cost_(make_cost()) {
  state_q_.push_back(initial);
  // exit states: every drop-off branch (shared by the cycles that drop there), else each cycle's pick branches
  std::vector<std::vector<std::size_t>> drop_states(pick_.drop_offs.size());
  for (std::size_t d = 0; d < pick_.drop_offs.size(); ++d)
    for (const auto& q : pick_.drop_offs[d].branches) {
      if (q.size() != initial.size())
        throw InputError({"joint plan", 0, "drop_off"}, std::to_string(q.size()), "branch size differs from the initial configuration's",
                         std::to_string(initial.size()));
      drop_states[d].push_back(state_q_.size());
      state_q_.push_back(q);
    }
  const bool continuous = pick_.drop_offs.empty();
  cycles_.resize(pick_.cycles.size());
  for (std::size_t j = 0; j < pick_.cycles.size(); ++j) {
    const PickCycle& c = pick_.cycles[j];
    if (continuous) {
      for (const auto& q : c.pick.branches) {
        cycles_[j].exits.push_back(state_q_.size());
        state_q_.push_back(q);
      }
    } else {
      if (c.drop_off >= drop_states.size())
        throw InputError({"joint plan", 0, "drop_off"}, std::to_string(c.drop_off), "no such drop-off", fmt::format("< {}", drop_states.size()));
      cycles_[j].exits = drop_states[c.drop_off];
    }
  }
  // the cycles are independent: each worker takes the next cycle with its own cost (a cost may keep scratch space),
  // so the tables are the same on any number of threads; the first failing cycle's error is rethrown
  const std::size_t workers = std::min<std::size_t>(threads > 0 ? static_cast<std::size_t>(threads) : 1, std::max<std::size_t>(cycles_.size(), 1));
  std::vector<std::exception_ptr> errors(cycles_.size());
  std::atomic<std::size_t> next{0};
  auto work = [&](const SegmentCost& cost) {
    for (std::size_t j = next++; j < cycles_.size(); j = next++) {
      try {
        build_cycle(j, cost);
      } catch (...) {
        errors[j] = std::current_exception();
      }
    }
  };
  if (workers <= 1) {
    work(cost_);
  } else {
    std::vector<SegmentCost> costs(workers);
    costs[0] = cost_;
    for (std::size_t w = 1; w < workers; ++w) costs[w] = make_cost();
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, std::cref(costs[w]));
    work(costs[0]);
    for (auto& t : pool) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

void JointPlanProblem::build_cycle(std::size_t j, const SegmentCost& cost) {
  const std::size_t S = state_q_.size();
  const bool continuous = pick_.drop_offs.empty();
  const PickCycle& c = pick_.cycles[j];
  Cycle& cy = cycles_[j];
  const std::size_t P = c.pre_pick.branches.size(), K = c.pick.branches.size(), E = cy.exits.size();
  cy.cost.assign(S * E, kInf);
  cy.pre.assign(S * E, -1);
  cy.pick.assign(S * E, -1);
  // pick segment and drop-off segment do not depend on the entering state: tail[p][e] = min_k pick + drop
  std::vector<double> tail(P * E, kInf);
  std::vector<int> tail_k(P * E, -1);
  for (std::size_t p = 0; p < P; ++p)
    for (std::size_t k = 0; k < K; ++k) {
      const double pick_seg = checked(cost(c.pre_pick.branches[p], c.pick.branches[k], Segment::Pick), "pick");
      for (std::size_t e = 0; e < E; ++e) {
        double v = pick_seg;
        if (continuous) {
          if (e != k) continue;  // the exit is the pick branch itself
        } else {
          v += checked(cost(c.pick.branches[k], state_q_[cy.exits[e]], Segment::DropOff), "drop_off");
        }
        if (v < tail[p * E + e]) tail[p * E + e] = v, tail_k[p * E + e] = static_cast<int>(k);
      }
    }
  for (std::size_t s = 0; s < S; ++s) {
    for (std::size_t p = 0; p < P; ++p) {
      const double a = checked(cost(state_q_[s], c.pre_pick.branches[p], Segment::Approach), "approach");
      for (std::size_t e = 0; e < E; ++e) {
        const double v = a + tail[p * E + e];
        if (v < cy.cost[s * E + e]) {
          cy.cost[s * E + e] = v;
          cy.pre[s * E + e] = static_cast<int>(p);
          cy.pick[s * E + e] = tail_k[p * E + e];
        }
      }
    }
  }
}

std::pair<int, int> JointPlanProblem::cycle_branches(std::size_t j, std::size_t from, std::size_t exit_index) const {
  const auto i = from * cycles_[j].exits.size() + exit_index;
  return {cycles_[j].pre[i], cycles_[j].pick[i]};
}

std::size_t JointPlanProblem::combinations(std::size_t j) const {
  const PickCycle& c = pick_.cycles[j];
  const std::size_t exits = pick_.drop_offs.empty() ? 1 : cycles_[j].exits.size();
  return c.pre_pick.branches.size() * c.pick.branches.size() * exits;
}

namespace {
PlanVisit make_visit(const JointPlanProblem& p, std::size_t j, std::size_t from, std::size_t e) {
  PlanVisit v;
  v.cycle = j;
  const auto [pre, pick] = p.cycle_branches(j, from, e);
  v.pre_branch = pre;
  v.pick_branch = pick;
  v.exit_state = p.exit_states(j)[e];
  v.cost = p.cycle_cost(j, from, e);
  return v;
}
}  // namespace

JointPlan branch_dp(const JointPlanProblem& p, const std::vector<std::size_t>& order) {
  std::vector<char> seen(p.size(), 0);
  for (auto j : order) {
    if (j >= p.size() || seen[j]) throw InputError({"joint plan", 0, "order"}, std::to_string(j), "not a permutation of the cycles", "each cycle once");
    seen[j] = 1;
  }
  JointPlan plan;
  if (order.empty()) {
    plan.cost = 0;
    return plan;
  }
  // layer k: value of each exit state of order[k]; parent = exit index of the layer before
  std::vector<std::vector<double>> value(order.size());
  std::vector<std::vector<int>> parent(order.size());
  std::vector<std::size_t> prev_states{0};
  std::vector<double> prev_value{0.0};
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t j = order[k];
    const std::size_t E = p.exit_states(j).size();
    value[k].assign(E, kInf);
    parent[k].assign(E, -1);
    for (std::size_t i = 0; i < prev_states.size(); ++i)
      for (std::size_t e = 0; e < E; ++e) {
        const double v = prev_value[i] + p.cycle_cost(j, prev_states[i], e);
        ++plan.evaluations;
        if (v < value[k][e]) value[k][e] = v, parent[k][e] = static_cast<int>(i);
      }
    prev_states = p.exit_states(j);
    prev_value = value[k];
  }
  const auto best = std::min_element(value.back().begin(), value.back().end());
  plan.cost = *best;
  std::vector<std::size_t> exit_of(order.size());
  exit_of.back() = static_cast<std::size_t>(best - value.back().begin());
  for (std::size_t k = order.size() - 1; k > 0; --k) exit_of[k - 1] = static_cast<std::size_t>(parent[k][exit_of[k]]);
  std::size_t from = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    plan.visits.push_back(make_visit(p, order[k], from, exit_of[k]));
    from = p.exit_states(order[k])[exit_of[k]];
  }
  return plan;
}

JointPlan multi_weight(const JointPlanProblem& p) {
  JointPlan plan;
  plan.cost = 0;
  std::vector<char> done(p.size(), 0);
  std::size_t state = 0;  // Ma 4.2.1: the initial configuration
  for (std::size_t round = 1; round <= p.size(); ++round) {
    double best = kInf;
    std::size_t best_j = 0, best_e = 0;
    for (std::size_t j = 0; j < p.size(); ++j) {  // Ma 4.2.2: every remaining fruit over all branch combinations
      if (done[j]) continue;
      for (std::size_t e = 0; e < p.exit_states(j).size(); ++e) {
        ++plan.evaluations;
        if (p.cycle_cost(j, state, e) < best) best = p.cycle_cost(j, state, e), best_j = j, best_e = e;
      }
    }
    plan.visits.push_back(make_visit(p, best_j, state, best_e));
    plan.rounds.push_back({round, best_j, best, p.combinations(best_j)});
    plan.cost += best;
    done[best_j] = 1;
    state = p.exit_states(best_j)[best_e];  // the drop-off branch becomes the next round's initial angles
  }
  return plan;
}

JointPlan exact_plan(const JointPlanProblem& p, const Budget& budget, const ExactPlanOptions& options) {
  const std::size_t n = p.size();
  if (n > options.max_n || n > 30)
    throw InputError({"option", 0, "max_n"}, std::to_string(n),
                     fmt::format("the exact plan needs 2^n x states values: n = {} is above max_n = {}", n, options.max_n),
                     "fewer fruits, a larger max_n (<= 30), or a heuristic (multi-weight, sa, ...)");
  JointPlan plan;
  if (n == 0) {
    plan.cost = 0;
    plan.proven_optimal = true;
    plan.lower_bound = 0;
    return plan;
  }
  const std::size_t S = p.states();
  const std::size_t subsets = std::size_t{1} << n;
  const double gib = static_cast<double>(subsets) * static_cast<double>(S) * (sizeof(double) + 2 * sizeof(std::uint16_t)) / (1 << 30);
  if (gib > options.max_memory_gib || S > 65535)
    throw InputError({"option", 0, "max_memory_gib"}, fmt::format("{:.3g} GiB", gib),
                     fmt::format("the exact plan's table for n = {} and {} states exceeds max_memory_gib = {}", n, S, options.max_memory_gib),
                     "fewer fruits, a larger max_memory_gib, or a heuristic");
  std::vector<double> v(subsets * S, kInf);
  std::vector<std::uint16_t> par_j(subsets * S, 0), par_s(subsets * S, 0);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t e = 0; e < p.exit_states(j).size(); ++e) {
      const std::size_t t = p.exit_states(j)[e], idx = (std::size_t{1} << j) * S + t;
      const double c = p.cycle_cost(j, 0, e);
      if (c < v[idx]) v[idx] = c, par_j[idx] = static_cast<std::uint16_t>(j), par_s[idx] = 0;
    }
  const auto t0 = std::chrono::steady_clock::now();
  bool stopped = false;
  for (std::size_t mask = 1; mask < subsets && !stopped; ++mask) {
    if ((mask & 1023) == 0) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      stopped = (budget.max_time_s > 0 && el > budget.max_time_s) || (budget.cancel && budget.cancel->load()) ||
                (budget.max_evaluations > 0 && plan.evaluations > budget.max_evaluations);
    }
    for (std::size_t s = 1; s < S; ++s) {
      const double base = v[mask * S + s];
      if (!std::isfinite(base)) continue;
      for (std::size_t j = 0; j < n; ++j) {
        if (mask & (std::size_t{1} << j)) continue;
        const std::size_t next = mask | (std::size_t{1} << j);
        const auto& exits = p.exit_states(j);
        for (std::size_t e = 0; e < exits.size(); ++e) {
          ++plan.evaluations;
          const double c = base + p.cycle_cost(j, s, e);
          const std::size_t idx = next * S + exits[e];
          if (c < v[idx]) v[idx] = c, par_j[idx] = static_cast<std::uint16_t>(j), par_s[idx] = static_cast<std::uint16_t>(s);
        }
      }
    }
  }
  if (stopped) {  // not proven: the greedy order with its exact branches
    JointPlan g = branch_dp(p, multi_weight(p).order());
    g.evaluations += plan.evaluations;
    g.message = "the budget stopped the exact dynamic programme before it was complete; the plan is multi-weight's order with exact branches";
    return g;
  }
  const std::size_t full = subsets - 1;
  std::size_t best_s = 1;
  for (std::size_t s = 1; s < S; ++s)
    if (v[full * S + s] < v[full * S + best_s]) best_s = s;
  plan.cost = v[full * S + best_s];
  // walk back: (mask, state) -> (mask without j, parent state)
  std::vector<std::pair<std::size_t, std::size_t>> steps;  // (cycle, from state), last first
  std::vector<std::size_t> exit_state;
  std::size_t mask = full, s = best_s;
  while (mask) {
    const std::size_t idx = mask * S + s;
    const std::size_t j = par_j[idx], from = par_s[idx];
    steps.push_back({j, from});
    exit_state.push_back(s);
    mask &= ~(std::size_t{1} << j);
    s = from;
  }
  for (std::size_t k = steps.size(); k-- > 0;) {
    const auto [j, from] = steps[k];
    const auto& exits = p.exit_states(j);
    const std::size_t e = static_cast<std::size_t>(std::find(exits.begin(), exits.end(), exit_state[k]) - exits.begin());
    plan.visits.push_back(make_visit(p, j, from, e));
  }
  plan.proven_optimal = true;
  plan.lower_bound = plan.cost;
  return plan;
}

// ---- every sequencing solver on the plan ----------------------------------------------------------------------

JointPlanCost::JointPlanCost(std::shared_ptr<const JointPlanProblem> problem) : problem_(std::move(problem)), n_(problem_->size()) {
  const std::size_t N = n_ + 1;
  d_.assign(N * N, 0.0);  // column 0 (back to the start) is never used: the start is fixed and the end free
  for (std::size_t j = 0; j < n_; ++j) {
    double from_start = kInf;
    for (std::size_t e = 0; e < problem_->exit_states(j).size(); ++e) from_start = std::min(from_start, problem_->cycle_cost(j, 0, e));
    d_[0 * N + j + 1] = from_start;
    for (std::size_t i = 0; i < n_; ++i) {
      if (i == j) continue;
      double best = kInf;  // min over i's exits and j's exits: never above what any plan pays for i -> j
      for (std::size_t t : problem_->exit_states(i))
        for (std::size_t e = 0; e < problem_->exit_states(j).size(); ++e) best = std::min(best, problem_->cycle_cost(j, t, e));
      d_[(i + 1) * N + j + 1] = best;
    }
  }
}

double JointPlanCost::sequence_cost(const std::vector<int>& order, bool /*closed: the plan ends at its last exit*/) const {
  std::vector<std::size_t> cycles;
  for (int node : order)
    if (node != 0) cycles.push_back(static_cast<std::size_t>(node - 1));
  return branch_dp(*problem_, cycles).cost;
}

SequencingProblem joint_plan_sequencing_problem(std::shared_ptr<const JointPlanProblem> problem, const std::vector<std::string>& fruit_ids) {
  std::vector<std::string> labels{"start"};
  for (std::size_t j = 0; j < problem->size(); ++j) labels.push_back(fruit_ids.at(problem->cycles().cycles[j].fruit));
  auto model = std::make_shared<JointPlanCost>(std::move(problem));
  return make_problem(model, "joint-plan", 0, EndRule::Free, -1, labels);
}

JointPlan plan_from_route(const JointPlanProblem& p, const std::vector<int>& route) {
  std::vector<std::size_t> cycles;
  for (int node : route)
    if (node != 0) cycles.push_back(static_cast<std::size_t>(node - 1));
  return branch_dp(p, cycles);
}

}  // namespace pickopt::solvers
