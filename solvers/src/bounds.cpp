#include "pickopt/solvers/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

#include "pickopt/core/errors.hpp"

namespace pickopt::solvers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t idx(int i, int j, int n) {
  return static_cast<std::size_t>(i) * static_cast<std::size_t>(n) + static_cast<std::size_t>(j);
}
std::size_t uz(int i) { return static_cast<std::size_t>(i); }

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Closed-tour form

ClosedTourForm closed_tour_form(const SequencingProblem& p) {
  ClosedTourForm f;
  const int n = static_cast<int>(p.n);
  f.symmetric = p.symmetric;
  f.integral = p.integral;
  if (p.closed()) {
    f.n = n;
    f.c = p.d;
    return f;
  }
  f.n = n + 1;
  f.dummy = n;
  f.c.assign(uz(f.n) * uz(f.n), 0.0);  // the dummy costs nothing to enter or leave
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) f.c[idx(i, j, f.n)] = p.c(i, j);
  if (p.start >= 0) f.required.emplace_back(f.dummy, p.start);
  if (p.end == EndRule::Fixed) f.required.emplace_back(p.end_node, f.dummy);
  return f;
}

std::vector<int> route_from_tour(const ClosedTourForm& f, const SequencingProblem& p, const std::vector<int>& tour) {
  std::vector<int> t = tour;
  if (f.dummy >= 0) {
    std::rotate(t.begin(), std::find(t.begin(), t.end(), f.dummy), t.end());
    t.erase(t.begin());
    if (f.symmetric) {
      const bool ok = (p.start < 0 || t.front() == p.start) && (p.end != EndRule::Fixed || t.back() == p.end_node);
      if (!ok) std::reverse(t.begin(), t.end());
    }
  } else if (p.start >= 0) {
    std::rotate(t.begin(), std::find(t.begin(), t.end(), p.start), t.end());
  }
  return t;
}

std::vector<int> tour_from_route(const ClosedTourForm& f, const std::vector<int>& route) {
  std::vector<int> t;
  if (f.dummy >= 0) t.push_back(f.dummy);
  t.insert(t.end(), route.begin(), route.end());
  return t;
}

double tour_cost(const ClosedTourForm& f, const std::vector<int>& tour) {
  double sum = 0;
  for (std::size_t k = 0; k < tour.size(); ++k) sum += f.at(tour[k], tour[(k + 1) % tour.size()]);
  return sum;
}

bool has_required(const ClosedTourForm& f, const std::vector<int>& tour) {
  const std::size_t m = tour.size();
  std::vector<int> pos(uz(f.n), -1);
  for (std::size_t k = 0; k < m; ++k) pos[uz(tour[k])] = static_cast<int>(k);
  for (const auto& [a, b] : f.required) {
    const std::size_t pa = uz(pos[uz(a)]);
    const bool forward = tour[(pa + 1) % m] == b;
    const bool backward = tour[(pa + m - 1) % m] == b;
    if (!(forward || (f.symmetric && backward))) return false;
  }
  return true;
}

std::vector<int> enumerate_best_route(const SequencingProblem& p) {
  if (p.n > 8) throw std::logic_error("enumerate_best_route: n > 8");
  std::vector<int> perm(p.n);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<int> best;
  double best_cost = kInf;
  do {
    if (!route_violation(p, perm).empty()) continue;
    const double c = route_cost(p, perm);
    if (c < best_cost) {
      best_cost = c;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

std::vector<int> greedy_route(const SequencingProblem& p) {
  const int n = static_cast<int>(p.n);
  if (n == 1) return {0};
  const int end = p.end == EndRule::Fixed ? p.end_node : -1;
  int cur = p.start >= 0 ? p.start : (end == 0 ? 1 : 0);
  std::vector<char> used(p.n, 0);
  std::vector<int> route{cur};
  used[uz(cur)] = 1;
  if (end >= 0) used[uz(end)] = 1;
  while (static_cast<int>(route.size()) < n - (end >= 0 ? 1 : 0)) {
    int next = -1;
    for (int j = 0; j < n; ++j)
      if (!used[uz(j)] && (next < 0 || p.c(cur, j) < p.c(cur, next))) next = j;
    route.push_back(next);
    used[uz(next)] = 1;
    cur = next;
  }
  if (end >= 0) route.push_back(end);
  return route;
}

// ---------------------------------------------------------------------------------------------------------
// Edge states and their propagation

EdgeStates initial_states(const ClosedTourForm& f) {
  const int n = f.n;
  EdgeStates s(uz(n) * uz(n), kFree);
  for (int i = 0; i < n; ++i) s[idx(i, i, n)] = kExcluded;
  for (const auto& [a, b] : f.required) {
    s[idx(a, b, n)] = kIncluded;
    if (f.symmetric) s[idx(b, a, n)] = kIncluded;
  }
  const bool ok = f.symmetric ? propagate_symmetric(n, s) : propagate_asymmetric(n, s);
  if (!ok) throw std::logic_error("closed-tour form without a feasible tour");
  return s;
}

bool propagate_symmetric(int n, EdgeStates& s) {
  auto set = [&](int i, int j, char v) { s[idx(i, j, n)] = v, s[idx(j, i, n)] = v; };
  std::vector<int> deg(uz(n)), a1(uz(n)), a2(uz(n));
  std::vector<char> seen(uz(n));
  bool changed = true;
  while (changed) {
    changed = false;
    for (int i = 0; i < n; ++i) {  // degree rules: exactly two edges at every node
      int inc = 0, fr = 0;
      for (int j = 0; j < n; ++j) {
        const char v = s[idx(i, j, n)];
        inc += v == kIncluded;
        fr += v == kFree && j != i;
      }
      if (inc > 2 || inc + fr < 2) return false;
      if (fr == 0) continue;
      if (inc == 2 || inc + fr == 2) {
        const char to = inc == 2 ? kExcluded : kIncluded;
        for (int j = 0; j < n; ++j)
          if (j != i && s[idx(i, j, n)] == kFree) set(i, j, to);
        changed = true;
      }
    }
    if (changed) continue;
    std::fill(deg.begin(), deg.end(), 0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (s[idx(i, j, n)] == kIncluded) (deg[uz(i)]++ == 0 ? a1 : a2)[uz(i)] = j;
    std::fill(seen.begin(), seen.end(), 0);
    for (int i = 0; i < n; ++i) {  // subtours: a path of included edges is closed only when it spans all nodes
      if (deg[uz(i)] != 1 || seen[uz(i)]) continue;
      int prev = -1, cur = i, k = 1;
      seen[uz(i)] = 1;
      for (;;) {
        const int next = a1[uz(cur)] != prev ? a1[uz(cur)] : (deg[uz(cur)] == 2 ? a2[uz(cur)] : -1);
        if (next < 0 || (deg[uz(cur)] == 1 && cur != i)) break;
        prev = cur;
        cur = next;
        seen[uz(cur)] = 1;
        ++k;
        if (deg[uz(cur)] == 1) break;
      }
      const char v = s[idx(i, cur, n)];
      if (k == n) {
        if (v == kExcluded) return false;
        if (v == kFree) set(i, cur, kIncluded), changed = true;
      } else if (v == kFree) {
        set(i, cur, kExcluded);
        changed = true;
      }
    }
    for (int i = 0; i < n; ++i) {  // cycles of included edges must be the whole tour
      if (deg[uz(i)] != 2 || seen[uz(i)]) continue;
      int prev = -1, cur = i, k = 0;
      do {
        seen[uz(cur)] = 1;
        const int next = a1[uz(cur)] != prev ? a1[uz(cur)] : a2[uz(cur)];
        prev = cur;
        cur = next;
        ++k;
      } while (cur != i && k <= n);
      if (k < n) return false;
    }
  }
  return true;
}

bool propagate_asymmetric(int n, EdgeStates& s) {
  std::vector<int> succ(uz(n)), pred(uz(n));
  std::vector<char> seen(uz(n));
  bool changed = true;
  while (changed) {
    changed = false;
    for (int side = 0; side < 2; ++side)  // one arc out of (side 0) and into (side 1) every node
      for (int i = 0; i < n; ++i) {
        int inc = 0, fr = 0, last_free = -1;
        for (int j = 0; j < n; ++j) {
          const char v = side == 0 ? s[idx(i, j, n)] : s[idx(j, i, n)];
          inc += v == kIncluded;
          if (v == kFree) ++fr, last_free = j;
        }
        if (inc > 1 || inc + fr < 1) return false;
        if (inc == 1 && fr > 0) {
          for (int j = 0; j < n; ++j) {
            char& v = side == 0 ? s[idx(i, j, n)] : s[idx(j, i, n)];
            if (v == kFree) v = kExcluded;
          }
          changed = true;
        } else if (inc == 0 && fr == 1) {
          (side == 0 ? s[idx(i, last_free, n)] : s[idx(last_free, i, n)]) = kIncluded;
          changed = true;
        }
      }
    if (changed) continue;
    std::fill(succ.begin(), succ.end(), -1);
    std::fill(pred.begin(), pred.end(), -1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (s[idx(i, j, n)] == kIncluded) succ[uz(i)] = j, pred[uz(j)] = i;
    std::fill(seen.begin(), seen.end(), 0);
    for (int h = 0; h < n; ++h) {  // paths of included arcs: close only a path through all nodes
      if (pred[uz(h)] >= 0 || succ[uz(h)] < 0) continue;
      int t = h, k = 1;
      seen[uz(h)] = 1;
      while (succ[uz(t)] >= 0) t = succ[uz(t)], seen[uz(t)] = 1, ++k;
      char& v = s[idx(t, h, n)];
      if (k == n) {
        if (v == kExcluded) return false;
        if (v == kFree) v = kIncluded, changed = true;
      } else if (v == kFree) {
        v = kExcluded;
        changed = true;
      }
    }
    for (int i = 0; i < n; ++i) {
      if (seen[uz(i)] || succ[uz(i)] < 0) continue;
      int cur = i, k = 0;
      do seen[uz(cur)] = 1, cur = succ[uz(cur)], ++k;
      while (cur != i && cur >= 0 && k <= n);
      if (cur == i && k < n) return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------------------
// 1-trees and the Lagrangian ascent (Held & Karp 1970, 1971)

namespace {

/// The usable edges of a state matrix as adjacency lists (after reduced-cost elimination a node keeps only
/// a handful of edges, so the 1-trees of an ascent run on this sparse graph).
struct CandidateGraph {
  std::vector<int> begin;    ///< n + 1 offsets into `to`
  std::vector<int> to;
  std::vector<double> cost;
  std::vector<char> included;
};

CandidateGraph candidate_graph(const ClosedTourForm& f, const EdgeStates& st) {
  const int n = f.n;
  CandidateGraph g;
  g.begin.assign(uz(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    const char* row = st.data() + idx(i, 0, n);
    for (int j = 0; j < n; ++j)
      if (row[j] != kExcluded) {
        g.to.push_back(j);
        g.cost.push_back(f.c[idx(i, j, n)]);
        g.included.push_back(row[j] == kIncluded);
      }
    g.begin[uz(i) + 1] = static_cast<int>(g.to.size());
  }
  return g;
}

/// Prim's algorithm on the candidate graph over the nodes other than the special one (included edges are
/// taken first by a key of -inf), then the special node's two cheapest usable edges, included ones first.
bool one_tree_on(const CandidateGraph& g, int n, int r, const std::vector<double>& pi, OneTree& t) {
  const int root = r == 0 ? 1 : 0;
  t.special = r;
  t.degree.assign(uz(n), 0);
  t.parent.assign(uz(n), -1);
  thread_local std::vector<double> key, parent_cost;
  thread_local std::vector<char> in;
  thread_local std::vector<int> fringe, where;  // nodes with a finite key, not yet in the tree
  key.assign(uz(n), kInf);
  parent_cost.assign(uz(n), 0.0);
  in.assign(uz(n), 0);
  where.assign(uz(n), -1);
  fringe.clear();
  in[uz(r)] = 1;
  in[uz(root)] = 1;
  auto relax = [&](int v) {
    const double pv = pi[uz(v)];
    for (int e = g.begin[uz(v)]; e < g.begin[uz(v) + 1]; ++e) {
      const int u = g.to[uz(e)];
      if (in[uz(u)]) continue;
      const double k = g.included[uz(e)] ? -kInf : g.cost[uz(e)] + pv + pi[uz(u)];
      if (k < key[uz(u)]) {
        if (where[uz(u)] < 0) where[uz(u)] = static_cast<int>(fringe.size()), fringe.push_back(u);
        key[uz(u)] = k;
        t.parent[uz(u)] = v;
        parent_cost[uz(u)] = g.cost[uz(e)];
      }
    }
  };
  double value = 0;
  relax(root);
  for (int step = 0; step < n - 2; ++step) {
    if (fringe.empty()) return false;  // the usable edges do not connect the nodes
    std::size_t best = 0;  // a linear scan of the fringe beats a heap at these sizes (measured)
    for (std::size_t k = 1; k < fringe.size(); ++k)
      if (key[uz(fringe[k])] < key[uz(fringe[best])]) best = k;
    const int v = fringe[best];
    fringe[best] = fringe.back();
    where[uz(fringe[best])] = static_cast<int>(best);
    fringe.pop_back();
    where[uz(v)] = -1;
    in[uz(v)] = 1;
    const int pv = t.parent[uz(v)];
    value += parent_cost[uz(v)] + pi[uz(v)] + pi[uz(pv)];
    ++t.degree[uz(v)];
    ++t.degree[uz(pv)];
    relax(v);
  }
  int pick[2] = {-1, -1};
  double pick_w[2] = {kInf, kInf};
  int forced = 0;
  for (int e = g.begin[uz(r)]; e < g.begin[uz(r) + 1]; ++e)
    if (g.included[uz(e)] && forced < 2) {
      pick[forced] = g.to[uz(e)];
      pick_w[forced] = g.cost[uz(e)] + pi[uz(r)] + pi[uz(g.to[uz(e)])];
      ++forced;
    }
  for (int e = g.begin[uz(r)]; e < g.begin[uz(r) + 1] && forced < 2; ++e) {
    if (g.included[uz(e)]) continue;
    const int u = g.to[uz(e)];
    const double w = g.cost[uz(e)] + pi[uz(r)] + pi[uz(u)];
    if (w < pick_w[1]) {
      if (forced == 0 && w < pick_w[0]) pick[1] = pick[0], pick_w[1] = pick_w[0], pick[0] = u, pick_w[0] = w;
      else pick[1] = u, pick_w[1] = w;
    }
  }
  if (pick[0] < 0 || pick[1] < 0) return false;
  t.s1 = pick[0];
  t.s2 = pick[1];
  value += pick_w[0] + pick_w[1];
  t.degree[uz(r)] = 2;
  ++t.degree[uz(t.s1)];
  ++t.degree[uz(t.s2)];
  for (int i = 0; i < n; ++i) value -= 2 * pi[uz(i)];
  t.value = value;
  return true;
}

int special_node(const ClosedTourForm& f) { return f.dummy >= 0 ? f.dummy : 0; }

}  // namespace

bool min_one_tree(const ClosedTourForm& f, const EdgeStates& st, const std::vector<double>& pi, OneTree& t) {
  return one_tree_on(candidate_graph(f, st), f.n, special_node(f), pi, t);
}

std::vector<int> one_tree_tour(const OneTree& t) {
  const int n = static_cast<int>(t.degree.size());
  for (int d : t.degree)
    if (d != 2) return {};
  std::vector<int> a1(uz(n), -1), a2(uz(n), -1);
  auto link = [&](int i, int j) {
    (a1[uz(i)] < 0 ? a1 : a2)[uz(i)] = j;
    (a1[uz(j)] < 0 ? a1 : a2)[uz(j)] = i;
  };
  for (int v = 0; v < n; ++v)
    if (t.parent[uz(v)] >= 0) link(v, t.parent[uz(v)]);
  link(t.special, t.s1);
  link(t.special, t.s2);
  std::vector<int> tour;
  int prev = -1, cur = t.special;
  do {
    tour.push_back(cur);
    const int next = a1[uz(cur)] != prev ? a1[uz(cur)] : a2[uz(cur)];
    prev = cur;
    cur = next;
  } while (cur != t.special && static_cast<int>(tour.size()) <= n);
  return static_cast<int>(tour.size()) == n ? tour : std::vector<int>{};
}

AscentResult lagrangian_ascent(const ClosedTourForm& f, const EdgeStates& st, std::vector<double> pi, double upper,
                               double prune_at, const AscentSettings& cfg, Progress* progress) {
  const int n = f.n;
  AscentResult res;
  res.bound = -kInf;
  res.pi = pi;
  std::vector<double> g_prev(uz(n), 0.0);
  OneTree tree;
  const CandidateGraph graph = candidate_graph(f, st);
  const int special = special_node(f);
  double lambda = cfg.lambda0;
  int since = 0;
  for (int it = 0; it < cfg.max_iterations; ++it) {
    if (progress && it > 0 && progress->should_stop()) {
      res.status = AscentStatus::Stopped;
      return res;
    }
    if (!one_tree_on(graph, n, special, pi, tree)) {
      res.status = AscentStatus::Infeasible;
      res.bound = kInf;
      return res;
    }
    if (progress) progress->count();
    res.iterations = it + 1;
    const double value = tree.value;
    if (value > res.bound) {
      res.bound = value;
      res.pi = pi;
      res.tree = tree;
      since = 0;
    } else if (++since >= cfg.patience) {
      lambda *= 0.5;
      since = 0;
      if (lambda < cfg.min_lambda) break;
    }
    if (res.bound >= prune_at) {
      res.status = AscentStatus::Pruned;
      return res;
    }
    double norm2 = 0;
    for (int i = 0; i < n; ++i) norm2 += (tree.degree[uz(i)] - 2.0) * (tree.degree[uz(i)] - 2.0);
    if (norm2 == 0) {  // every degree is 2: the 1-tree is a tour satisfying the constraints, so optimal here
      res.status = AscentStatus::Tour;
      res.tour = one_tree_tour(tree);
      res.bound = tour_cost(f, res.tour);
      res.pi = pi;
      res.tree = tree;
      return res;
    }
    const double gap = std::max(upper - value, 1e-9 * std::max(1.0, std::abs(value)));
    const double step = lambda * gap / norm2;  // Held, Wolfe & Crowder (1974) step rule
    for (int i = 0; i < n; ++i) {
      const double g = tree.degree[uz(i)] - 2.0;
      pi[uz(i)] += step * (0.7 * g + 0.3 * g_prev[uz(i)]);  // Volgenant & Jonker (1982) direction
      g_prev[uz(i)] = g;
    }
  }
  res.status = AscentStatus::Open;
  return res;
}

int eliminate_edges(const ClosedTourForm& f, EdgeStates& st, const AscentResult& res, double prune_at) {
  const int n = f.n;
  const OneTree& t = res.tree;
  const int r = t.special;
  const double L = res.bound;
  auto w = [&](int i, int j) { return f.c[idx(i, j, n)] + res.pi[uz(i)] + res.pi[uz(j)]; };
  std::vector<std::vector<int>> adj(uz(n));
  for (int v = 0; v < n; ++v)
    if (t.parent[uz(v)] >= 0) adj[uz(v)].push_back(t.parent[uz(v)]), adj[uz(t.parent[uz(v)])].push_back(v);
  int removed = 0;
  std::vector<double> maxfree(uz(n));
  std::vector<int> stack, from(uz(n));
  for (int a = 0; a < n; ++a) {
    if (a == r) continue;
    // maxfree[b]: the costliest free tree edge on the tree path a..b (the one an edge (a,b) would replace)
    maxfree[uz(a)] = -kInf;
    from[uz(a)] = -1;
    stack.assign(1, a);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int u : adj[uz(v)]) {
        if (u == from[uz(v)]) continue;
        from[uz(u)] = v;
        maxfree[uz(u)] = std::max(maxfree[uz(v)], st[idx(v, u, n)] == kFree ? w(v, u) : -kInf);
        stack.push_back(u);
      }
    }
    for (int b = a + 1; b < n; ++b) {
      if (b == r || st[idx(a, b, n)] != kFree || t.parent[uz(b)] == a || t.parent[uz(a)] == b) continue;
      if (maxfree[uz(b)] > -kInf && L + w(a, b) - maxfree[uz(b)] >= prune_at) {
        st[idx(a, b, n)] = st[idx(b, a, n)] = kExcluded;
        ++removed;
      }
    }
  }
  double mx = -kInf;  // edges at the special node replace its costlier free 1-tree edge
  for (int s : {t.s1, t.s2})
    if (st[idx(r, s, n)] == kFree) mx = std::max(mx, w(r, s));
  if (mx > -kInf)
    for (int u = 0; u < n; ++u) {
      if (u == r || u == t.s1 || u == t.s2 || st[idx(r, u, n)] != kFree) continue;
      if (L + w(r, u) - mx >= prune_at) {
        st[idx(r, u, n)] = st[idx(u, r, n)] = kExcluded;
        ++removed;
      }
    }
  // Fixing: a free tree edge whose cheapest replacement lifts the bound to prune_at is in every improving tour.
  // repl[v] = the cheapest usable non-tree edge whose tree path covers the edge v - parent(v).
  std::vector<int> depth(uz(n), -1);
  std::vector<double> repl(uz(n), kInf);
  for (int v = 0; v < n; ++v) {
    if (v == r || depth[uz(v)] >= 0) continue;
    stack.clear();  // depth by walking up to a node of known depth
    int x = v;
    while (x >= 0 && depth[uz(x)] < 0) stack.push_back(x), x = t.parent[uz(x)];
    int d = x >= 0 ? depth[uz(x)] : -1;
    for (auto it = stack.rbegin(); it != stack.rend(); ++it) depth[uz(*it)] = ++d;
  }
  for (int a = 0; a < n; ++a) {
    if (a == r) continue;
    for (int b = a + 1; b < n; ++b) {
      if (b == r || st[idx(a, b, n)] != kFree || t.parent[uz(b)] == a || t.parent[uz(a)] == b) continue;
      const double wab = w(a, b);
      for (int x = a, y = b; x != y;) {
        if (depth[uz(x)] < depth[uz(y)]) std::swap(x, y);
        repl[uz(x)] = std::min(repl[uz(x)], wab);
        x = t.parent[uz(x)];
      }
    }
  }
  for (int v = 0; v < n; ++v) {
    const int u = v == r ? -1 : t.parent[uz(v)];
    if (u >= 0 && st[idx(v, u, n)] == kFree && L - w(v, u) + repl[uz(v)] >= prune_at) {
      st[idx(v, u, n)] = st[idx(u, v, n)] = kIncluded;
      ++removed;
    }
  }
  double third = kInf;  // the special node's cheapest usable edge outside the 1-tree
  for (int u = 0; u < n; ++u)
    if (u != r && u != t.s1 && u != t.s2 && st[idx(r, u, n)] == kFree) third = std::min(third, w(r, u));
  for (int k : {t.s1, t.s2})
    if (st[idx(r, k, n)] == kFree && L - w(r, k) + third >= prune_at) {
      st[idx(r, k, n)] = st[idx(k, r, n)] = kIncluded;
      ++removed;
    }
  return removed;
}

// ---------------------------------------------------------------------------------------------------------
// Assignment bound (Hungarian algorithm by shortest augmenting paths, Kuhn 1955 / Munkres 1957)

namespace {

/// Augment each 1-based row of `rows` into the matching p (p[col] = row, 1-based, 0 = unmatched) along a shortest
/// augmenting path, updating the 1-based duals u, v; false when no augmenting path avoids the excluded arcs.
bool augment_rows(const ClosedTourForm& f, const EdgeStates& st, const std::vector<int>& rows, std::vector<double>& u,
                  std::vector<double>& v, std::vector<int>& p) {
  const int n = f.n;
  std::vector<double> minv(uz(n) + 1);
  std::vector<int> way(uz(n) + 1, 0);
  std::vector<char> used(uz(n) + 1);
  for (int i : rows) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[uz(j0)] = 1;
      const int i0 = p[uz(j0)];
      double delta = kInf;
      int j1 = -1;
      const double* crow = f.c.data() + idx(i0 - 1, 0, n);
      const char* srow = st.data() + idx(i0 - 1, 0, n);
      for (int j = 1; j <= n; ++j) {
        if (used[uz(j)]) continue;
        if (srow[j - 1] != kExcluded) {
          const double cur = crow[j - 1] - u[uz(i0)] - v[uz(j)];
          if (cur < minv[uz(j)]) minv[uz(j)] = cur, way[uz(j)] = j0;
        }
        if (minv[uz(j)] < delta) delta = minv[uz(j)], j1 = j;
      }
      if (j1 < 0) return false;
      for (int j = 0; j <= n; ++j) {
        if (used[uz(j)]) u[uz(p[uz(j)])] += delta, v[uz(j)] -= delta;
        else minv[uz(j)] -= delta;
      }
      j0 = j1;
    } while (p[uz(j0)] != 0);
    do {
      const int j1 = way[uz(j0)];
      p[uz(j0)] = p[uz(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  return true;
}

/// The complete matching p with its duals (1-based, as augment_rows) as a 0-based Assignment.
Assignment assignment_from(const ClosedTourForm& f, const std::vector<double>& u, const std::vector<double>& v,
                           const std::vector<int>& p) {
  const int n = f.n;
  Assignment a;
  a.feasible = true;
  a.succ.assign(uz(n), -1);
  for (int j = 1; j <= n; ++j) a.succ[uz(p[uz(j)] - 1)] = j - 1;
  for (int i = 0; i < n; ++i) a.value += f.at(i, a.succ[uz(i)]);
  a.u.assign(u.begin() + 1, u.end());
  a.v.assign(v.begin() + 1, v.end());
  return a;
}

}  // namespace

Assignment solve_assignment(const ClosedTourForm& f, const EdgeStates& st) {
  const int n = f.n;
  std::vector<double> u(uz(n) + 1, 0.0), v(uz(n) + 1, 0.0);
  std::vector<int> p(uz(n) + 1, 0);
  std::vector<int> rows(uz(n));
  for (int i = 1; i <= n; ++i) rows[uz(i) - 1] = i;
  // No augmenting path: no assignment avoids the excluded arcs.
  if (!augment_rows(f, st, rows, u, v, p)) return {};
  return assignment_from(f, u, v, p);
}

Assignment reassign(const ClosedTourForm& f, const EdgeStates& st, const Assignment& parent) {
  const int n = f.n;
  std::vector<double> u(uz(n) + 1, 0.0), v(uz(n) + 1, 0.0);
  std::vector<int> p(uz(n) + 1, 0);  // p[col] = row (1-based), 0 = unmatched
  std::vector<int> free_rows;
  for (int i = 0; i < n; ++i) {
    u[uz(i) + 1] = parent.u[uz(i)];
    v[uz(i) + 1] = parent.v[uz(i)];
    const int j = parent.succ[uz(i)];
    if (st[idx(i, j, n)] == kExcluded) free_rows.push_back(i + 1);
    else p[uz(j) + 1] = i + 1;
  }
  if (!augment_rows(f, st, free_rows, u, v, p)) return {};
  return assignment_from(f, u, v, p);
}

std::vector<std::vector<int>> cycles_of(const std::vector<int>& succ) {
  std::vector<std::vector<int>> out;
  std::vector<char> seen(succ.size(), 0);
  for (std::size_t i = 0; i < succ.size(); ++i) {
    if (seen[i]) continue;
    std::vector<int> cyc;
    for (int c = static_cast<int>(i); !seen[uz(c)]; c = succ[uz(c)]) seen[uz(c)] = 1, cyc.push_back(c);
    out.push_back(std::move(cyc));
  }
  return out;
}

SymmetricTransform symmetric_transform(const ClosedTourForm& f, const EdgeStates& arcs) {
  const int n = f.n, m = 2 * n;
  SymmetricTransform t;
  ClosedTourForm& g = t.form;
  g.n = m;
  g.symmetric = true;
  g.integral = f.integral;
  g.c.assign(uz(m) * uz(m), 0.0);
  t.states.assign(uz(m) * uz(m), kExcluded);
  auto set = [&](int a, int b, double c, char v) {
    g.c[idx(a, b, m)] = g.c[idx(b, a, m)] = c;
    t.states[idx(a, b, m)] = t.states[idx(b, a, m)] = v;
  };
  for (int i = 0; i < n; ++i) {
    set(i, n + i, 0.0, kIncluded);
    g.required.emplace_back(i, n + i);
    for (int j = 0; j < n; ++j)
      if (j != i) set(n + i, j, f.at(i, j), arcs[idx(i, j, n)]);  // arc i -> j is edge out(i) - in(j)
  }
  if (!propagate_symmetric(m, t.states)) throw std::logic_error("symmetric transform without a tour");
  return t;
}

std::vector<int> tour_from_transform(int n, const std::vector<int>& tour) {
  std::vector<int> t = tour;
  const std::size_t m = t.size();
  std::size_t k0 = 0;
  while (t[k0] >= n) ++k0;
  if (t[(k0 + 1) % m] != t[k0] + n) std::reverse(t.begin(), t.end());  // walk in(i) -> out(i) -> in(j)
  std::vector<int> out;
  for (int v : t)
    if (v < n) out.push_back(v);
  return out;
}

double prune_threshold(double upper, bool integral) {
  const double tol = 1e-9 * std::max(1.0, std::abs(upper));
  return integral ? upper - 1 + 100 * tol : upper - tol;
}

double certified(double bound, bool integral) {
  if (!std::isfinite(bound)) return bound;
  const double b = bound - 1e-9 * std::max(1.0, std::abs(bound));
  return std::max(0.0, integral ? std::ceil(b) : b);  // costs are never negative (make_problem), nor is a bound
}

// ---------------------------------------------------------------------------------------------------------
// Iterated local search for upper bounds

namespace {

/// Array-based tour with neighbour lists; required edges carry a -M bonus so every move keeps them.
class TourSearch {
 public:
  TourSearch(const ClosedTourForm& f, Progress* progress) : n_(f.n), sym_(f.symmetric), progress_(progress), w_(f.c) {
    double rows = 0;
    for (int i = 0; i < n_; ++i) rows += *std::max_element(w_.begin() + static_cast<std::ptrdiff_t>(idx(i, 0, n_)),
                                                           w_.begin() + static_cast<std::ptrdiff_t>(idx(i + 1, 0, n_)));
    const double big = 2 * rows + 1;  // above any tour's cost
    for (const auto& [a, b] : f.required) {
      w_[idx(a, b, n_)] -= big;
      if (sym_) w_[idx(b, a, n_)] -= big;
    }
    const int k = std::min(n_ - 1, 10);
    out_.resize(uz(n_));
    in_.resize(uz(n_));
    std::vector<int> all(uz(n_));
    std::iota(all.begin(), all.end(), 0);
    for (int a = 0; a < n_; ++a) {
      std::vector<int> c = all;
      c.erase(c.begin() + a);
      auto take = [&](std::vector<int> v, auto cost) {
        std::partial_sort(v.begin(), v.begin() + k, v.end(), [&](int x, int y) { return cost(x) < cost(y); });
        v.resize(uz(k));
        return v;
      };
      out_[uz(a)] = take(c, [&](int j) { return w(a, j); });
      in_[uz(a)] = sym_ ? out_[uz(a)] : take(c, [&](int j) { return w(j, a); });
    }
    queued_.assign(uz(n_), 0);
  }

  void set(const std::vector<int>& t) {
    t_ = t;
    pos_.assign(uz(n_), 0);
    for (int k = 0; k < n_; ++k) pos_[uz(t_[uz(k)])] = k;
  }
  const std::vector<int>& tour() const { return t_; }
  double cost() const {
    double s = 0;
    for (int k = 0; k < n_; ++k) s += w(t_[uz(k)], t_[uz(k + 1 == n_ ? 0 : k + 1)]);
    return s;
  }

  void local_opt_all() {
    for (int v : t_) push(v);
    run();
  }

  /// Segment swap (a double bridge keeping orientation): r0 X Y rest -> r0 Y X rest, inside a window.
  void kick(Rng& rng) {
    const int wmax = std::min(n_ - 1, 50);
    const int i0 = static_cast<int>(rng.below(static_cast<std::uint32_t>(n_)));
    int a = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(wmax)));
    int b = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(wmax)));
    if (a == b) b = a == wmax ? a - 1 : a + 1;
    if (a > b) std::swap(a, b);
    std::vector<int> r(uz(n_));
    for (int k = 0; k < n_; ++k) r[uz(k)] = t_[uz((i0 + k) % n_)];
    std::vector<int> nt;
    nt.reserve(uz(n_));
    nt.push_back(r[0]);
    nt.insert(nt.end(), r.begin() + a + 1, r.begin() + b + 1);
    nt.insert(nt.end(), r.begin() + 1, r.begin() + a + 1);
    nt.insert(nt.end(), r.begin() + b + 1, r.end());
    set(nt);
    for (int v : {r[0], r[1], r[uz(a)], r[uz(a + 1)], r[uz(b)], r[uz(b + 1 == n_ ? 0 : b + 1)]}) push(v);
    run();
  }

 private:
  double w(int i, int j) const { return w_[idx(i, j, n_)]; }
  int succ(int v) const { const int p = pos_[uz(v)] + 1; return t_[uz(p == n_ ? 0 : p)]; }
  int pred(int v) const { const int p = pos_[uz(v)]; return t_[uz(p == 0 ? n_ - 1 : p - 1)]; }
  void push(int v) {
    if (!queued_[uz(v)]) queued_[uz(v)] = 1, queue_.push_back(v);
  }
  void run() {
    while (!queue_.empty()) {
      if (progress_ && progress_->should_stop()) {
        for (int v : queue_) queued_[uz(v)] = 0;
        queue_.clear();
        return;
      }
      const int a = queue_.front();
      queue_.pop_front();
      queued_[uz(a)] = 0;
      if (improve(a)) push(a);
    }
  }
  void count() {
    if (progress_) progress_->count();
  }
  static constexpr double kEps = 1e-10;

  bool improve(int a) { return (sym_ && two_opt(a)) || or_opt(a); }

  bool two_opt(int a) {
    for (int dir = 0; dir < 2; ++dir) {
      const int b = dir == 0 ? succ(a) : pred(a);
      const double dab = w(a, b);
      for (int c : out_[uz(a)]) {
        if (dab - w(a, c) <= kEps) break;
        const int d = dir == 0 ? succ(c) : pred(c);
        if (c == b || d == a) continue;
        count();
        if (dab + w(c, d) - w(a, c) - w(b, d) > kEps) {
          if (dir == 0) reverse(b, c);
          else reverse(a, d);
          for (int v : {a, b, c, d}) push(v);
          return true;
        }
      }
    }
    return false;
  }

  /// Reverse the tour path from u forward to v (or its complement, the same cyclic tour when symmetric).
  void reverse(int u, int v) {
    int i = pos_[uz(u)], j = pos_[uz(v)];
    int len = (j - i + n_) % n_ + 1;
    if (2 * len > n_) {
      i = pos_[uz(v)] + 1 == n_ ? 0 : pos_[uz(v)] + 1;
      j = pos_[uz(u)] == 0 ? n_ - 1 : pos_[uz(u)] - 1;
      len = n_ - len;
    }
    for (int k = 0; k < len / 2; ++k) {
      const int pi = (i + k) % n_, pj = (j - k + n_) % n_;
      std::swap(t_[uz(pi)], t_[uz(pj)]);
      pos_[uz(t_[uz(pi)])] = pi;
      pos_[uz(t_[uz(pj)])] = pj;
    }
  }

  bool or_opt(int a) {
    for (int len = 1; len <= 3 && n_ - len >= 3; ++len)
      for (int side = 0; side < (len == 1 ? 1 : 2); ++side) {
        int s = a, e = a;  // segment s..e (forward), starting (side 0) or ending (side 1) at a
        for (int k = 1; k < len; ++k) (side == 0 ? e : s) = side == 0 ? succ(e) : pred(s);
        const int p = pred(s), nx = succ(e);
        const double gain = w(p, s) + w(e, nx) - w(p, nx);
        if (gain <= kEps) continue;
        auto inseg = [&](int v) { return (pos_[uz(v)] - pos_[uz(s)] + n_) % n_ < len; };
        auto attempt = [&](int x, int y, bool rev) {
          if (inseg(x) || inseg(y)) return false;
          count();
          const double add = rev ? w(x, e) + w(s, y) - w(x, y) : w(x, s) + w(e, y) - w(x, y);
          if (add >= gain - kEps) return false;
          move(s, e, len, x, rev);
          for (int v : {p, s, e, nx, x, y}) push(v);
          return true;
        };
        for (int x : in_[uz(s)])
          if (attempt(x, succ(x), false)) return true;
        for (int y : out_[uz(e)])
          if (attempt(pred(y), y, false)) return true;
        if (sym_) {
          for (int x : out_[uz(e)])
            if (attempt(x, succ(x), true)) return true;
          for (int y : out_[uz(s)])
            if (attempt(pred(y), y, true)) return true;
        }
      }
    return false;
  }

  /// Move the segment s..e (len nodes) to follow x, reversed when `rev`.
  void move(int s, int e, int len, int x, bool rev) {
    std::vector<int> seg;
    for (int v = s, k = 0; k < len; ++k, v = succ(v)) seg.push_back(v);
    if (rev) std::reverse(seg.begin(), seg.end());
    std::vector<int> nt;
    nt.reserve(uz(n_));
    for (int v = succ(e), k = 0; k < n_ - len; ++k, v = succ(v)) {
      nt.push_back(v);
      if (v == x) nt.insert(nt.end(), seg.begin(), seg.end());
    }
    set(nt);
  }

  int n_;
  bool sym_;
  Progress* progress_;
  std::vector<double> w_;
  std::vector<std::vector<int>> out_, in_;
  std::vector<int> t_, pos_;
  std::deque<int> queue_;
  std::vector<char> queued_;
};

}  // namespace

double improve_tour(const ClosedTourForm& f, std::vector<int>& tour, Rng& rng, int kicks, Progress* progress) {
  if (f.n < 5) return tour_cost(f, tour);
  TourSearch ls(f, progress);
  ls.set(tour);
  ls.local_opt_all();
  std::vector<int> best = ls.tour();
  double best_w = ls.cost();
  for (int k = 0; k < kicks && f.n >= 8; ++k) {
    if (progress && progress->should_stop()) break;
    ls.kick(rng);
    const double c = ls.cost();
    if (c <= best_w + 1e-12 * std::max(1.0, std::abs(best_w))) {  // accept equal: walk along plateaus
      best = ls.tour();
      best_w = std::min(best_w, c);
    } else {
      ls.set(best);
    }
  }
  if (has_required(f, best)) tour = best;  // never hand back a tour that lost a required edge
  return tour_cost(f, tour);
}

// ---------------------------------------------------------------------------------------------------------
// lower_bound

namespace {

AscentSettings bound_settings(int n) {
  AscentSettings s;
  s.max_iterations = std::max(200, std::min(30 * n, 4000));  // the cap keeps n = 1000 near a second
  s.patience = std::max(10, std::min(n / 2, s.max_iterations / 20));
  s.lambda0 = 2.0;
  s.min_lambda = 1e-5;
  return s;
}

/// Edges kept for the ascent on a large problem: the usable edges among each node's k cheapest, plus the
/// states' included edges and the incumbent tour's edges (so the candidate graph holds a tour).
EdgeStates candidate_states(const ClosedTourForm& f, const EdgeStates& st, const std::vector<int>& tour, int k) {
  const int n = f.n;
  EdgeStates cand(st.size(), kExcluded);
  std::vector<int> order;
  for (int i = 0; i < n; ++i) {
    order.clear();
    for (int j = 0; j < n; ++j) {
      if (st[idx(i, j, n)] == kIncluded) cand[idx(i, j, n)] = cand[idx(j, i, n)] = kIncluded;
      else if (st[idx(i, j, n)] == kFree) order.push_back(j);
    }
    const std::size_t keep = std::min(order.size(), uz(k));
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                      [&](int a, int b) { return f.at(i, a) < f.at(i, b); });
    for (std::size_t q = 0; q < keep; ++q) cand[idx(i, order[q], n)] = cand[idx(order[q], i, n)] = kFree;
  }
  for (std::size_t q = 0; q < tour.size(); ++q) {
    const int a = tour[q], b = tour[(q + 1) % tour.size()];
    if (st[idx(a, b, n)] == kFree) cand[idx(a, b, n)] = cand[idx(b, a, n)] = kFree;
  }
  return cand;
}

}  // namespace

AscentResult held_karp_ascent(const ClosedTourForm& f, const EdgeStates& st, const std::vector<int>& tour, double upper,
                              double prune_at, const AscentSettings& cfg, Progress* progress) {
  std::vector<double> pi(uz(f.n), 0.0);
  if (f.n <= 100) return lagrangian_ascent(f, st, pi, upper, prune_at, cfg, progress);
  EdgeStates cand = candidate_states(f, st, tour, 10);
  AscentResult best;
  best.status = AscentStatus::Open;
  best.bound = -kInf;
  for (int round = 0; round < 3; ++round) {
    AscentSettings c = cfg;
    if (round > 0) c.lambda0 = 0.5, c.max_iterations = std::max(1, c.max_iterations / 4);
    const AscentResult r = lagrangian_ascent(f, cand, pi, upper, prune_at, c, progress);
    if (r.status == AscentStatus::Infeasible) break;  // candidates too thin: keep what the complete graph gave
    pi = r.pi;
    OneTree full;  // L(pi) on the complete graph: the valid bound
    if (!min_one_tree(f, st, pi, full)) {
      best.status = AscentStatus::Infeasible;
      best.bound = kInf;
      return best;
    }
    if (progress) progress->count();
    if (full.value > best.bound) best.bound = full.value, best.pi = pi, best.tree = full;
    if (const auto t = one_tree_tour(full); !t.empty()) {
      best.status = AscentStatus::Tour;
      best.tour = t;
      best.bound = tour_cost(f, t);
      best.pi = pi;
      best.tree = full;
      return best;
    }
    if (best.bound >= prune_at) {
      best.status = AscentStatus::Pruned;
      return best;
    }
    if (r.status == AscentStatus::Stopped || (progress && progress->should_stop())) {
      best.status = AscentStatus::Stopped;
      return best;
    }
    int added = 0;  // edges of the complete graph's 1-tree join the candidates
    for (int v = 0; v < f.n; ++v) {
      const int u = full.parent[uz(v)];
      if (u >= 0 && cand[idx(u, v, f.n)] == kExcluded) cand[idx(u, v, f.n)] = cand[idx(v, u, f.n)] = kFree, ++added;
    }
    for (int u : {full.s1, full.s2})
      if (cand[idx(full.special, u, f.n)] == kExcluded)
        cand[idx(full.special, u, f.n)] = cand[idx(u, full.special, f.n)] = kFree, ++added;
    if (added == 0) break;
  }
  if (best.bound == -kInf) return lagrangian_ascent(f, st, pi, upper, prune_at, cfg, progress);
  return best;
}

double lower_bound(const SequencingProblem& p, const Budget& budget, std::string* method) {
  if (p.n <= 3) {
    if (method) *method = "exact (enumeration)";
    return route_cost(p, enumerate_best_route(p));
  }
  const ClosedTourForm f = closed_tour_form(p);
  Budget b = budget;
  b.target_cost = -kInf;  // a target cost means nothing to a bound
  if (b.max_time_s <= 0) b.max_time_s = kDefaultBoundTime_s;
  Progress progress(b);
  Rng rng(0x5eed, 0);
  std::vector<int> tour = tour_from_route(f, greedy_route(p));
  const double upper = improve_tour(f, tour, rng, p.n <= 200 ? static_cast<int>(p.n) : 0, &progress);
  if (f.symmetric) {
    const double lb = held_karp_ascent(f, initial_states(f), tour, upper, kInf, bound_settings(f.n), &progress).bound;
    if (method) *method = "held-karp 1-tree (Lagrangian ascent)";
    return std::min(certified(lb, p.integral), upper);
  }
  // Asymmetric: the assignment bound and the 1-tree bound of the symmetric transform (measured: the
  // transform's bound is the stronger on random and on nearly symmetric costs alike; the assignment is cheap).
  const EdgeStates st = initial_states(f);
  const Assignment ap = solve_assignment(f, st);
  double best = ap.value;
  std::string how = "assignment";
  const SymmetricTransform tr = symmetric_transform(f, st);
  std::vector<int> tour2;  // the incumbent in the transform: in(v), out(v), in(next), ...
  for (int v : tour) tour2.push_back(v), tour2.push_back(f.n + v);
  const double transformed =
      held_karp_ascent(tr.form, tr.states, tour2, upper, kInf, bound_settings(tr.form.n), &progress).bound;
  if (transformed > best) best = transformed, how = "held-karp 1-tree of the symmetric 2n-node transform";
  if (method) *method = how;
  return std::min(certified(best, p.integral), upper);
}

}  // namespace pickopt::solvers
