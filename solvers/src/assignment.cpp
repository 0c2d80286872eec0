// The assignment bound of asymmetric costs: Hungarian algorithm, re-solved from a parent's duals, and Karp's patching
// (detail/bounds_detail.hpp).
#include "pickopt/solvers/detail/bounds_detail.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "node_matrix.hpp"

namespace pickopt::solvers {
using namespace node_matrix;  // idx, uz, kInf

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

/// Karp's patching: merge the AP subtours into one tour, each time by the cheapest exchange of two arcs
/// (a->a', b->b') -> (a->b', b->a') between the largest cycle and another, within the root states.
std::vector<int> patch(const ClosedTourForm& f, const EdgeStates& root, std::vector<int> succ) {
  const int n = f.n;
  for (;;) {
    auto cyc = cycles_of(succ);
    if (cyc.size() == 1) break;
    std::sort(cyc.begin(), cyc.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
    double best = kInf;
    int ba = -1, bb = -1;
    for (int a : cyc[0])
      for (std::size_t k = 1; k < cyc.size(); ++k)
        for (int b : cyc[k]) {
          const int a2 = succ[uz(a)], b2 = succ[uz(b)];
          if (root[idx(a, a2, n)] == kIncluded || root[idx(b, b2, n)] == kIncluded) continue;
          if (root[idx(a, b2, n)] == kExcluded || root[idx(b, a2, n)] == kExcluded) continue;
          const double d = f.at(a, b2) + f.at(b, a2) - f.at(a, a2) - f.at(b, b2);
          if (d < best) best = d, ba = a, bb = b;
        }
    if (ba < 0) return {};
    std::swap(succ[uz(ba)], succ[uz(bb)]);
  }
  std::vector<int> tour;
  int cur = 0;
  do tour.push_back(cur), cur = succ[uz(cur)];
  while (cur != 0);
  return tour;
}

}  // namespace pickopt::solvers
