// 1-trees, the Lagrangian ascent (Held & Karp 1970, 1971), reduced-cost elimination and fixing, and the
// candidate-graph ascent for large problems (detail/bounds_detail.hpp).
#include "pickopt/solvers/detail/bounds_detail.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "node_matrix.hpp"
#include "pickopt/solvers/local_search.hpp"

namespace pickopt::solvers {
using namespace node_matrix;  // idx, uz, kInf

// ---------------------------------------------------------------------------------------------------------
// 1-trees and the Lagrangian ascent (Held & Karp 1970, 1971)

namespace {

/// The usable edges of a state matrix as adjacency lists (after reduced-cost elimination a node keeps only
/// a handful of edges, so the 1-trees of an ascent run on this sparse graph).
struct CandidateGraph {
  struct Arc {
    int to;
    bool included;
    double cost;
  };
  std::vector<int> begin;  ///< n + 1 offsets into `arcs`
  std::vector<Arc> arcs;   ///< one array of structs: the relaxation reads all three fields together
};

CandidateGraph candidate_graph(const ClosedTourForm& f, const EdgeStates& st) {
  const int n = f.n;
  CandidateGraph g;
  g.begin.assign(uz(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    const char* row = st.data() + idx(i, 0, n);
    for (int j = 0; j < n; ++j)
      if (row[j] != kExcluded) g.arcs.push_back({j, row[j] == kIncluded, f.c[idx(i, j, n)]});
    g.begin[uz(i) + 1] = static_cast<int>(g.arcs.size());
  }
  return g;
}

/// The special node r's two edges of a 1-tree whose spanning tree over the other nodes weighs `value` (penalised):
/// its included edges first, then its cheapest usable ones; then the Lagrangian value. `arcs(visit)` calls
/// visit(u, cost, included) for every usable edge r-u in increasing u. False when r has fewer than two.
template <class Arcs>
bool finish_one_tree(int n, int r, const std::vector<double>& pi, double value, OneTree& t, Arcs arcs) {
  int pick[2] = {-1, -1};
  double pick_w[2] = {kInf, kInf};
  int forced = 0;
  arcs([&](int u, double c, bool included) {
    if (included && forced < 2) pick[forced] = u, pick_w[forced] = c + pi[uz(r)] + pi[uz(u)], ++forced;
  });
  arcs([&](int u, double c, bool included) {
    if (included || forced >= 2) return;
    const double w = c + pi[uz(r)] + pi[uz(u)];
    if (w < pick_w[1]) {
      if (forced == 0 && w < pick_w[0]) pick[1] = pick[0], pick_w[1] = pick_w[0], pick[0] = u, pick_w[0] = w;
      else pick[1] = u, pick_w[1] = w;
    }
  });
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

/// Prim's algorithm on the candidate graph over the nodes other than the special one (included edges are
/// taken first by a key of -inf), then the special node's two cheapest usable edges, included ones first.
bool one_tree_on(const CandidateGraph& g, int n, int r, const std::vector<double>& pi, OneTree& t) {
  const int root = r == 0 ? 1 : 0;
  t.special = r;
  t.degree.assign(uz(n), 0);
  t.parent.assign(uz(n), -1);
  thread_local std::vector<double> key, parent_cost;  // key -inf: in the tree (or reached by an included edge)
  thread_local std::vector<int> fringe, where;  // nodes with a finite key, not yet in the tree
  thread_local std::vector<double> fringe_key;  // their keys, contiguous for the scan below
  key.assign(uz(n), kInf);
  parent_cost.assign(uz(n), 0.0);
  where.assign(uz(n), -1);
  fringe.clear();
  fringe_key.clear();
  key[uz(r)] = -kInf;
  key[uz(root)] = -kInf;
  auto relax = [&](int v) {
    const double pv = pi[uz(v)];
    const CandidateGraph::Arc* a = g.arcs.data() + g.begin[uz(v)];
    const CandidateGraph::Arc* end = g.arcs.data() + g.begin[uz(v) + 1];
    for (; a != end; ++a) {
      const int u = a->to;
      const double k = a->included ? -kInf : a->cost + pv + pi[uz(u)];
      if (k < key[uz(u)]) {  // never for a node in the tree (key -inf)
        if (where[uz(u)] < 0) where[uz(u)] = static_cast<int>(fringe.size()), fringe.push_back(u), fringe_key.push_back(k);
        else fringe_key[uz(where[uz(u)])] = k;
        key[uz(u)] = k;
        t.parent[uz(u)] = v;
        parent_cost[uz(u)] = a->cost;
      }
    }
  };
  double value = 0;
  relax(root);
  for (int step = 0; step < n - 2; ++step) {
    if (fringe.empty()) return false;  // the usable edges do not connect the nodes
    std::size_t best = 0;  // a linear scan of the fringe beats a heap at these sizes (measured)
    double best_key = fringe_key[0];
    for (std::size_t k = 1; k < fringe_key.size(); ++k)
      if (fringe_key[k] < best_key) best_key = fringe_key[k], best = k;
    const int v = fringe[best];
    fringe[best] = fringe.back();
    fringe_key[best] = fringe_key.back();
    where[uz(fringe[best])] = static_cast<int>(best);
    fringe.pop_back();
    fringe_key.pop_back();
    where[uz(v)] = -1;
    key[uz(v)] = -kInf;
    const int pv = t.parent[uz(v)];
    value += parent_cost[uz(v)] + pi[uz(v)] + pi[uz(pv)];
    ++t.degree[uz(v)];
    ++t.degree[uz(pv)];
    relax(v);
  }
  return finish_one_tree(n, r, pi, value, t, [&](auto&& visit) {
    for (int e = g.begin[uz(r)]; e < g.begin[uz(r) + 1]; ++e) visit(g.arcs[uz(e)].to, g.arcs[uz(e)].cost, g.arcs[uz(e)].included);
  });
}

int special_node(const ClosedTourForm& f) { return f.dummy >= 0 ? f.dummy : 0; }

}  // namespace

// The same 1-tree as one_tree_on on the complete graph (ties aside), by Prim's algorithm on the dense matrix: no
// candidate graph of n^2 arcs is built (on pr1002 that took 72 ms of memory traffic per evaluation, the tree 3 ms).
bool min_one_tree(const ClosedTourForm& f, const EdgeStates& st, const std::vector<double>& pi, OneTree& t) {
  const int n = f.n;
  const int r = special_node(f);
  const int root = r == 0 ? 1 : 0;
  t.special = r;
  t.degree.assign(uz(n), 0);
  t.parent.assign(uz(n), -1);
  thread_local std::vector<double> key, parent_cost;  // key -inf: reached by an included edge
  thread_local std::vector<char> in_tree;
  key.assign(uz(n), kInf);
  parent_cost.assign(uz(n), 0.0);
  in_tree.assign(uz(n), 0);
  in_tree[uz(r)] = in_tree[uz(root)] = 1;
  auto relax = [&](int v) {
    const char* row = st.data() + idx(v, 0, n);
    const double* c = f.c.data() + idx(v, 0, n);
    const double pv = pi[uz(v)];
    for (int u = 0; u < n; ++u) {
      if (in_tree[uz(u)] || row[u] == kExcluded) continue;
      const double k = row[u] == kIncluded ? -kInf : c[u] + pv + pi[uz(u)];
      if (k < key[uz(u)]) key[uz(u)] = k, t.parent[uz(u)] = v, parent_cost[uz(u)] = c[u];
    }
  };
  relax(root);
  double value = 0;
  for (int step = 0; step < n - 2; ++step) {
    int v = -1;
    double best = kInf;
    for (int u = 0; u < n; ++u)
      if (!in_tree[uz(u)] && key[uz(u)] < best) best = key[uz(u)], v = u;
    if (v < 0) return false;  // the usable edges do not connect the nodes
    in_tree[uz(v)] = 1;
    const int pv = t.parent[uz(v)];
    value += parent_cost[uz(v)] + pi[uz(v)] + pi[uz(pv)];
    ++t.degree[uz(v)];
    ++t.degree[uz(pv)];
    relax(v);
  }
  const char* row = st.data() + idx(r, 0, n);
  return finish_one_tree(n, r, pi, value, t, [&](auto&& visit) {
    for (int u = 0; u < n; ++u)
      if (u != r && row[u] != kExcluded) visit(u, f.at(r, u), row[u] == kIncluded);
  });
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
      lambda *= 0.5;  // halve lambda after `patience` iterations without a better bound (the rule Fisher 1981 describes)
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
    // upper - L floored at 1e-9 relative (the certification tolerance): the step stays positive once L meets upper
    const double gap = std::max(upper - value, 1e-9 * std::max(1.0, std::abs(value)));
    const double step = lambda * gap / norm2;  // Held, Wolfe & Crowder (1974) step rule
    for (int i = 0; i < n; ++i) {
      const double g = tree.degree[uz(i)] - 2.0;
      // direction 0.7 g + 0.3 g_prev: Helsgaun 2000 (LKH's ascent); Volgenant & Jonker 1982 also mix in g_prev
      pi[uz(i)] += step * (0.7 * g + 0.3 * g_prev[uz(i)]);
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
// The ascent for large problems: a candidate graph, bounds evaluated on the complete graph

namespace {

/// Edges kept for the ascent on a large problem: the usable edges among each node's k cheapest, plus the
/// states' included edges and the incumbent tour's edges (so the candidate graph holds a tour).
EdgeStates candidate_states(const ClosedTourForm& f, const EdgeStates& st, const std::vector<int>& tour, int k) {
  const int n = f.n;
  EdgeStates cand(st.size(), kExcluded);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (st[idx(i, j, n)] == kIncluded) cand[idx(i, j, n)] = cand[idx(j, i, n)] = kIncluded;
  const auto lists = nearest_candidates(
      n, k, [&](int i, int j) { return f.at(i, j); }, [&](int i, int j) { return st[idx(i, j, n)] == kFree; });
  for (int i = 0; i < n; ++i)
    for (int j : lists[uz(i)]) cand[idx(i, j, n)] = cand[idx(j, i, n)] = kFree;
  for (std::size_t q = 0; q < tour.size(); ++q) {
    const int a = tour[q], b = tour[(q + 1) % tour.size()];
    if (st[idx(a, b, n)] == kFree) cand[idx(a, b, n)] = cand[idx(b, a, n)] = kFree;
  }
  return cand;
}

/// Up to this many nodes the ascent runs on the complete graph (chosen, not tuned: a 1-tree then looks at most
/// 10^4 edges; beyond, thousands of complete-graph 1-trees would dominate the time).
constexpr int kCompleteGraphMaxN = 100;
/// Candidate edges per node for larger problems (chosen, not tuned; LKH ascends on 50, Helsgaun 2000): fewer
/// are needed here as each round adds the complete graph's 1-tree edges, and the bound is the complete graph's.
constexpr int kCandidatesPerNode = 10;
/// Rounds of candidate ascent + complete-graph evaluation (chosen, not tuned; a round that adds no edge ends it).
constexpr int kCandidateRounds = 3;
/// Later rounds restart from the previous penalties: smaller first steps and a quarter of the iterations
/// (chosen, not tuned: the warm penalties are already near the maximum).
constexpr double kWarmLambda0 = 0.5;
constexpr int kWarmIterationDivisor = 4;

}  // namespace

AscentResult held_karp_ascent(const ClosedTourForm& f, const EdgeStates& st, const std::vector<int>& tour, double upper,
                              double prune_at, const AscentSettings& cfg, Progress* progress) {
  std::vector<double> pi(uz(f.n), 0.0);
  if (f.n <= kCompleteGraphMaxN) return lagrangian_ascent(f, st, pi, upper, prune_at, cfg, progress);
  EdgeStates cand = candidate_states(f, st, tour, kCandidatesPerNode);
  AscentResult best;
  best.status = AscentStatus::Open;
  best.bound = -kInf;
  for (int round = 0; round < kCandidateRounds; ++round) {
    AscentSettings c = cfg;
    if (round > 0) c.lambda0 = kWarmLambda0, c.max_iterations = std::max(1, c.max_iterations / kWarmIterationDivisor);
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

}  // namespace pickopt::solvers
