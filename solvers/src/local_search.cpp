// 2-opt and Or-opt local search on an array route with neighbour lists and don't-look bits (a FIFO of
// nodes whose surroundings changed), and an iterated local search with double-bridge kicks.
// Every move is evaluated by its exact cost change; on asymmetric costs a reversal also re-costs the
// reversed segment's own edges, in O(1) from prefix sums of the forward and backward edge costs
// (refreshed in O(n) after each applied move, which is rare compared with evaluations).
#include "pickopt/solvers/local_search.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <stdexcept>

#include "pickopt/solvers/detail/bounds_detail.hpp"
#include "pickopt/solvers/heuristics.hpp"

namespace pickopt::solvers {

RouteFrame route_frame(const SequencingProblem& p) {
  RouteFrame f;
  f.n = static_cast<int>(p.n);
  f.closed = p.closed();
  f.lo = (!f.closed && p.start >= 0) ? 1 : 0;
  f.hi = (p.end == EndRule::Fixed) ? f.n - 2 : f.n - 1;
  return f;
}

std::vector<int> random_route(const SequencingProblem& p, Rng& rng) {
  const int n = static_cast<int>(p.n);
  const int first = p.start;
  const int last = p.end == EndRule::Fixed ? p.end_node : -1;
  std::vector<int> free_nodes;
  for (int v = 0; v < n; ++v)
    if (v != first && v != last) free_nodes.push_back(v);
  for (std::size_t k = free_nodes.size(); k > 1; --k)  // Fisher–Yates
    std::swap(free_nodes[k - 1], free_nodes[rng.below(static_cast<std::uint32_t>(k))]);
  std::vector<int> order;
  order.reserve(p.n);
  if (first >= 0) order.push_back(first);
  order.insert(order.end(), free_nodes.begin(), free_nodes.end());
  if (last >= 0 && last != first) order.push_back(last);
  return order;
}

std::vector<int> nearest_neighbour_route(const SequencingProblem& p, int first) {
  const int n = static_cast<int>(p.n);
  const int last = (p.end == EndRule::Fixed && p.end_node != first) ? p.end_node : -1;
  std::vector<int> rest;
  for (int v = 0; v < n; ++v)
    if (v != first && v != last) rest.push_back(v);
  std::vector<int> order{first};
  order.reserve(p.n);
  int cur = first;
  while (!rest.empty()) {
    const double* row = p.row(cur);
    std::size_t best = 0;
    for (std::size_t k = 1; k < rest.size(); ++k)
      if (row[rest[k]] < row[rest[best]]) best = k;
    cur = rest[best];
    order.push_back(cur);
    rest[best] = rest.back();
    rest.pop_back();
  }
  if (last >= 0) order.push_back(last);
  return order;
}

std::vector<int> possible_first_nodes(const SequencingProblem& p) {
  if (!p.closed() && p.start >= 0) return {p.start};
  std::vector<int> out;
  for (int v = 0; v < static_cast<int>(p.n); ++v)
    if (!(p.end == EndRule::Fixed && v == p.end_node && p.n > 1)) out.push_back(v);
  return out;
}

void normalise_route(const SequencingProblem& p, std::vector<int>& order) {
  if (!p.closed() || p.start < 0) return;
  const auto it = std::find(order.begin(), order.end(), p.start);
  if (it != order.end()) std::rotate(order.begin(), it, order.end());
}

std::vector<std::vector<int>> neighbour_lists(const SequencingProblem& p, int k) {
  return nearest_candidates(
      static_cast<int>(p.n), k, [&](int i, int j) { return p.c(i, j) + p.c(j, i); }, [](int, int) { return true; });
}

namespace {

constexpr int kNone = -1;  // the missing neighbour beyond a free end of an open path

/// Lin-Kernighan moves need symmetric costs (a flip re-costs nothing) and a closed tour (no path ends).
bool lk_applies(const SequencingProblem& p, const LocalSearchConfig& cfg) {
  return cfg.moves != LocalSearchMoves::OrOpt && cfg.lk_depth > 1 && p.symmetric && p.closed() && p.n >= 8;
}

class RouteSearch {
 public:
  RouteSearch(const SequencingProblem& p, std::vector<int>& order, const LocalSearchConfig& cfg, Progress& progress)
      : p_(p),
        d_(p.d.data()),
        n_(static_cast<int>(p.n)),
        f_(route_frame(p)),
        ord_(order),
        pos_(p.n),
        asym_(!p.symmetric),
        two_opt_(cfg.moves != LocalSearchMoves::OrOpt),
        or_opt_(cfg.moves != LocalSearchMoves::TwoOpt),
        lk_depth_(lk_applies(p, cfg) ? cfg.lk_depth : 1),
        swap_(cfg.segment_swap && lk_depth_ == 1),  // LK on: Or-3opt would undo the kicks (the same move)
        kick_segment_(std::max(1, cfg.kick_segment)),
        nb_(neighbour_lists(p, cfg.neighbours)),
        queued_(p.n, 0),
        progress_(progress) {
    if (asym_) {
      fwd_.assign(p.n, 0.0);
      bwd_.assign(p.n, 0.0);
    }
    rebuild();
    eps_ = 1e-10 * std::max(1.0, std::abs(cost_));
  }

  double cost() const { return cost_; }
  /// Or-opt's neighbour-list gain criterion (a heuristic cut: it can miss improving moves), for the kick phase
  /// only, so the first local optimum is exact with respect to the moves and the lists.
  void set_pruning(bool on) { prune_ = on; }
  bool segment_swap() const { return swap_; }
  double eps() const { return eps_; }
  const RouteFrame& frame() const { return f_; }

  void push_all() {
    for (int v : ord_) push(v);
  }

  /// Process the queue until no queued node yields an improving move (or the budget runs out).
  void run() {
    while (!queue_.empty()) {
      if (progress_.should_stop()) return;
      const int a = queue_.front();
      queue_.pop_front();
      queued_[static_cast<std::size_t>(a)] = 0;
      // LK's breadth limit can miss a 2-opt move, so plain 2-opt still runs after it: local optima stay
      // 2-opt optimal (with complete lists: exactly, which the tests check)
      bool improved = (lk_depth_ > 1 && try_lk(a)) || (two_opt_ && try_two_opt(a));
      if (!improved && or_opt_) improved = try_or_opt(a);
      if (!improved && swap_) improved = try_segment_swap(a);
      if (improved) push(a);
    }
  }

  /// Rotate a closed tour by r positions (the cycle and its cost are unchanged).
  void rotate_by(int r) {
    if (!f_.closed || n_ < 2) return;
    std::rotate(ord_.begin(), ord_.begin() + (r % n_), ord_.end());
    rebuild_keep_cost();
  }

  /// Replace the route (a previously saved state of cost `cost`).
  void reset(const std::vector<int>& order, double cost) {
    ord_ = order;
    rebuild_keep_cost();
    cost_ = cost;
  }

  /// Double-bridge kick (Martin, Otto & Felten 1991): exchange two consecutive segments B, C of at most
  /// kick_segment nodes inside the movable range, A B C D -> A C B D. False when the range is too short.
  bool kick(Rng& rng) {
    const int lo = f_.closed ? 1 : f_.lo;  // position 0 excluded on a closed tour: the swap is then no rotation
    const int span = f_.hi + 1 - lo;
    if (span < 3) return false;
    const int lb = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(std::min(kick_segment_, span - 1))));
    const int lc = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(std::min(kick_segment_, span - lb))));
    const int x = lo + static_cast<int>(rng.below(static_cast<std::uint32_t>(span - lb - lc + 1)));
    const int y = x + lb, z = y + lc;
    const int a = at(x - 1), b1 = ord_[x], bl = ord_[y - 1], c1 = ord_[y], cl = ord_[z - 1], dd = at(z);
    const double delta = w(a, c1) + w(cl, b1) + w(bl, dd) - w(a, b1) - w(bl, c1) - w(cl, dd);
    progress_.count();
    std::rotate(ord_.begin() + x, ord_.begin() + y, ord_.begin() + z);
    reindex(x, z - 1);
    cost_ += delta;
    for (int v : {a, b1, bl, c1, cl, dd}) push(v);
    return true;
  }

 private:
  double c(int u, int v) const { return d_[static_cast<std::size_t>(u) * p_.n + static_cast<std::size_t>(v)]; }
  double w(int u, int v) const { return (u < 0 || v < 0) ? 0.0 : c(u, v); }
  /// Node at position k, wrapping on a closed tour, kNone beyond the ends of an open path.
  int at(int k) const {
    if (k < 0) return f_.closed ? ord_[static_cast<std::size_t>(n_ - 1)] : kNone;
    if (k >= n_) return f_.closed ? ord_[0] : kNone;
    return ord_[static_cast<std::size_t>(k)];
  }
  void push(int v) {
    if (v < 0 || queued_[static_cast<std::size_t>(v)]) return;
    queued_[static_cast<std::size_t>(v)] = 1;
    queue_.push_back(v);
  }
  void rebuild() {
    rebuild_keep_cost();
    cost_ = route_cost(p_, ord_);
  }
  void rebuild_keep_cost() {
    for (int k = 0; k < n_; ++k) pos_[static_cast<std::size_t>(ord_[static_cast<std::size_t>(k)])] = k;
    refresh_prefix(1);
  }
  void reindex(int from, int to) {
    for (int k = from; k <= to; ++k) pos_[static_cast<std::size_t>(ord_[static_cast<std::size_t>(k)])] = k;
    refresh_prefix(std::max(1, from));
  }
  /// fwd_[k] = sum of d(ord[t], ord[t+1]) for t < k; bwd_ the same edges traversed backwards.
  void refresh_prefix(int from) {
    if (!asym_) return;
    for (int k = std::max(1, from); k < n_; ++k) {
      const int u = ord_[static_cast<std::size_t>(k - 1)], v = ord_[static_cast<std::size_t>(k)];
      fwd_[static_cast<std::size_t>(k)] = fwd_[static_cast<std::size_t>(k - 1)] + c(u, v);
      bwd_[static_cast<std::size_t>(k)] = bwd_[static_cast<std::size_t>(k - 1)] + c(v, u);
    }
  }
  /// Cost change of the edges inside positions [i, j] when they are traversed backwards (0 if symmetric).
  double internal(int i, int j) const {
    if (!asym_) return 0.0;
    const auto I = static_cast<std::size_t>(i), J = static_cast<std::size_t>(j);
    return (bwd_[J] - bwd_[I]) - (fwd_[J] - fwd_[I]);
  }

  // ---- 2-opt: reverse positions [s, e] --------------------------------------------------------------
  bool reversal_valid(int s, int e) const {
    return s >= f_.lo && e <= f_.hi && s < e && !(f_.closed && s == 0 && e == n_ - 1);
  }
  double reversal_delta(int s, int e) const {
    const int a = at(s - 1), b = at(e + 1), x = ord_[static_cast<std::size_t>(s)], y = ord_[static_cast<std::size_t>(e)];
    return w(a, y) + w(x, b) - w(a, x) - w(y, b) + internal(s, e);
  }
  bool try_two_opt(int a) {
    const int i = pos_[static_cast<std::size_t>(a)];
    double best = -eps_;
    int bs = -1, be = -1;
    auto consider = [&](int s, int e) {
      if (!reversal_valid(s, e)) return;
      progress_.count();
      const double delta = reversal_delta(s, e);
      if (delta < best) {
        best = delta;
        bs = s;
        be = e;
      }
    };
    auto pair_with = [&](int cnode) {
      const int j = pos_[static_cast<std::size_t>(cnode)];
      if (i < j) {  // new edge a -> c by reversing (i, j] or [i, j)
        consider(i + 1, j);
        consider(i, j - 1);
      } else if (j < i) {
        consider(j + 1, i);
        consider(j, i - 1);
      }
    };
    for (int cnode : nb_[static_cast<std::size_t>(a)]) pair_with(cnode);
    if (!f_.closed && f_.lo == 0) pair_with(ord_.front());  // a free start can move to the front
    if (!f_.closed && f_.hi == n_ - 1) pair_with(ord_.back());  // a free end likewise
    if (asym_ && f_.lo == 0 && f_.hi == n_ - 1 && (i == 0 || i == n_ - 1)) consider(0, n_ - 1);  // whole path backwards
    if (bs < 0) return false;
    for (int v : {at(bs - 1), ord_[static_cast<std::size_t>(bs)], ord_[static_cast<std::size_t>(be)], at(be + 1)}) push(v);
    std::reverse(ord_.begin() + bs, ord_.begin() + be + 1);
    reindex(bs, be);
    cost_ += best;
    return true;
  }

  // ---- Or-opt: move segment [s, e] (1..3 nodes) into gap g (between positions g-1 and g) -------------
  bool try_or_opt(int a) {
    const int i0 = pos_[static_cast<std::size_t>(a)];
    double best = -eps_;
    int bs = -1, be = -1, bg = -1;
    bool brev = false;
    for (int len = 1; len <= 3; ++len) {
      if (f_.closed && n_ - len < 2) break;
      for (int variant = 0; variant < (len == 1 ? 1 : 2); ++variant) {
        const int s = variant == 0 ? i0 : i0 - len + 1, e = s + len - 1;
        if (s < f_.lo || e > f_.hi) continue;
        const int s1 = ord_[static_cast<std::size_t>(s)], sl = ord_[static_cast<std::size_t>(e)];
        const int pa = at(s - 1), pb = at(e + 1);
        const double removal = w(pa, pb) - w(pa, s1) - w(sl, pb);
        const double rev_inside = internal(s, e);
        auto consider_gap = [&](int g) {
          if (f_.closed && g == 0) g = n_;  // the same edge, ord[n-1] -> ord[0]
          if (g < f_.lo || g > f_.hi + 1 || (g >= s && g <= e + 1)) return;
          if (f_.closed && g == n_ && s == 0) return;
          const int u = at(g - 1), v = at(g);
          const double base = removal - w(u, v);
          progress_.count();
          const double fwd = base + w(u, s1) + w(sl, v);
          if (fwd < best) {
            best = fwd;
            bs = s, be = e, bg = g, brev = false;
          }
          if (len > 1) {
            progress_.count();
            const double rev = base + w(u, sl) + w(s1, v) + rev_inside;
            if (rev < best) {
              best = rev;
              bs = s, be = e, bg = g, brev = true;
            }
          }
        };
        for (int end_node : {s1, sl}) {
          for (int cnode : nb_[static_cast<std::size_t>(end_node)]) {
            // gain criterion: the new edge at the segment's end must cost less than the removal saves
            // (lists are sorted by cost when symmetric, so no later neighbour qualifies)
            if (prune_ && std::min(c(end_node, cnode), c(cnode, end_node)) >= -removal - eps_) {
              if (asym_) continue;
              break;
            }
            const int pc = pos_[static_cast<std::size_t>(cnode)];
            if (pc >= s && pc <= e) continue;
            consider_gap(pc);
            consider_gap(pc + 1);
          }
          if (len == 1) break;
        }
        if (!f_.closed && f_.lo == 0) consider_gap(0);
        if (!f_.closed && f_.hi == n_ - 1) consider_gap(n_);
      }
    }
    if (bs < 0) return false;
    for (int v : {at(bs - 1), at(be + 1), at(bg - 1), at(bg), ord_[static_cast<std::size_t>(bs)],
                  ord_[static_cast<std::size_t>(be)]})
      push(v);
    const int len = be - bs + 1;
    int ns = 0, from = 0, to = 0;
    if (bg > be + 1) {
      std::rotate(ord_.begin() + bs, ord_.begin() + be + 1, ord_.begin() + bg);
      ns = bg - len, from = bs, to = bg - 1;
    } else {
      std::rotate(ord_.begin() + bg, ord_.begin() + bs, ord_.begin() + be + 1);
      ns = bg, from = bg, to = be;
    }
    if (brev) std::reverse(ord_.begin() + ns, ord_.begin() + ns + len);
    reindex(from, to);
    cost_ += best;
    return true;
  }

  // ---- Lin-Kernighan moves (Lin & Kernighan 1973), symmetric closed tours -------------------------------
  // The flip-based form of Applegate, Bixby, Chvatal & Cook (2006, ch. 15): remove t1-t2, then repeatedly
  // add t2i-t(2i+1) (a neighbour of the path end) and remove t(2i+1)-t(2i+2), which is one segment reversal
  // of the array; the tour always closes with t1-t(2i+2). Breadth 5 / 3 at the first two levels, then the
  // best candidate only, up to lk_depth flips; an edge added in the move is never removed. The best closing
  // gain over all levels is kept (level 1 alone is a 2-opt move). Gains use the costs' own symmetry.
  int nxt(int v, int dir) const {
    const int k = pos_[static_cast<std::size_t>(v)] + dir;
    return ord_[static_cast<std::size_t>((k + n_) % n_)];
  }
  /// Reverse the path from u to v (following dir) as a cyclic array range; reverses the complement instead
  /// when that is shorter (the same cycle, opposite orientation: dir flips).
  void lk_flip(int u, int v, int& dir) {
    int l = pos_[static_cast<std::size_t>(u)], r = pos_[static_cast<std::size_t>(v)];
    if (dir < 0) std::swap(l, r);
    int len = (r - l + n_) % n_ + 1;
    if (2 * len > n_) {
      l = (r + 1) % n_;
      len = n_ - len;
      dir = -dir;
    }
    cyclic_reverse(l, len);
    flips_.push_back({l, len});
  }
  void cyclic_reverse(int l, int len) {
    for (int a = l, b = (l + len - 1) % n_, k = 0; k < len / 2; ++k) {
      std::swap(ord_[static_cast<std::size_t>(a)], ord_[static_cast<std::size_t>(b)]);
      pos_[static_cast<std::size_t>(ord_[static_cast<std::size_t>(a)])] = a;
      pos_[static_cast<std::size_t>(ord_[static_cast<std::size_t>(b)])] = b;
      a = a + 1 == n_ ? 0 : a + 1;
      b = b == 0 ? n_ - 1 : b - 1;
    }
  }
  void undo_flips(std::size_t keep) {
    while (flips_.size() > keep) {
      cyclic_reverse(flips_.back().from, flips_.back().len);
      flips_.pop_back();
    }
  }
  bool is_added(int u, int v) const {
    for (const auto& [x, y] : added_)
      if ((x == u && y == v) || (x == v && y == u)) return true;
    return false;
  }
  struct LkBest {
    double gain = 0;
    std::size_t flips = 0;
  };
  /// One level: the path end is t2 = nxt(t1, dir), g the gain so far without the closing edge.
  void lk_step(int t1, int dir, double g, int level, LkBest& best) {
    const int t2 = nxt(t1, dir);
    const int breadth = level == 1 ? 5 : level == 2 ? 3 : 1;
    struct Cand {
      int t3, t4;
      double score;
    };
    Cand cand[5];
    int nc = 0;
    for (int t3 : nb_[static_cast<std::size_t>(t2)]) {
      const double g1 = g - c(t2, t3);
      if (g1 <= eps_) break;  // neighbour lists are sorted by cost
      if (t3 == t1 || t3 == nxt(t2, dir)) continue;
      const int t4 = nxt(t3, -dir);  // the path neighbour of t3 towards t2
      if (is_added(t3, t4)) continue;
      progress_.count();
      const Cand cd{t3, t4, c(t3, t4) - c(t2, t3)};
      int k = nc < breadth ? nc++ : breadth;  // insertion into the top `breadth` by score
      if (k == breadth) {
        if (cd.score <= cand[breadth - 1].score) continue;
        k = breadth - 1;
      }
      while (k > 0 && cand[k - 1].score < cd.score) {
        cand[k] = cand[k - 1];
        --k;
      }
      cand[k] = cd;
    }
    for (int k = 0; k < nc; ++k) {
      const auto [t3, t4, score] = cand[k];
      if (level >= lk_depth_) {  // the last level: the closing gain needs no flip unless it is kept
        const double close = g + score - c(t4, t1);
        if (close > best.gain && close > eps_) {
          int d = dir;
          lk_flip(t2, t4, d);
          best.gain = close;
          best.flips = flips_.size();
          touched_.insert(touched_.end(), {t2, t3, t4});
          return;
        }
        continue;
      }
      const std::size_t mark = flips_.size();
      int d = dir;
      lk_flip(t2, t4, d);  // the tour now holds t2-t3 and closes with t1-t4
      added_.emplace_back(t2, t3);
      const double g2 = g + score;
      const double close = g2 - c(t4, t1);
      if (close > best.gain) {
        best.gain = close;
        best.flips = flips_.size();
      }
      if (!progress_.should_stop()) lk_step(t1, d, g2, level + 1, best);
      added_.pop_back();
      if (best.gain > eps_) {
        touched_.insert(touched_.end(), {t2, t3, t4});
        return;  // an improvement was found at this level or deeper: keep its flips
      }
      undo_flips(mark);
    }
  }
  bool try_lk(int t1) {
    for (int dir : {1, -1}) {
      LkBest best;
      flips_.clear();
      touched_.clear();
      added_.clear();
      lk_step(t1, dir, c(t1, nxt(t1, dir)), 1, best);
      if (best.gain > eps_) {
        undo_flips(best.flips);
        cost_ -= best.gain;
        push(t1);
        for (int v : touched_) push(v);
        return true;
      }
      undo_flips(0);
    }
    return false;
  }

  // ---- Or-3opt: exchange two consecutive segments, A B C D -> A C B D (no reversal) ------------------------
  // The one pure 3-opt reconnection that keeps every segment's direction, so its value is exact on asymmetric
  // costs without re-costing; it moves a segment of any length (Or-opt's are 1..3). Searched as a sequential
  // move from a with the Lin-Kernighan gain criterion (Lin & Kernighan 1973): remove a->b1 and add a->c1
  // (c1 a neighbour of a), remove bl->c1 and add bl->dd (dd a neighbour of bl), close with cl->b1 where
  // cl = pred(dd); each partial gain must be positive. Closed tours: positions relative to a, so segments may
  // cross position 0 (the array is rotated before the move is applied).
  bool try_segment_swap(int a) {
    const int i = pos_[static_cast<std::size_t>(a)];
    if (!f_.closed && (i + 1 < f_.lo || i + 1 > f_.hi)) return false;
    if (f_.closed && n_ < 4) return false;
    const int b1 = at(i + 1);
    auto node = [&](int r) { return f_.closed ? ord_[static_cast<std::size_t>((i + r) % n_)] : at(i + r); };
    auto rel = [&](int v) {  // position of v counted from a (closed: cyclic; open: linear, may be <= 0)
      const int d = pos_[static_cast<std::size_t>(v)] - i;
      return f_.closed ? (d + n_) % n_ : d;
    };
    const int last = f_.closed ? n_ : f_.hi + 1 - i;  // D may start at most here (closed: n = back at a)
    const double rem1 = c(a, b1);
    double best = -eps_;
    int by = -1, bz = -1;
    for (int c1 : nb_[static_cast<std::size_t>(a)]) {
      const double g1 = rem1 - c(a, c1);
      if (g1 <= eps_) {  // symmetric lists are sorted by d(a,c): no later c1 gains either
        if (asym_) continue;
        break;
      }
      const int y = rel(c1);
      if (y < 2 || y >= last) continue;
      const int bl = node(y - 1);
      const double g1b = g1 + c(bl, c1);
      auto consider = [&](int z) {  // D starts at relative position z (y < z <= last)
        const int cl = node(z - 1);
        const int dd = node(z);  // closed and z == n: a itself (D empty)
        progress_.count();
        const double delta = -(g1b - w(bl, dd) + w(cl, dd) - c(cl, b1));
        if (delta < best) {
          best = delta;
          by = y;
          bz = z;
        }
      };
      for (int dd : nb_[static_cast<std::size_t>(bl)]) {
        const int z = dd == a && f_.closed ? n_ : rel(dd);
        if (z <= y || z > last) continue;
        consider(z);
      }
      if (!f_.closed && f_.hi == n_ - 1) consider(n_ - i);  // a free end: B goes to the end of the path
    }
    if (by < 0) return false;
    int x = i + 1;
    if (f_.closed && x != 1) {  // make the move linear: a at position 0
      rotate_by(i);
      x = 1;
    }
    const int y = x - 1 + by, z = x - 1 + bz;
    for (int v : {a, ord_[static_cast<std::size_t>(x)], ord_[static_cast<std::size_t>(y - 1)],
                  ord_[static_cast<std::size_t>(y)], ord_[static_cast<std::size_t>(z - 1)], at(z)})
      push(v);
    std::rotate(ord_.begin() + x, ord_.begin() + y, ord_.begin() + z);
    reindex(x, z - 1);
    cost_ += best;
    return true;
  }

  const SequencingProblem& p_;
  const double* d_;
  int n_;
  RouteFrame f_;
  std::vector<int>& ord_;
  std::vector<int> pos_;
  std::vector<double> fwd_, bwd_;
  bool asym_;
  bool two_opt_, or_opt_;
  int lk_depth_;
  bool swap_;
  bool prune_ = false;
  struct Flip {
    int from, len;
  };
  std::vector<Flip> flips_;
  std::vector<int> touched_;
  std::vector<std::pair<int, int>> added_;
  int kick_segment_;
  std::vector<std::vector<int>> nb_;
  std::deque<int> queue_;
  std::vector<char> queued_;
  Progress& progress_;
  double cost_ = 0;
  double eps_ = 0;
};

}  // namespace

namespace {
double improve(const SequencingProblem& p, std::vector<int>& order, const LocalSearchConfig& config,
               Progress& progress, Rng& rng, double reported_offset = 0);
double improve_open_path(const SequencingProblem& p, std::vector<int>& order, const LocalSearchConfig& config,
                         Progress& progress, Rng& rng);
}  // namespace

double local_search(const SequencingProblem& p, std::vector<int>& order, const LocalSearchConfig& config,
                    Progress& progress, Rng& rng) {
  normalise_route(p, order);  // a closed tour may arrive rotated
  if (const std::string why = route_violation(p, order); !why.empty())
    throw std::logic_error("local_search: the initial route is invalid: " + why);
  const bool open_lk = !p.closed() && p.symmetric && p.n >= 8 && config.lk_depth > 1 &&
                       config.moves != LocalSearchMoves::OrOpt && !(p.start >= 0 && p.start == p.end_node);
  const double cost = open_lk ? improve_open_path(p, order, config, progress, rng) : improve(p, order, config, progress, rng);
  normalise_route(p, order);
  return cost;
}

namespace {

/// A symmetric open path as a closed tour through a dummy node D = n (zero cost to every node), so that the
/// Lin-Kernighan moves apply: a fixed start s and a fixed end e become required edges D-s, e-D carrying a bonus
/// -M (M = (n + 1) max cost + 1, more than any tour's cost), so no improving move removes them and the ILS, which
/// only accepts routes at most as costly as its best, keeps them. The tour maps back to the path with its cost.
double improve_open_path(const SequencingProblem& p, std::vector<int>& order, const LocalSearchConfig& config,
                         Progress& progress, Rng& rng) {
  const std::size_t n = p.n, m = n + 1;
  const int dummy = static_cast<int>(n);
  double max_c = 0;
  for (double v : p.d) max_c = std::max(max_c, v);
  const double big = static_cast<double>(m) * max_c + 1;
  SequencingProblem q;
  q.name = p.name;
  q.n = m;
  q.d.assign(m * m, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    std::copy(p.d.begin() + static_cast<std::ptrdiff_t>(i * n), p.d.begin() + static_cast<std::ptrdiff_t>((i + 1) * n),
              q.d.begin() + static_cast<std::ptrdiff_t>(i * m));
  int required = 0;
  for (int v : {p.start, p.end == EndRule::Fixed ? p.end_node : -1})
    if (v >= 0) {
      q.d[static_cast<std::size_t>(v) * m + n] = q.d[n * m + static_cast<std::size_t>(v)] = -big;
      ++required;
    }
  q.symmetric = true;
  q.end = EndRule::Closed;
  const double offset = big * required;  // tour cost + offset = path cost
  std::vector<int> tour = order;
  tour.push_back(dummy);
  improve(q, tour, config, progress, rng, offset);
  // back to a path: the nodes after D in the tour's order, reversed when the fixed start or end asks for it
  const auto at_dummy = std::find(tour.begin(), tour.end(), dummy);
  std::rotate(tour.begin(), at_dummy, tour.end());
  std::vector<int> path(tour.begin() + 1, tour.end());
  if ((p.start >= 0 && path.front() != p.start) || (p.start < 0 && p.end == EndRule::Fixed && path.back() != p.end_node))
    std::reverse(path.begin(), path.end());
  if (!route_violation(p, path).empty()) return improve(p, order, config, progress, rng);  // not expected: see above
  order = std::move(path);
  return route_cost(p, order);
}

double improve(const SequencingProblem& p, std::vector<int>& order, const LocalSearchConfig& config,
               Progress& progress, Rng& rng, double reported_offset) {
  RouteSearch search(p, order, config, progress);
  const RouteFrame f = search.frame();
  if (f.movable() < 2 || (f.closed && f.n < 3)) return search.cost();  // nothing can change
  search.push_all();
  search.run();
  // Don't-look bits are a heuristic filter: a reversal elsewhere flips the orientation of nodes it does not
  // queue, and on asymmetric costs a reversal's value depends on edges far from its ends. So confirm with
  // sweeps over every node until one applies no move, which certifies a local optimum. A closed tour is
  // rotated by half before each sweep and needs two clean sweeps, so that Or-opt segments and reversed arcs
  // crossing position 0 are tried as well.
  const int clean_needed = f.closed ? 2 : 1;
  for (int pass = 0, clean = 0; pass < 1000 && clean < clean_needed && !progress.should_stop(); ++pass) {
    const double before = search.cost();
    search.rotate_by(f.n / 2);
    search.push_all();
    search.run();
    clean = search.cost() < before - search.eps() ? 0 : clean + 1;
  }
  progress.improved(search.cost() + reported_offset);
  if (config.kicks > 0) {
    search.set_pruning(true);
    std::vector<int> best = order;
    double best_cost = search.cost();
    for (int k = 0, since = 0; k < config.kicks && !progress.should_stop(); ++k) {
      if (config.stall > 0 && since >= config.stall) break;
      if (f.closed) search.rotate_by(static_cast<int>(rng.below(static_cast<std::uint32_t>(f.n))));
      if (!search.kick(rng)) break;
      // a kick is itself an Or-3opt move, which that search would simply undo: two kicks then, so that no
      // single improving move restores the route (measured on asymmetric instances of 171 and 300 nodes)
      if (search.segment_swap() && f.n >= 8) {
        if (f.closed) search.rotate_by(static_cast<int>(rng.below(static_cast<std::uint32_t>(f.n))));
        search.kick(rng);
      }
      search.run();
      ++since;
      if (search.cost() <= best_cost + search.eps()) {  // accept equal routes too (plateau moves)
        if (search.cost() < best_cost - search.eps()) progress.improved(search.cost() + reported_offset), since = 0;
        best = order;
        best_cost = search.cost();
      } else {
        search.reset(best, best_cost);
      }
    }
    if (order != best) search.reset(best, best_cost);
    return best_cost;
  }
  return search.cost();
}

}  // namespace

double polish_route(const SequencingProblem& p, std::vector<int>& order, double cost, const std::string& polish,
                    Progress& progress, Rng& rng) {
  LocalSearchConfig cfg;
  if (polish == "none") return cost;
  if (polish == "2opt") cfg.moves = LocalSearchMoves::TwoOpt;
  else if (polish == "oropt") cfg.moves = LocalSearchMoves::OrOpt;
  else if (polish == "ls") cfg.moves = LocalSearchMoves::Both;
  else throw std::logic_error("polish_route: unknown polish " + polish);
  return local_search(p, order, cfg, progress, rng);
}

// ---- the `2opt`, `oropt` and `ls` solvers ------------------------------------------------------------------

const OptionTable<LocalSearchOptions>& LocalSearchOptions::table() {
  static const OptionTable<LocalSearchOptions> t = [] {
    using T = OptionTable<LocalSearchOptions>;
    T tab;
    tab.integer("neighbours", &LocalSearchOptions::neighbours, 1, 1000,
                "candidate list length k (5-10 are the usual values, Johnson & McGeoch 1997)")
        .choice("init", &LocalSearchOptions::init, {"nearest", "random", "assignment"},
                "initial route: nearest neighbour, a random route, or (assignment) the optimal assignment's subtours "
                "patched into one route (Karp 1979) for the first start and nearest neighbour for the others "
                "(measured in auto on 11 generated ATSP of 100-400 nodes, 10 seeds: 0.12 % lower mean cost than "
                "nearest neighbour, lower on 7 of 11; O(n^3))")
        .integer("starts", &LocalSearchOptions::starts, 1, 1000000,
                 "initial routes, best result kept (nearest: distinct start nodes, then random routes)")
        .integer("kicks", &LocalSearchOptions::kicks, -1, 100000000,
                 "double-bridge kicks of iterated local search per start (Lourenco et al. 2003); 0 = plain LS, "
                 "-1 = 10 n (measured: LK stagnates after about 10 n kicks, pr1002 0.35 % in 1 s)")
        .integer("kick_segment", &LocalSearchOptions::kick_segment, 1, 100000,
                 "longest segment a double-bridge kick moves (a local double bridge; measured: 100 beats 10-50)")
.integer("lk_depth", &LocalSearchOptions::lk_depth, 1, 50,
                 "ls only, symmetric closed tours: Lin-Kernighan moves of up to this many flips (1 = plain 2-opt)")
                .integer("or3opt", &LocalSearchOptions::or3opt, 0, 1,
                 "ls only, where Lin-Kernighan does not apply (asymmetric costs, open paths): 1 = also Or-3opt "
                 "moves (exchange two consecutive segments of any length, no reversal)")
        .integer("stall", &LocalSearchOptions::stall, 0, 100000000,
                 "end a start's kicks after this many consecutive kicks without a better route (0 = never)")
        .integer("agree", &LocalSearchOptions::agree, 0, 1,
                 "1 = end the starts once two of them end at the same cost (taken as evidence of the optimum)");
    return tab;
  }();
  return t;
}

namespace {

/// The optimal assignment of the problem's closed-tour form (each node one successor, fixed ends as required arcs)
/// with its subtours patched into one tour (Karp 1979), as a route; empty when patching finds no tour.
std::vector<int> patched_assignment_route(const SequencingProblem& p) {
  if (p.n < 3) return {};
  const ClosedTourForm f = closed_tour_form(p);
  const EdgeStates arcs = initial_states(f);
  const Assignment ap = solve_assignment(f, arcs);
  if (!ap.feasible) return {};
  const std::vector<int> tour = patch(f, arcs, ap.succ);
  if (tour.empty()) return {};
  std::vector<int> route = route_from_tour(f, p, tour);
  return route_violation(p, route).empty() ? route : std::vector<int>{};
}

/// A fixed start of an open path leaves one nearest-neighbour route. Further starts walk nearest neighbours from
/// node v over every node, then rotate the walk to begin at the start and move a fixed end last: distinct near-greedy
/// routes instead of random ones (measured: st70 from node 1 with a free end, two starts with stall 140, seeds 1-3:
/// 0.74-0.85 M moves from the walk, 0.74-0.97 M from a random second route; the same costs).
std::vector<int> rotated_nearest_walk(const SequencingProblem& p, int v) {
  std::vector<int> walk = nearest_neighbour_route(p, v);  // from v, over every node (a fixed end last)
  if (p.start >= 0) std::rotate(walk.begin(), std::find(walk.begin(), walk.end(), p.start), walk.end());
  if (p.end == EndRule::Fixed && p.end_node != p.start) {
    walk.erase(std::find(walk.begin(), walk.end(), p.end_node));
    walk.push_back(p.end_node);
  }
  return walk;
}

}  // namespace

SolverResult solve_local_search(const SequencingProblem& p, const Budget& budget, Rng& rng,
                                const LocalSearchOptions& o, LocalSearchMoves moves) {
  Progress progress(budget);
  const bool ls = moves == LocalSearchMoves::Both;
  const int kicks = o.kicks >= 0 ? o.kicks : static_cast<int>(std::min<std::size_t>(10 * p.n, 100000000));
  const LocalSearchConfig cfg{moves, o.neighbours, kicks, o.kick_segment, ls ? o.lk_depth : 1, ls && o.or3opt == 1, o.stall};
  const std::vector<int> firsts = possible_first_nodes(p);
  const std::size_t nn_starts =
      o.init != "random" ? std::min(firsts.size(), static_cast<std::size_t>(o.starts)) : std::size_t{0};
  // start s: distinct nearest-neighbour starts, then (one possible first node) rotated walks, else random routes
  auto start_route = [&](int s) {
    if (static_cast<std::size_t>(s) < nn_starts)
      return nearest_neighbour_route(p, firsts[static_cast<std::size_t>(s) * firsts.size() / nn_starts]);
    if (o.init != "random" && firsts.size() == 1 && p.n > 2)
      return rotated_nearest_walk(p, static_cast<int>((static_cast<std::size_t>(s) * p.n / static_cast<std::size_t>(o.starts)) % p.n));
    return random_route(p, rng);
  };
  std::vector<int> best;
  double best_cost = 0, first_initial = 0;
  int done = 0;
  for (int s = 0; s < o.starts; ++s) {
    if (s > 0 && progress.should_stop()) break;
    std::vector<int> route;
    if (s == 0 && o.init == "assignment") route = patched_assignment_route(p);  // empty when patching finds none
    if (route.empty()) route = start_route(s);
    progress.count();
    if (s == 0) first_initial = route_cost(p, route);
    const double cost = local_search(p, route, cfg, progress, rng);
    ++done;
    const bool agreed = o.agree == 1 && !best.empty() && std::abs(cost - best_cost) <= 1e-9 * std::max(1.0, std::abs(cost));
    if (best.empty() || cost < best_cost) {
      best = std::move(route);
      best_cost = cost;
      progress.improved(cost);
    }
    if (agreed) break;
  }
  normalise_route(p, best);
  SolverResult r = progress.finish(std::move(best), best_cost);
  r.metrics["initial_cost"] = first_initial;
  r.metrics["starts_done"] = done;
  return r;
}

}  // namespace pickopt::solvers
