// bnb: exact branch and bound on the closed-tour form of a problem.
//  - Symmetric costs: Held–Karp 1-tree bound by Lagrangian subgradient ascent (Held & Karp 1971), warm-started
//    from the parent's penalties; branching on the free 1-tree edges at a node of degree > 2 (Volgenant &
//    Jonker 1982): exclude e1 | include e1, exclude e2 | include e1 and e2; reduced-cost elimination and
//    fixing of edges at every node.
//  - Asymmetric costs: assignment bound (Hungarian algorithm, re-solved incrementally from the parent's
//    duals) with subtour-elimination branching (Carpaneto & Toth 1980): on the AP subtour with the fewest
//    free arcs a_1..a_k, child r excludes a_r and includes a_1..a_{r-1}; Karp's (1979) patching for incumbents.
//    When that does not finish quickly (nearly symmetric costs), the 1-tree search runs on the symmetric
//    2n-node transform of the problem (Jonker & Volgenant 1983) if its root bound is the stronger.
// Depth-first search, children in order of bound; the first incumbent is nearest neighbour + iterated local
// search. On a budget stop the result carries the smallest bound of the unexplored nodes (the proven gap).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "node_matrix.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/gap.hpp"
#include "pickopt/solvers/detail/bounds_detail.hpp"
#include "pickopt/solvers/exact.hpp"

namespace pickopt::solvers {
namespace {

using node_matrix::idx;
using node_matrix::kInf;
using node_matrix::uz;

/// The incumbent and the counters shared by both searches.
struct Search {
  Search(const ClosedTourForm& form, Progress& prog) : f(form), progress(prog) {}
  const ClosedTourForm& f;
  Progress& progress;
  double upper = kInf;
  std::vector<int> best;
  std::uint64_t nodes = 0;
  int eliminated = 0;
  double root_bound = -kInf;  ///< the bound at the root node
  int root_edges = -1;        ///< edges left at the root after elimination
  bool complete = false;     ///< every node explored or pruned
  double open_bound = kInf;  ///< smallest bound among unexplored nodes when stopped
  double metrics_ap_bound = -kInf;
  double global_floor = -kInf;  ///< a bound valid for the whole problem (the root assignment), kept on a stop
  std::string method = "1-tree";

  double threshold() const { return prune_threshold(upper, f.integral); }
  void offer(const std::vector<int>& tour) {
    if (static_cast<int>(tour.size()) != f.n || !has_required(f, tour)) return;
    const double c = tour_cost(f, tour);
    if (c < upper) {
      upper = c;
      best = tour;
      progress.improved(c);
    }
  }
};

// ---------------------------------------------------------------------------------------------------------
// Symmetric: 1-tree bounds

struct TreeNode {
  EdgeStates st;
  std::vector<double> pi;
  double bound;
};

void set_edge(EdgeStates& st, int n, int i, int j, char v) { st[idx(i, j, n)] = st[idx(j, i, n)] = v; }

/// The root ascent: long, since every node inherits its penalties and elimination works at its bound.
AscentSettings root_settings(const BranchAndBoundOptions& o, int n) {
  AscentSettings c;
  // 50 n iterations within [300, 10000] (chosen, not tuned: above lower_bound's 30 n, as the whole tree starts here)
  c.max_iterations = o.root_iterations > 0 ? o.root_iterations : std::clamp(50 * n, 300, 10000);
  c.patience = std::max(10, n / 2);  // chosen, not tuned: halve after n / 2 non-improving iterations, at least 10
  c.lambda0 = 2.0;                   // as Held, Wolfe & Crowder 1974 and Fisher 1981
  c.min_lambda = 1e-4;               // chosen: 15 halvings of 2
  return c;
}

/// A node's ascent: short, warm-started from the parent's penalties (which are already near the maximum).
AscentSettings node_settings(const BranchAndBoundOptions& o, int n) {
  AscentSettings c;
  // max(60, 2 n) iterations (chosen, not tuned: far fewer than the root's, since the ascent starts warm)
  c.max_iterations = o.node_iterations > 0 ? o.node_iterations : std::max(60, 2 * n);
  c.patience = std::max(5, n / 8);  // chosen, not tuned: a short ascent halves sooner
  c.lambda0 = 2.0;                  // as the root (chosen, not tuned)
  c.min_lambda = 1e-3;              // chosen: 11 halvings of 2, a node stops earlier than the root
  return c;
}

/// What the 1-tree search runs on: the problem's own symmetric form, or the symmetric transform of an
/// asymmetric one (whose tours are mapped back before they are offered).
struct TreeSpace {
  const ClosedTourForm& f;
  EdgeStates st0;
  int asymmetric_n = 0;  ///< > 0 when f is a symmetric transform of an asymmetric form with this many nodes
  std::vector<int> to_problem_form(const std::vector<int>& t) const {
    return asymmetric_n > 0 ? tour_from_transform(asymmetric_n, t) : t;
  }
};

/// Depth-first 1-tree branch and bound from the root ascent `root` (computed on space.st0).
void symmetric_search(Search& s, TreeSpace space, const AscentResult& root, const BranchAndBoundOptions& o) {
  const ClosedTourForm& f = space.f;
  const int n = f.n;
  const AscentSettings node_cfg = node_settings(o, n);
  EdgeStates st0 = std::move(space.st0);
  s.root_bound = root.bound;
  switch (root.status) {
    case AscentStatus::Tour: s.offer(space.to_problem_form(root.tour)); [[fallthrough]];
    case AscentStatus::Pruned:
    case AscentStatus::Infeasible: s.complete = true; return;
    case AscentStatus::Stopped: s.open_bound = root.bound; return;
    case AscentStatus::Open: break;
  }
  if (o.eliminate) s.eliminated += eliminate_edges(f, st0, root, s.threshold());
  s.root_edges = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) s.root_edges += st0[idx(i, j, n)] != kExcluded;
  if (!propagate_symmetric(n, st0)) {
    s.complete = true;
    return;
  }
  std::vector<TreeNode> stack;
  stack.push_back({std::move(st0), root.pi, root.bound});
  OneTree tree;
  while (!stack.empty()) {
    if (s.progress.should_stop()) break;
    TreeNode node = std::move(stack.back());
    stack.pop_back();
    if (node.bound >= s.threshold()) continue;
    if (!min_one_tree(f, node.st, node.pi, tree)) continue;
    if (const auto t = one_tree_tour(tree); !t.empty()) {
      s.offer(space.to_problem_form(t));
      continue;
    }
    // branching vertex: the largest degree; its free 1-tree edges, costliest (penalised) first (measured on
    // TSPLIB and fruit sets: about half the nodes of cheapest-first)
    int v = -1;
    for (int i = 0; i < n; ++i)
      if (tree.degree[uz(i)] > 2 && (v < 0 || tree.degree[uz(i)] > tree.degree[uz(v)])) v = i;
    std::vector<int> nb;
    for (int u = 0; u < n; ++u) {
      const bool in_tree = tree.parent[uz(u)] == v || tree.parent[uz(v)] == u ||
                           (v == tree.special && (u == tree.s1 || u == tree.s2)) ||
                           (u == tree.special && (v == tree.s1 || v == tree.s2));
      if (in_tree && node.st[idx(v, u, n)] == kFree) nb.push_back(u);
    }
    auto w = [&](int u) { return f.at(v, u) + node.pi[uz(u)]; };
    std::sort(nb.begin(), nb.end(), [&](int a, int b) { return w(a) > w(b); });
    int included = 0;
    for (int u = 0; u < n; ++u) included += node.st[idx(v, u, n)] == kIncluded;
    std::vector<EdgeStates> kids_st;
    {
      EdgeStates a = node.st;  // exclude e1
      set_edge(a, n, v, nb[0], kExcluded);
      kids_st.push_back(std::move(a));
      EdgeStates b = node.st;  // include e1 (and exclude e2 when v has no included edge yet)
      set_edge(b, n, v, nb[0], kIncluded);
      if (included == 0) {
        EdgeStates c = b;  // include e1 and e2
        set_edge(c, n, v, nb[1], kIncluded);
        set_edge(b, n, v, nb[1], kExcluded);
        kids_st.push_back(std::move(b));
        kids_st.push_back(std::move(c));
      } else {
        kids_st.push_back(std::move(b));
      }
    }
    ++s.nodes;
    std::vector<TreeNode> kids;
    bool stopped = false;
    for (EdgeStates& cs : kids_st) {
      if (!propagate_symmetric(n, cs)) continue;
      AscentResult r = lagrangian_ascent(f, cs, node.pi, s.upper, s.threshold(), node_cfg, &s.progress);
      if (r.status == AscentStatus::Tour) {
        s.offer(space.to_problem_form(r.tour));
        continue;
      }
      if (r.status == AscentStatus::Pruned || r.status == AscentStatus::Infeasible) continue;
      if (r.status == AscentStatus::Stopped) {
        stopped = true;
        break;
      }
      if (o.eliminate) {
        s.eliminated += eliminate_edges(f, cs, r, s.threshold());
        if (!propagate_symmetric(n, cs)) continue;
      }
      kids.push_back({std::move(cs), std::move(r.pi), std::max(node.bound, r.bound)});
    }
    if (stopped) {  // the node's unexplored part keeps the node's bound
      s.open_bound = std::min(s.open_bound, node.bound);
      break;
    }
    if (o.branching == "best")
      std::stable_sort(kids.begin(), kids.end(), [](const TreeNode& a, const TreeNode& b) { return a.bound > b.bound; });
    else
      std::reverse(kids.begin(), kids.end());
    for (auto& k : kids) stack.push_back(std::move(k));
  }
  for (const auto& node : stack) s.open_bound = std::min(s.open_bound, node.bound);
  s.complete = stack.empty() && s.open_bound == kInf;
}

// ---------------------------------------------------------------------------------------------------------
// Asymmetric: assignment bounds

struct ApNode {
  EdgeStates st;
  Assignment ap;
  double bound;
};

/// Depth-first assignment branch and bound from the root assignment. With node_limit > 0 it gives up after
/// that many branchings and returns false (the caller then tries the 1-tree bound); else it returns true.
bool asymmetric_search(Search& s, const BranchAndBoundOptions& o, Rng& rng, const EdgeStates& root_st, Assignment root,
                       std::uint64_t node_limit = 0) {
  const ClosedTourForm& f = s.f;
  const int n = f.n;
  ++s.nodes;
  std::uint64_t branched = 0;
  if (!root.feasible || root.value >= s.threshold()) {
    s.complete = true;
    return true;
  }
  s.root_bound = root.value;
  std::vector<ApNode> stack;
  stack.push_back({root_st, std::move(root), 0.0});
  stack.back().bound = stack.back().ap.value;
  while (!stack.empty()) {
    if (s.progress.should_stop()) break;
    if (node_limit > 0 && branched >= node_limit) return false;
    ApNode node = std::move(stack.back());
    stack.pop_back();
    if (node.bound >= s.threshold()) continue;
    const auto cycles = cycles_of(node.ap.succ);
    if (cycles.size() == 1) {
      std::vector<int> tour;
      int cur = 0;
      do tour.push_back(cur), cur = node.ap.succ[uz(cur)];
      while (cur != 0);
      s.offer(tour);
      continue;
    }
    if (auto t = patch(f, root_st, node.ap.succ); !t.empty() && tour_cost(f, t) < s.upper) {
      improve_tour(f, t, rng, 0, &s.progress);  // local optimum only, no kicks: this runs at every improving node
      s.offer(t);
      if (node.bound >= s.threshold()) continue;
    }
    if (o.eliminate) {  // AP reduced costs: forcing arc (i,j) lifts the bound by at least c_ij - u_i - v_j
      const double thr = s.threshold();
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (node.st[idx(i, j, n)] == kFree && node.ap.value + f.at(i, j) - node.ap.u[uz(i)] - node.ap.v[uz(j)] >= thr) {
            node.st[idx(i, j, n)] = kExcluded;
            ++s.eliminated;
          }
      if (!propagate_asymmetric(n, node.st)) continue;
    }
    // the subtour with the fewest free arcs
    std::vector<std::pair<int, int>> arcs;
    for (const auto& c : cycles) {
      std::vector<std::pair<int, int>> free_arcs;
      for (int a : c)
        if (node.st[idx(a, node.ap.succ[uz(a)], n)] == kFree) free_arcs.emplace_back(a, node.ap.succ[uz(a)]);
      if (!free_arcs.empty() && (arcs.empty() || free_arcs.size() < arcs.size())) arcs = std::move(free_arcs);
    }
    ++s.nodes;
    ++branched;
    std::vector<ApNode> kids;
    bool stopped = false;
    for (std::size_t r = 0; r < arcs.size(); ++r) {
      if (s.progress.should_stop()) {
        stopped = true;
        break;
      }
      EdgeStates cs = node.st;
      for (std::size_t q = 0; q < r; ++q) cs[idx(arcs[q].first, arcs[q].second, n)] = kIncluded;
      cs[idx(arcs[r].first, arcs[r].second, n)] = kExcluded;
      if (!propagate_asymmetric(n, cs)) continue;
      Assignment a = reassign(f, cs, node.ap);
      s.progress.count();
      if (!a.feasible || a.value >= s.threshold()) continue;
      const double b = std::max(node.bound, a.value);
      kids.push_back({std::move(cs), std::move(a), b});
    }
    if (stopped) {
      s.open_bound = std::min(s.open_bound, node.bound);
      break;
    }
    if (o.branching == "best")
      std::stable_sort(kids.begin(), kids.end(), [](const ApNode& a, const ApNode& b) { return a.bound > b.bound; });
    else
      std::reverse(kids.begin(), kids.end());
    for (auto& k : kids) stack.push_back(std::move(k));
  }
  for (const auto& node : stack) s.open_bound = std::min(s.open_bound, node.bound);
  s.complete = stack.empty() && s.open_bound == kInf;
  return true;
}

}  // namespace

const OptionTable<BranchAndBoundOptions>& BranchAndBoundOptions::table() {
  static const OptionTable<BranchAndBoundOptions> t = [] {
    OptionTable<BranchAndBoundOptions> o;
    o.integer("root_iterations", &BranchAndBoundOptions::root_iterations, 0, 10000000,
              "subgradient iterations at the root (0 = automatic: 50 n within [300, 10000])");
    o.integer("node_iterations", &BranchAndBoundOptions::node_iterations, 0, 10000000,
              "subgradient iterations per branch-and-bound node (0 = automatic: max(60, 2 n))");
    o.integer("kicks", &BranchAndBoundOptions::kicks, 0, 100000000,
              "iterated-local-search kicks for the first incumbent (0 = automatic: 20 n, on symmetric costs ending after "
              "max(20, n) kicks without a better tour)");
    o.boolean("eliminate", &BranchAndBoundOptions::eliminate, "reduced-cost elimination and fixing of edges that cannot matter for beating the incumbent");
    o.choice("branching", &BranchAndBoundOptions::branching, {"best", "natural"},
             "order of the children in the depth-first search: smallest bound first, or as generated");
    o.choice("asymmetric_bound", &BranchAndBoundOptions::asymmetric_bound, {"auto", "assignment", "1-tree"},
             "bound for asymmetric costs: assignment (Carpaneto-Toth), 1-tree of the symmetric 2n-node transform, "
             "or auto (the stronger at the root)");
    o.real("default_time_s", &BranchAndBoundOptions::default_time_s, o.closed(0), o.closed(1e9),
           "wall-time limit in s when the budget sets none (0 = search until proven: "
           "may take hours beyond ~200 nodes); the result then reports the gap");
    return o;
  }();
  return t;
}

void BranchAndBoundOptions::validate() const {}  // every option is independent of the others

SolverResult BranchAndBoundSolver::solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const {
  return search(p, budget, rng, nullptr);
}

SolverResult BranchAndBoundSolver::solve_from(const SequencingProblem& p, const Budget& budget, Rng& rng,
                                              const std::vector<int>& route) const {
  if (const std::string why = route_violation(p, route); !why.empty())
    throw std::logic_error("bnb: the given incumbent is not a valid route: " + why);
  return search(p, budget, rng, &route);
}

SolverResult BranchAndBoundSolver::search(const SequencingProblem& p, const Budget& given, Rng& rng,
                                          const std::vector<int>* given_route) const {
  Budget budget = given;  // a default time limit, so that an exact search never runs for hours unasked
  if (budget.max_time_s <= 0 && options_.default_time_s > 0) budget.max_time_s = options_.default_time_s;
  Progress progress(budget);
  if (p.n <= 3) {  // at most two routes: nothing to branch on
    const std::vector<int> route = enumerate_best_route(p);
    SolverResult r = progress.finish(route, route_cost(p, route), Termination::ProvenOptimal);
    r.lower_bound = r.cost;
    r.proven_optimal = true;
    r.metrics["nodes"] = 0;
    r.metrics["gap_to_bound"] = 0;
    return r;
  }
  const ClosedTourForm f = closed_tour_form(p);
  Search s(f, progress);
  std::vector<int> tour = tour_from_route(f, given_route ? *given_route : greedy_route(p));
  s.offer(tour);
  // 20 n kicks (chosen, not tuned: a near-optimal incumbent lets elimination and pruning work from the root on),
  // on symmetric costs ended after max(20, n) kicks without a better tour (measured by instruction counts on 20-60
  // nodes, TSPLIB and random fruit sets, the same optima and search trees: 100 -> 2 n -> n saved 5-44 % and then
  // 6-33 %; n / 2 made eil51's open path 3x dearer, its incumbent no longer optimal; before 100 / 2 n, eil51's
  // proof went 57 -> 32 ms with the same incumbent; on asymmetric costs the Or-3opt search improves later, and a
  // generated 100-node ATSP's proof took 5.6 s instead of 3.6 s from a 0.13 % worse incumbent, so no stall there)
  const int kicks = options_.kicks > 0 ? options_.kicks : 20 * static_cast<int>(p.n);
  const int stall = options_.kicks > 0 || !p.symmetric ? 0 : std::max(20, static_cast<int>(p.n));
  if (!given_route) {
    // the first incumbent may use a fifth of the budget, the search the rest (chosen, not tuned: the proof is
    // the expensive part)
    Budget first = budget;
    first.max_time_s = budget.max_time_s * 0.2;
    first.max_evaluations = budget.max_evaluations / 5;
    if (budget.max_evaluations > 0) first.max_evaluations = std::max<std::uint64_t>(first.max_evaluations, 1);
    first.target_cost = -kInf;
    Progress ils(first);
    improve_tour(f, tour, rng, kicks, &ils, stall);
    progress.count(ils.evaluations());
  }
  s.offer(tour);
  const double first_upper = s.upper;
  if (progress.should_stop()) {
    s.open_bound = -kInf;  // stopped before any bound was computed
  } else if (f.symmetric) {
    TreeSpace space{f, initial_states(f)};
    const AscentResult root =
        held_karp_ascent(f, space.st0, s.best, s.upper, s.threshold(), root_settings(options_, f.n), &progress);
    symmetric_search(s, std::move(space), root, options_);
  } else {
    // Asymmetric: assignment bounds suit costs with independent directions (the energy model), the 1-tree
    // bound of the symmetric transform suits nearly symmetric costs. "auto" first tries a short assignment
    // search (10 n branchings: chosen, not tuned) and, if that does not finish, searches with the stronger
    // root bound.
    const EdgeStates arcs = initial_states(f);
    const Assignment ap = solve_assignment(f, arcs);
    progress.count();
    if (ap.feasible)
      if (auto t = patch(f, arcs, ap.succ); !t.empty()) {  // Karp's patching + local search: an incumbent
        improve_tour(f, t, rng, static_cast<int>(p.n), &progress);  // n kicks (chosen, not tuned), once at the root
        s.offer(t);
      }
    s.metrics_ap_bound = ap.value;
    if (ap.feasible) s.global_floor = ap.value;
    auto transform_root = [&](const SymmetricTransform& tr) {
      std::vector<int> tour2;  // the incumbent in the transform: in(v), out(v), in(next), ...
      for (int v : s.best) tour2.push_back(v), tour2.push_back(f.n + v);
      return held_karp_ascent(tr.form, tr.states, tour2, s.upper, s.threshold(), root_settings(options_, tr.form.n), &progress);
    };
    auto tree_search = [&](const AscentResult* pre, const SymmetricTransform* pre_tr) {
      SymmetricTransform tr = pre_tr ? *pre_tr : symmetric_transform(f, arcs);
      const AscentResult root = pre ? *pre : transform_root(tr);
      s.method = "1-tree (symmetric transform)";
      symmetric_search(s, TreeSpace{tr.form, tr.states, f.n}, root, options_);
    };
    if (options_.asymmetric_bound == "1-tree") {
      tree_search(nullptr, nullptr);
    } else if (options_.asymmetric_bound == "assignment" ||
               asymmetric_search(s, options_, rng, arcs, ap, 10 * static_cast<std::uint64_t>(p.n))) {
      s.method = "assignment";
      if (options_.asymmetric_bound == "assignment") asymmetric_search(s, options_, rng, arcs, ap);
    } else {
      s.complete = false;
      s.open_bound = kInf;
      const SymmetricTransform tr = symmetric_transform(f, arcs);
      const AscentResult root = transform_root(tr);
      if (root.bound > ap.value || root.status != AscentStatus::Open) {
        tree_search(&root, &tr);
      } else {
        s.method = "assignment";
        asymmetric_search(s, options_, rng, arcs, ap);
      }
    }
  }
  const std::vector<int> route = route_from_tour(f, p, s.best);
  SolverResult r = progress.finish(route, route_cost(p, route), s.complete ? Termination::ProvenOptimal : Termination::Completed);
  if (s.complete) {
    r.termination = Termination::ProvenOptimal;  // a proof outranks a target reached on the way
    r.lower_bound = r.cost;
    r.proven_optimal = true;
  } else {
    r.lower_bound = std::min(r.cost, certified(std::max(s.open_bound, s.global_floor), p.integral));
    r.message = "budget exhausted before the search tree was closed; lower_bound is the smallest open bound";
  }
  r.metrics["nodes"] = static_cast<double>(s.nodes);
  r.metrics["gap_to_bound"] = gap(r.cost, r.lower_bound);  // core/gap.hpp: over the bound (NaN without one)
  r.metrics["initial_upper_bound"] = first_upper;
  r.metrics["eliminated_edges"] = s.eliminated;
  r.metrics["root_bound"] = s.root_bound;
  if (!f.symmetric) r.metrics["assignment_bound"] = s.metrics_ap_bound;
  r.message = (r.message.empty() ? "" : r.message + "; ") + "bound: " + s.method;
  if (s.root_edges >= 0) r.metrics["root_edges"] = s.root_edges;
  return r;
}

}  // namespace pickopt::solvers
