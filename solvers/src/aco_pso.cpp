// Hybrid ant colony - particle swarm optimisation of Ma et al. 2023 section 4.1 (Fig. 7):
//  1. PSO stage (coarse global search): random-key encoding, one real key per free node; sorting the keys
//     (ties by node index) gives the visiting order of the free nodes. Velocity and position updates are
//     Ma's (v = omega v + c1 r1 (pbest - x) + c2 r2 (gbest - x), x = x + v), r1, r2 drawn per dimension,
//     |v| clamped to vmax.
//  2. The best distinct PSO routes ("sub-optimal solutions") initialise the pheromone matrix: tau0 everywhere
//     plus, on each edge of such a route, the deposit all ants would leave on it (ants * Q / L).
//  3. Ant System stage: transition rule eq. (4) with eta = 1/d, evaporation and Q/L deposits eqs. (5)-(6).
// Pheromone is directional (tau(i,j) != tau(j,i)) on asymmetric costs; on symmetric costs deposits go both ways.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "pickopt/solvers/heuristics.hpp"

namespace pickopt::solvers {

const OptionTable<AcoPsoOptions>& AcoPsoOptions::table() {
  static const OptionTable<AcoPsoOptions> t = [] {
    using T = OptionTable<AcoPsoOptions>;
    T tab;
    // Ma et al. 2023 give the update rules but no parameter values: the defaults are standard literature values.
    tab.integer("swarm", &AcoPsoOptions::swarm, 1, 1000000, "PSO particles (the usual 20-50, Eberhart & Shi 2001: 30)")
        .integer("pso_iterations", &AcoPsoOptions::pso_iterations, 0, 100000000, "PSO iterations (standard choice: 100)")
        .real("inertia", &AcoPsoOptions::inertia, T::closed(0), T::closed(2),
              "inertia weight omega (Clerc & Kennedy 2002 constriction: 0.729)")
        .real("c1", &AcoPsoOptions::c1, T::closed(0), T::closed(10),
              "cognitive learning factor (Clerc & Kennedy 2002 / Eberhart & Shi 2000: 1.49445)")
        .real("c2", &AcoPsoOptions::c2, T::closed(0), T::closed(10), "social learning factor (same source: 1.49445)")
        .real("vmax", &AcoPsoOptions::vmax, T::open(0), T::open(T::inf),
              "velocity clamp per key (Eberhart & Shi 2000: Vmax = key range = 1)")
        .integer("pso_elite", &AcoPsoOptions::pso_elite, 0, 1000000,
                 "best distinct PSO routes seeding the pheromone (Ma 4.1: the PSO sub-optimal solutions; 5)")
        .integer("ants", &AcoPsoOptions::ants, 0, 1000000, "ants per iteration, 0 = n (Dorigo, Maniezzo & Colorni 1996: m = n)")
        .integer("aco_iterations", &AcoPsoOptions::aco_iterations, 0, 100000000, "Ant System iterations (standard choice: 100)")
        .real("alpha", &AcoPsoOptions::alpha, T::closed(0), T::closed(20),
              "pheromone exponent, Ma eq. 4 (Dorigo, Maniezzo & Colorni 1996 Ant System: 1)")
        .real("beta", &AcoPsoOptions::beta, T::closed(0), T::closed(20),
              "heuristic exponent, eta = 1/d (Dorigo, Maniezzo & Colorni 1996: 5)")
        .real("rho", &AcoPsoOptions::rho, T::open(0), T::closed(1),
              "evaporation, Ma eq. 5 (Dorigo, Maniezzo & Colorni 1996: 0.5)")
        .real("Q", &AcoPsoOptions::Q, T::open(0), T::open(T::inf),
              "deposit constant Q/L, Ma eq. 6 (only scales tau, which starts at ants Q / L: 1)")
        .integer("candidates", &AcoPsoOptions::candidates, 0, 1000000,
                 "candidate list per node, 0 = all nodes (eq. 4 exactly; ACOTSP of Dorigo & Stuetzle 2004: 20)")
        .choice("polish", &AcoPsoOptions::polish, polish_choices(),
                "local search applied to the best route at the end (none = Ma's hybrid alone)");
    return tab;
  }();
  return t;
}

namespace {

struct Particle {
  std::vector<double> x, v, best_x;
  double best_cost = 0;
  std::vector<int> best_route;
};

}  // namespace

SolverResult AcoPsoSolver::solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const {
  Progress progress(budget);
  const int n = static_cast<int>(p.n);
  const RouteFrame f = route_frame(p);
  const int first_fixed = f.lo == 1 ? p.start : -1;  // an open path's fixed start
  const int last_fixed = p.end == EndRule::Fixed && p.end_node != first_fixed ? p.end_node : -1;
  std::vector<int> free_nodes;
  for (int v = 0; v < n; ++v)
    if (v != first_fixed && v != last_fixed) free_nodes.push_back(v);
  const std::size_t m = free_nodes.size();

  std::vector<int> best;
  double best_cost = std::numeric_limits<double>::infinity();
  auto offer = [&](const std::vector<int>& route, double cost) {
    if (cost < best_cost) {
      best = route;
      best_cost = cost;
      progress.improved(cost);
    }
  };
  auto assemble = [&](const std::vector<int>& free_order) {
    std::vector<int> route;
    route.reserve(p.n);
    if (first_fixed >= 0) route.push_back(first_fixed);
    route.insert(route.end(), free_order.begin(), free_order.end());
    if (last_fixed >= 0) route.push_back(last_fixed);
    return route;
  };

  {  // a random route, so that every budget (and n <= 2) returns a valid answer
    std::vector<int> r = random_route(p, rng);
    progress.count();
    offer(r, route_cost(p, r));
  }

  // ---- 1. PSO stage ---------------------------------------------------------------------------------------
  std::vector<std::size_t> idx(m);
  std::vector<int> free_order(m);
  auto decode = [&](const std::vector<double>& x) {
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
    for (std::size_t k = 0; k < m; ++k) free_order[k] = free_nodes[idx[k]];
    return assemble(free_order);
  };
  std::vector<Particle> swarm(m >= 2 ? static_cast<std::size_t>(o_.swarm) : 0);
  std::size_t gbest = 0;
  for (std::size_t s = 0; s < swarm.size() && !progress.should_stop(); ++s) {
    Particle& q = swarm[s];
    q.x.resize(m);
    q.v.resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      q.x[k] = rng.uniform();
      q.v[k] = rng.uniform(-o_.vmax, o_.vmax);
    }
    q.best_x = q.x;
    q.best_route = decode(q.x);
    q.best_cost = route_cost(p, q.best_route);
    progress.count();
    offer(q.best_route, q.best_cost);
    if (q.best_cost < swarm[gbest].best_cost || swarm[gbest].best_route.empty()) gbest = s;
  }
  while (!swarm.empty() && swarm.back().x.empty()) swarm.pop_back();  // budget ran out while initialising
  for (int it = 0; it < o_.pso_iterations && !swarm.empty() && !progress.should_stop(); ++it) {
    for (std::size_t s = 0; s < swarm.size(); ++s) {
      if (progress.should_stop()) break;
      Particle& q = swarm[s];
      const std::vector<double>& g = swarm[gbest].best_x;
      for (std::size_t k = 0; k < m; ++k) {  // Ma et al. 2023 4.1, velocity and position updates
        const double r1 = rng.uniform(), r2 = rng.uniform();
        double v = o_.inertia * q.v[k] + o_.c1 * r1 * (q.best_x[k] - q.x[k]) + o_.c2 * r2 * (g[k] - q.x[k]);
        v = std::clamp(v, -o_.vmax, o_.vmax);
        q.v[k] = v;
        q.x[k] += v;
      }
      std::vector<int> route = decode(q.x);
      const double cost = route_cost(p, route);
      progress.count();
      if (cost < q.best_cost) {
        q.best_cost = cost;
        q.best_x = q.x;
        q.best_route = std::move(route);
        offer(q.best_route, cost);
        if (cost < swarm[gbest].best_cost) gbest = s;
      }
    }
  }
  const double pso_cost = best_cost;

  // ---- 2. pheromone from the PSO's sub-optimal routes -----------------------------------------------------
  const int ants = o_.ants == 0 ? n : o_.ants;
  std::vector<const Particle*> ranked;
  for (const auto& q : swarm) ranked.push_back(&q);
  std::sort(ranked.begin(), ranked.end(), [](const Particle* a, const Particle* b) { return a->best_cost < b->best_cost; });
  std::vector<const std::vector<int>*> elite;
  for (const Particle* q : ranked) {
    if (static_cast<int>(elite.size()) >= o_.pso_elite) break;
    const bool seen = std::any_of(elite.begin(), elite.end(), [&](const std::vector<int>* e) { return *e == q->best_route; });
    if (!seen) elite.push_back(&q->best_route);
  }
  const auto N = p.n;
  std::vector<double> tau(N * N, ants * o_.Q / std::max(best_cost, 1e-12));  // tau0 = m Q / L (AS rule, L from PSO)
  auto deposit = [&](const std::vector<int>& route, double amount) {
    auto add = [&](int u, int v) {
      tau[static_cast<std::size_t>(u) * N + static_cast<std::size_t>(v)] += amount;
      if (p.symmetric) tau[static_cast<std::size_t>(v) * N + static_cast<std::size_t>(u)] += amount;
    };
    for (std::size_t k = 1; k < route.size(); ++k) add(route[k - 1], route[k]);
    if (p.closed() && route.size() > 1) add(route.back(), route.front());
  };
  for (const auto* e : elite) deposit(*e, ants * o_.Q / std::max(route_cost(p, *e), 1e-12));

  // ---- 3. Ant System stage --------------------------------------------------------------------------------
  double dpos = std::numeric_limits<double>::infinity();
  for (double v : p.d)
    if (v > 0) dpos = std::min(dpos, v);
  const double dfloor = std::isfinite(dpos) ? 1e-3 * dpos : 1.0;  // eta of a zero-cost edge: 1000 x the cheapest
  std::vector<double> eta_beta(N * N, 0.0);
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j)
      if (i != j) eta_beta[i * N + j] = std::pow(1.0 / std::max(p.d[i * N + j], dfloor), o_.beta);
  const int cl = o_.candidates == 0 ? n - 1 : std::min(o_.candidates, n - 1);
  std::vector<std::vector<int>> cand(N);
  for (int i = 0; i < n; ++i) {
    std::vector<int> others;
    for (int j = 0; j < n; ++j)
      if (j != i) others.push_back(j);
    std::partial_sort(others.begin(), others.begin() + cl, others.end(),
                      [&](int a, int b) { return p.c(i, a) < p.c(i, b) || (p.c(i, a) == p.c(i, b) && a < b); });
    cand[static_cast<std::size_t>(i)].assign(others.begin(), others.begin() + cl);
  }
  std::vector<double> choice(N * N, 0.0);
  std::vector<char> visited(N, 0);
  std::vector<std::vector<int>> routes(static_cast<std::size_t>(ants));
  std::vector<double> lengths(static_cast<std::size_t>(ants), 0.0);
  const bool run_aco = m >= 2;
  for (int it = 0; run_aco && it < o_.aco_iterations && !progress.should_stop(); ++it) {
    for (std::size_t k = 0; k < N * N; ++k) choice[k] = (o_.alpha == 1.0 ? tau[k] : std::pow(tau[k], o_.alpha)) * eta_beta[k];
    int built = 0;
    for (int a = 0; a < ants; ++a) {
      if (progress.should_stop()) break;
      std::fill(visited.begin(), visited.end(), 0);
      std::vector<int>& route = routes[static_cast<std::size_t>(a)];
      route.clear();
      int cur = first_fixed;
      if (cur < 0) {  // a closed tour is rotation-invariant: ants start anywhere; so does a free-start path
        do cur = static_cast<int>(rng.below(static_cast<std::uint32_t>(n)));
        while (cur == last_fixed);
      }
      route.push_back(cur);
      visited[static_cast<std::size_t>(cur)] = 1;
      if (last_fixed >= 0) visited[static_cast<std::size_t>(last_fixed)] = 1;
      const int to_place = n - (last_fixed >= 0 ? 2 : 1);
      for (int step = 0; step < to_place; ++step) {
        const double* row = choice.data() + static_cast<std::size_t>(cur) * N;
        double total = 0;
        for (int j : cand[static_cast<std::size_t>(cur)])
          if (!visited[static_cast<std::size_t>(j)]) total += row[j];
        int next = -1;
        if (total > 0) {  // Ma eq. (4) over the candidate list
          double r = rng.uniform() * total;
          for (int j : cand[static_cast<std::size_t>(cur)]) {
            if (visited[static_cast<std::size_t>(j)]) continue;
            next = j;
            r -= row[j];
            if (r < 0) break;
          }
        } else {  // every candidate visited: the best remaining node (as ACOTSP, Dorigo & Stuetzle 2004)
          double top = -1;
          for (int j = 0; j < n; ++j)
            if (!visited[static_cast<std::size_t>(j)] && row[j] > top) top = row[j], next = j;
        }
        route.push_back(next);
        visited[static_cast<std::size_t>(next)] = 1;
        cur = next;
      }
      if (last_fixed >= 0) route.push_back(last_fixed);
      lengths[static_cast<std::size_t>(a)] = route_cost(p, route);
      progress.count();
      offer(route, lengths[static_cast<std::size_t>(a)]);
      ++built;
    }
    for (double& t : tau) t *= 1.0 - o_.rho;  // Ma eq. (5)
    for (int a = 0; a < built; ++a)           // Ma eq. (6): each ant leaves Q / L_k on its edges
      deposit(routes[static_cast<std::size_t>(a)], o_.Q / std::max(lengths[static_cast<std::size_t>(a)], 1e-12));
  }
  const double aco_cost = best_cost;
  best_cost = polish_route(p, best, best_cost, o_.polish, progress, rng);
  normalise_route(p, best);
  SolverResult r = progress.finish(std::move(best), best_cost);
  r.metrics["pso_cost"] = pso_cost;
  r.metrics["aco_cost"] = aco_cost;
  return r;
}

}  // namespace pickopt::solvers
