// Simulated annealing exactly as Zhang et al. 2024 section 4.2 (Fig. 15): random initial route, M
// perturbations per temperature (insertion, exchange, reversal), Metropolis acceptance, geometric cooling
// from Ts until T < Tf. The route is an array; on a closed tour every position moves and neighbours wrap
// (Zhang's encoding), on an open path a fixed start/end stays put. Each move is scored by its cost change
// from the few edges it touches, never by recomputing the route.
// the instantiation is attributed to options.hpp, so the pragma must enclose its inclusion.
#include <cmath>
#include <limits>

#include "pickopt/core/errors.hpp"
#include "pickopt/solvers/heuristics.hpp"

namespace pickopt::solvers {

const OptionTable<SaOptions>& SaOptions::table() {
  static const OptionTable<SaOptions> t = [] {
    using T = OptionTable<SaOptions>;
    T tab;
    tab.real("Ts", &SaOptions::Ts, T::open(0), T::open(T::inf),
             "initial temperature (Zhang et al. 2024 4.2 (1), Fig. 16: 3000)")
        .real("Tf", &SaOptions::Tf, T::open(0), T::open(T::inf), "end temperature, stop when T < Tf (Zhang 4.2: 0.02)")
        .real("alpha", &SaOptions::alpha, T::open(0), T::open(1), "cooling coefficient T <- alpha T (Zhang 4.2 (3), Table 4: 0.99)")
        .integer("M", &SaOptions::M, 1, 1000000000, "moves per temperature (Zhang 4.2 (2), Table 3: 150)")
        .real("p_insertion", &SaOptions::p_insertion, T::closed(0), T::open(T::inf),
              "relative weight of insertion moves (Zhang 4.2 (2) names the moves, not the mix: equal weights)")
        .real("p_exchange", &SaOptions::p_exchange, T::closed(0), T::open(T::inf), "relative weight of exchange moves")
        .real("p_reversal", &SaOptions::p_reversal, T::closed(0), T::open(T::inf), "relative weight of reversal moves")
        .choice("polish", &SaOptions::polish, polish_choices(),
                "local search applied to the best route at the end (none = Zhang's SA alone)");
    return tab;
  }();
  return t;
}

void SaOptions::validate() const {
  if (!(Ts > Tf))
    throw InputError({"option", 0, "Ts"}, format_number(Ts),
                     "the initial temperature Ts must exceed the end temperature Tf = " + format_number(Tf),
                     "Ts > Tf > 0");
  if (!(p_insertion + p_exchange + p_reversal > 0))
    throw InputError({"option", 0, "p_insertion"}, format_number(p_insertion), "every move weight is zero",
                     "p_insertion, p_exchange, p_reversal >= 0 with a positive sum");
}

namespace {

constexpr int kNone = -1;  // beyond a free end of an open path

/// Uniform integer in [0, bound) from one 32-bit draw in the common case: Lemire's multiply-and-reject
/// (ACM TOMACS 2019), exact (unbiased); it avoids the two divisions per draw of Rng::below() in the inner loop.
std::uint32_t draw_below(Rng& rng, std::uint32_t bound) {
  std::uint64_t m = std::uint64_t{rng.next_u32()} * bound;
  auto low = static_cast<std::uint32_t>(m);
  if (low < bound) {
    const std::uint32_t threshold = (0u - bound) % bound;
    while (low < threshold) {
      m = std::uint64_t{rng.next_u32()} * bound;
      low = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::uint32_t>(m >> 32);
}
/// Metropolis test u < exp(-x) for x > 0, decided exactly; the bounds 1 - x <= exp(-x) <= 1 / (1 + x)
/// settle most draws without calling exp (hot: nearly every move passes; cold: most are refused).
bool metropolis(double u, double x) {
  if (u < 1.0 - x) return true;
  if (u * (1.0 + x) >= 1.0) return false;
  return u < std::exp(-x);
}
/// Uniform in [0, 1) from one 32-bit draw. Its 2^-32 resolution is ample for choosing a move kind and for
/// the Metropolis test (only acceptance probabilities below 2.3e-10 round to zero).
double draw_unit(Rng& rng) { return rng.next_u32() * 0x1.0p-32; }

/// The annealed route with its move deltas (Zhang's three perturbations) and their application; the end
/// rule and the symmetry are template parameters so that the inner loop carries no branches for them.
template <bool kClosed, bool kAsym>
class AnnealedRoute {
 public:
  AnnealedRoute(const SequencingProblem& p, std::vector<int> order)
      : d_(p.d.data()), n_(p.n), ni_(static_cast<int>(p.n)), ord_(std::move(order)) {}

  const std::vector<int>& order() const { return ord_; }

  // Insertion: take the node at position i out and re-insert it so that it ends at position j (i != j).
  double insertion_delta(int i, int j) const {
    if (kClosed && ((i == 0 && j == ni_ - 1) || (i == ni_ - 1 && j == 0))) return 0.0;  // a rotation
    const int x = ord_[ix(i)];
    int a, b, u, v;
    if (i < j) {
      a = at(i - 1), b = ord_[ix(i + 1)], u = ord_[ix(j)], v = at(j + 1);
    } else {
      a = ord_[ix(i - 1)], b = at(i + 1), u = at(j - 1), v = ord_[ix(j)];
    }
    return w(a, b) - w(a, x) - w(x, b) + w(u, x) + w(x, v) - w(u, v);
  }
  void apply_insertion(int i, int j) {
    if (kClosed && ((i == 0 && j == ni_ - 1) || (i == ni_ - 1 && j == 0))) return;
    if (i < j) std::rotate(ord_.begin() + i, ord_.begin() + i + 1, ord_.begin() + j + 1);
    else std::rotate(ord_.begin() + j, ord_.begin() + i, ord_.begin() + i + 1);
  }

  // Exchange: swap the nodes at positions i < j.
  double exchange_delta(int i, int j) const {
    const int x = ord_[ix(i)], y = ord_[ix(j)];
    if (j == i + 1) {
      const int a = at(i - 1), b = at(j + 1);
      return w(a, y) + w(y, x) + w(x, b) - w(a, x) - w(x, y) - w(y, b);
    }
    if (kClosed && i == 0 && j == ni_ - 1) {  // adjacent across the wrap: ... a y | x b ...
      const int a = ord_[ix(j - 1)], b = ord_[ix(i + 1)];
      return w(a, x) + w(x, y) + w(y, b) - w(a, y) - w(y, x) - w(x, b);
    }
    const int a1 = at(i - 1), b1 = ord_[ix(i + 1)], a2 = ord_[ix(j - 1)], b2 = at(j + 1);
    return w(a1, y) + w(y, b1) + w(a2, x) + w(x, b2) - w(a1, x) - w(x, b1) - w(a2, y) - w(y, b2);
  }
  void apply_exchange(int i, int j) { std::swap(ord_[ix(i)], ord_[ix(j)]); }

  // Reversal: reverse positions i < j (O(1) on symmetric costs, O(j - i) on asymmetric ones).
  double reversal_delta(int i, int j) const {
    double inside = 0;
    if constexpr (kAsym)
      for (int k = i; k < j; ++k) inside += c(ord_[ix(k + 1)], ord_[ix(k)]) - c(ord_[ix(k)], ord_[ix(k + 1)]);
    if (kClosed && i == 0 && j == ni_ - 1) {  // the whole cycle, traversed backwards
      if constexpr (kAsym) inside += c(ord_[0], ord_[ix(j)]) - c(ord_[ix(j)], ord_[0]);
      return inside;
    }
    const int a = at(i - 1), b = at(j + 1), x = ord_[ix(i)], y = ord_[ix(j)];
    return w(a, y) + w(x, b) - w(a, x) - w(y, b) + inside;
  }
  void apply_reversal(int i, int j) { std::reverse(ord_.begin() + i, ord_.begin() + j + 1); }

 private:
  static std::size_t ix(int k) { return static_cast<std::size_t>(k); }
  double c(int u, int v) const { return d_[static_cast<std::size_t>(u) * n_ + static_cast<std::size_t>(v)]; }
  double w(int u, int v) const {
    if constexpr (kClosed) return c(u, v);  // a closed tour has no missing neighbour
    return (u < 0 || v < 0) ? 0.0 : c(u, v);
  }
  int at(int k) const {
    if (k < 0) return kClosed ? ord_[n_ - 1] : kNone;
    if (k >= ni_) return kClosed ? ord_[0] : kNone;
    return ord_[ix(k)];
  }

  const double* d_;
  std::size_t n_;
  int ni_;
  std::vector<int> ord_;
};

struct AnnealOutcome {
  std::vector<int> best;
  double best_cost = 0;
  long steps = 0, best_step = 0;
  std::uint64_t accepted = 0;
  double tracking_error = 0;
};

template <bool Closed, bool Asym>
AnnealOutcome anneal(const SequencingProblem& p, const SaOptions& o, const Budget& budget, Progress& progress,
                     Rng& rng) {
  // Without any budget limit the per-move budget check is skipped and evaluations are counted per temperature.
  const bool limited = budget.max_evaluations > 0 || budget.max_time_s > 0 ||
                       budget.target_cost > -std::numeric_limits<double>::infinity();
  const RouteFrame f = route_frame(p);
  AnnealedRoute<Closed, Asym> route(p, random_route(p, rng));  // Zhang 4.2 step (1): a random initial solution
  double cur = route_cost(p, route.order());
  progress.count();
  AnnealOutcome out;
  out.best = route.order();
  out.best_cost = cur;
  progress.improved(cur);
  const double eps = 1e-12 * std::max(1.0, std::abs(cur));

  const double wsum = o.p_insertion + o.p_exchange + o.p_reversal;
  const double cut_insertion = o.p_insertion / wsum, cut_exchange = (o.p_insertion + o.p_exchange) / wsum;
  const int lo = f.lo;
  const auto m = static_cast<std::uint32_t>(std::max(0, f.movable()));
  const bool can_move = m >= 2 && !(f.closed && f.n < 3);

  bool stopped = false;
  for (double T = o.Ts; can_move && !stopped && T >= o.Tf; T *= o.alpha) {  // Zhang step (5): T <- alpha T
    ++out.steps;
    if (!limited) progress.count(static_cast<std::uint64_t>(o.M));
    for (int it = 0; it < o.M; ++it) {  // Zhang step (4): M perturbations per temperature
      if (limited) {
        if (progress.should_stop()) {
          stopped = true;
          break;
        }
        progress.count();
      }
      const double r = draw_unit(rng);
      int i = lo + static_cast<int>(draw_below(rng, m));
      int j = lo + static_cast<int>(draw_below(rng, m - 1));
      if (j >= i) ++j;
      int kind = 0;
      double delta = 0;
      if (r < cut_insertion) {
        delta = route.insertion_delta(i, j);
      } else {
        const int a = std::min(i, j), b = std::max(i, j);  // branch-free ordering
        i = a;
        j = b;
        kind = r < cut_exchange ? 1 : 2;
        delta = kind == 1 ? route.exchange_delta(i, j) : route.reversal_delta(i, j);
      }
      // Zhang step (3): Metropolis acceptance
      if (!(delta <= 0 || metropolis(draw_unit(rng), delta / T))) continue;
      if (kind == 0) route.apply_insertion(i, j);
      else if (kind == 1) route.apply_exchange(i, j);
      else route.apply_reversal(i, j);
      cur += delta;
      ++out.accepted;
      if (cur < out.best_cost - eps) {
        out.best = route.order();
        out.best_cost = cur;
        out.best_step = out.steps;
        progress.improved(cur);
      }
    }
  }
  out.tracking_error = std::abs(cur - route_cost(p, route.order()));
  return out;
}

}  // namespace

SolverResult SaSolver::solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const {
  Progress progress(budget);
  AnnealOutcome a = p.closed() ? (p.symmetric ? anneal<true, false>(p, o_, budget, progress, rng) : anneal<true, true>(p, o_, budget, progress, rng))
                               : (p.symmetric ? anneal<false, false>(p, o_, budget, progress, rng) : anneal<false, true>(p, o_, budget, progress, rng));
  std::vector<int> best = std::move(a.best);
  double best_cost = a.best_cost;
  const double sa_cost = best_cost;
  best_cost = polish_route(p, best, best_cost, o_.polish, progress, rng);
  normalise_route(p, best);
  SolverResult res = progress.finish(std::move(best), best_cost);
  res.metrics["cooling_iteration"] = static_cast<double>(a.best_step);
  res.metrics["temperature_steps"] = static_cast<double>(a.steps);
  res.metrics["accepted_moves"] = static_cast<double>(a.accepted);
  res.metrics["sa_cost"] = sa_cost;
  res.metrics["tracking_error"] = a.tracking_error;
  return res;
}

}  // namespace pickopt::solvers
