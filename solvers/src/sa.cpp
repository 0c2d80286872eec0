// Simulated annealing exactly as Zhang et al. 2024 section 4.2 (Fig. 15): random initial route, M
// perturbations per temperature (insertion, exchange, reversal), Metropolis acceptance, geometric cooling
// from Ts until T < Tf. The route is an array; on a closed tour every position moves and neighbours wrap
// (Zhang's encoding), on an open path a fixed start/end stays put. Each move is scored by its cost change
// from the few edges it touches, never by recomputing the route.
#include <algorithm>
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
        .integer("stagnation", &SaOptions::stagnation, 0, 1000000000,
                 "stop after this many consecutive temperatures without a better best (0 = off: only T < Tf stops, "
                 "as Zhang 4.2 states; the paper's 10-178 cooling iterations imply an unprinted rule like this)")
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
/// Metropolis acceptance for a move of scaled cost change x = delta / T with u uniform in [0, 1): accept
/// when x <= 0 or u < exp(-x). The bounds 1 - x <= exp(-x) <= 1 / (1 + x) decide most draws without calling
/// exp, and the first also accepts every x <= 0 (then 1 - x >= 1 > u), so one well-predicted branch usually
/// settles the move (hot: nearly every move passes; cold: most are refused).
bool metropolis(double u, double x) {
  if (u < 1.0 - x) return true;
  if (u * (1.0 + x) >= 1.0) return false;
  return u < std::exp(-x);
}
/// Uniform in [0, 1) from one 32-bit draw. Its 2^-32 resolution is ample for the Metropolis test (only
/// acceptance probabilities below 2.3e-10 round to zero).
double draw_unit(Rng& rng) { return rng.next_u32() * 0x1.0p-32; }

/// The annealed route with its move deltas (Zhang's three perturbations) and their application; the end
/// rule and the symmetry are template parameters so that the inner loop carries no branches for them.
/// The route sits between two sentinels, o_[-1] and o_[n], so that neighbour look-ups never branch: on a
/// closed tour they are the wrap-around neighbours (refreshed after every applied move); on an open path
/// they are the extra node n whose row and column of a padded copy of the matrix are zero, so the missing
/// edge beyond a free end costs nothing.
template <bool kClosed, bool kAsym>
class AnnealedRoute {
 public:
  AnnealedRoute(const SequencingProblem& p, const std::vector<int>& order)
      : n_(p.n), ni_(static_cast<int>(p.n)), buf_(p.n + 2) {
    if constexpr (kClosed) {
      d_ = p.d.data();
      stride_ = n_;
    } else {
      stride_ = n_ + 1;
      padded_.assign(stride_ * stride_, 0.0);
      for (std::size_t r = 0; r < n_; ++r) std::copy_n(p.row(static_cast<int>(r)), n_, padded_.data() + r * stride_);
      d_ = padded_.data();
      buf_.front() = buf_.back() = ni_;
    }
    o_ = buf_.data() + 1;
    std::copy(order.begin(), order.end(), o_);
    refresh_ends();
  }

  void copy_order(std::vector<int>& out) const { out.assign(o_, o_ + n_); }

  // Insertion: take the node at position i out and re-insert it so that it ends at position j (i != j).
  // Its old neighbours a, b are the same either way; the new ones are (j, j + 1) forward, (j - 1, j) backward.
  double insertion_delta(int i, int j) const {
    if (kClosed && rotation(i, j)) return 0.0;
    const int s = i < j;
    const int x = o_[i], a = o_[i - 1], b = o_[i + 1], u = o_[j - 1 + s], v = o_[j + s];
    return c(a, b) - c(a, x) - c(x, b) + c(u, x) + c(x, v) - c(u, v);
  }
  void apply_insertion(int i, int j) {
    if (kClosed && rotation(i, j)) return;
    const int x = o_[i];
    const int step = i < j ? 1 : -1;
    for (int k = i; k != j; k += step) o_[k] = o_[k + step];
    o_[j] = x;
    refresh_ends();
  }

  // Exchange: swap the nodes at positions i < j.
  double exchange_delta(int i, int j) const {
    const int x = o_[i], y = o_[j];
    if (j == i + 1) {
      const int a = o_[i - 1], b = o_[j + 1];
      return c(a, y) + c(y, x) + c(x, b) - c(a, x) - c(x, y) - c(y, b);
    }
    if (kClosed && i == 0 && j == ni_ - 1) {  // adjacent across the wrap: ... a y | x b ...
      const int a = o_[j - 1], b = o_[i + 1];
      return c(a, x) + c(x, y) + c(y, b) - c(a, y) - c(y, x) - c(x, b);
    }
    const int a1 = o_[i - 1], b1 = o_[i + 1], a2 = o_[j - 1], b2 = o_[j + 1];
    return c(a1, y) + c(y, b1) + c(a2, x) + c(x, b2) - c(a1, x) - c(x, b1) - c(a2, y) - c(y, b2);
  }
  void apply_exchange(int i, int j) {
    std::swap(o_[i], o_[j]);
    refresh_ends();
  }

  // Reversal: reverse positions i < j (O(1) on symmetric costs, O(j - i) on asymmetric ones).
  double reversal_delta(int i, int j) const {
    double inside = 0;
    if constexpr (kAsym)
      for (int k = i; k < j; ++k) inside += c(o_[k + 1], o_[k]) - c(o_[k], o_[k + 1]);
    if (kClosed && i == 0 && j == ni_ - 1) {  // the whole cycle, traversed backwards
      if constexpr (kAsym) inside += c(o_[0], o_[j]) - c(o_[j], o_[0]);
      return inside;
    }
    const int a = o_[i - 1], b = o_[j + 1], x = o_[i], y = o_[j];
    return c(a, y) + c(x, b) - c(a, x) - c(y, b) + inside;
  }
  void apply_reversal(int i, int j) {
    std::reverse(o_ + i, o_ + j + 1);
    refresh_ends();
  }

 private:
  /// Moving the first node to the end of a closed tour (or back) only rotates it.
  bool rotation(int i, int j) const { return (i + j == ni_ - 1) & ((i == 0) | (j == 0)); }
  void refresh_ends() {
    if constexpr (kClosed) {
      o_[-1] = o_[ni_ - 1];
      o_[ni_] = o_[0];
    }
  }
  double c(int u, int v) const { return d_[static_cast<std::size_t>(u) * stride_ + static_cast<std::size_t>(v)]; }

  const double* d_ = nullptr;
  std::size_t n_, stride_ = 0;
  int ni_;
  std::vector<double> padded_;  // open paths only
  std::vector<int> buf_;        // o_[-1], the route o_[0..n-1], o_[n]
  int* o_ = nullptr;
};

struct AnnealOutcome {
  std::vector<int> best;
  double best_cost = 0;
  long steps = 0, best_step = 0;
  std::uint64_t accepted = 0;
  double tracking_error = 0;
  bool stagnated = false;
  bool cancelled = false;
};

template <bool Closed, bool Asym>
AnnealOutcome anneal(const SequencingProblem& p, const SaOptions& o, const Budget& budget, Progress& progress,
                     Rng& rng) {
  // Without any budget limit the per-move budget check is skipped and evaluations are counted per temperature.
  // A cancel flag alone is read once per temperature, keeping the per-move loop free of budget checks.
  const bool limited = budget.max_evaluations > 0 || budget.max_time_s > 0 ||
                       budget.target_cost > -std::numeric_limits<double>::infinity();
  const RouteFrame f = route_frame(p);
  AnnealOutcome out;
  out.best = random_route(p, rng);  // Zhang 4.2 step (1): a random initial solution
  AnnealedRoute<Closed, Asym> route(p, out.best);
  double cur = route_cost(p, out.best);
  progress.count();
  out.best_cost = cur;
  progress.improved(cur);
  const double eps = 1e-12 * std::max(1.0, std::abs(cur));

  const double wsum = o.p_insertion + o.p_exchange + o.p_reversal;
  // The move kind is drawn as r / 2^32 < cut, decided on the integer r < ceil(cut 2^32) (the same test,
  // settled before the draw reaches the floating-point unit).
  const auto threshold = [](double cut) { return static_cast<std::uint64_t>(std::ceil(std::ldexp(cut, 32))); };
  const std::uint64_t cut_insertion = threshold(o.p_insertion / wsum);
  const std::uint64_t cut_exchange = threshold((o.p_insertion + o.p_exchange) / wsum);
  const int lo = f.lo;
  const auto m = static_cast<std::uint32_t>(std::max(0, f.movable()));
  const bool can_move = m >= 2 && !(f.closed && f.n < 3);

  bool stopped = false;
  for (double T = o.Ts; can_move && !stopped && T >= o.Tf; T *= o.alpha) {  // Zhang step (5): T <- alpha T
    if (budget.cancel && budget.cancel->load(std::memory_order_relaxed)) {
      out.cancelled = true;
      break;
    }
    if (o.stagnation > 0 && out.steps - out.best_step >= o.stagnation) {
      out.stagnated = true;  // K temperatures in a row without a better best
      break;
    }
    ++out.steps;
    const double inv_T = 1.0 / T;
    if (!limited) progress.count(static_cast<std::uint64_t>(o.M));
    for (int it = 0; it < o.M; ++it) {  // Zhang step (4): M perturbations per temperature
      if (limited) {
        if (progress.should_stop()) {
          stopped = true;
          break;
        }
        progress.count();
      }
      const std::uint64_t r = rng.next_u32();
      int i = lo + static_cast<int>(draw_below(rng, m));
      int j = lo + static_cast<int>(draw_below(rng, m - 1));
      if (j >= i) ++j;
      int kind = 0;
      double delta = 0;
      if (r < cut_insertion) {
        delta = route.insertion_delta(i, j);
      } else {
        const int swap = -static_cast<int>(j < i);  // order i < j without a branch
        const int diff = (i ^ j) & swap;
        i ^= diff;
        j ^= diff;
        kind = r < cut_exchange ? 1 : 2;
        delta = kind == 1 ? route.exchange_delta(i, j) : route.reversal_delta(i, j);
      }
      // Zhang step (3): Metropolis acceptance
      if (!metropolis(draw_unit(rng), delta * inv_T)) continue;
      if (kind == 0) route.apply_insertion(i, j);
      else if (kind == 1) route.apply_exchange(i, j);
      else route.apply_reversal(i, j);
      cur += delta;
      ++out.accepted;
      if (cur < out.best_cost - eps) {
        route.copy_order(out.best);
        out.best_cost = cur;
        out.best_step = out.steps;
        progress.improved(cur);
      }
    }
  }
  std::vector<int> last;
  route.copy_order(last);
  out.tracking_error = std::abs(cur - route_cost(p, last));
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
  if (a.cancelled) res.termination = Termination::Cancelled;
  res.metrics["best_step"] = static_cast<double>(a.best_step);
  res.metrics["temperature_steps"] = static_cast<double>(a.steps);
  res.metrics["stagnated"] = a.stagnated ? 1.0 : 0.0;
  res.metrics["accepted_moves"] = static_cast<double>(a.accepted);
  res.metrics["sa_cost"] = sa_cost;
  res.metrics["tracking_error"] = a.tracking_error;
  return res;
}

}  // namespace pickopt::solvers
