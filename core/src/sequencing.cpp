#include "pickopt/core/sequencing.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <unistd.h>

#include "pickopt/core/errors.hpp"

namespace pickopt {

double CostModel::sequence_cost(const std::vector<int>& order, bool closed) const {
  double sum = 0;
  for (std::size_t k = 1; k < order.size(); ++k)
    sum += cost(static_cast<std::size_t>(order[k - 1]), static_cast<std::size_t>(order[k]));
  if (closed && order.size() > 1)
    sum += cost(static_cast<std::size_t>(order.back()), static_cast<std::size_t>(order.front()));
  return sum;
}

MatrixCost::MatrixCost(std::size_t n, std::vector<double> row_major, std::string kind)
    : n_(n), m_(std::move(row_major)), kind_(std::move(kind)) {
  if (m_.size() != n_ * n_)
    throw InputError({"cost matrix", 0, ""}, std::to_string(m_.size()) + " entries", "wrong matrix size",
                     std::to_string(n_ * n_) + " entries (n x n)");
  for (double v : m_)
    if (!std::isfinite(v)) throw InputError({"cost matrix", 0, ""}, std::to_string(v), "non-finite cost", "finite numbers");
}

std::size_t max_problem_nodes() {
  static const std::size_t limit = [] {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    const double bytes = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8.0 * (1ull << 30);
    return static_cast<std::size_t>(std::sqrt(0.5 * bytes / 16.0));  // 16 n^2 bytes within half the memory
  }();
  return limit;
}

void check_problem_size(std::size_t n, const InputError::Where& where) {
  if (n > max_problem_nodes())
    throw InputError(where, std::to_string(n),
                     fmt::format("too many nodes for a dense cost matrix on this machine ({:.1f} GiB needed)",
                                 16.0 * static_cast<double>(n) * static_cast<double>(n) / static_cast<double>(1ull << 30)),
                     "<= " + std::to_string(max_problem_nodes()) + " nodes (half the physical memory)");
}

SequencingProblem make_problem(std::shared_ptr<const CostModel> model, std::string name, int start, EndRule end,
                               int end_node, std::vector<std::string> labels, const EndpointSources& where) {
  SequencingProblem p;
  p.name = std::move(name);
  p.n = model->size();
  if (p.n == 0) throw InputError({p.name, 0, "n"}, "0", "a sequencing problem needs at least one node", ">= 1 node");
  check_problem_size(p.n, {p.name, 0, "n"});
  const int n = static_cast<int>(p.n);
  if (start < -1 || start >= n)
    throw InputError(where.start, std::to_string(start + 1), "start node out of range",
                     "1.." + std::to_string(n));
  if (end == EndRule::Fixed) {
    if (end_node < 0 || end_node >= n)
      throw InputError(where.end, std::to_string(end_node + 1), "end node out of range",
                       "closed, free or 1.." + std::to_string(n));
    if (end_node == start && n > 1)
      throw InputError(where.end, std::to_string(end_node + 1),
                       "a fixed end equal to the start visits that node twice", "another node, or the end rule closed");
  }
  p.start = start;
  p.end = end;
  p.end_node = end == EndRule::Fixed ? end_node : -1;
  p.d.resize(p.n * p.n);
  p.integral = true;
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = 0; j < p.n; ++j) {
      const double v = i == j ? 0.0 : model->cost(i, j);
      if (!std::isfinite(v) || v < 0)
        throw InputError({p.name, 0, "cost"}, std::to_string(v),
                         "cost " + std::to_string(i + 1) + " -> " + std::to_string(j + 1) + " is not a finite non-negative number",
                         "finite costs >= 0");
      p.d[i * p.n + j] = v;
      if (v != std::floor(v)) p.integral = false;
    }
  p.symmetric = true;
  for (std::size_t i = 0; i < p.n && p.symmetric; ++i)
    for (std::size_t j = i + 1; j < p.n; ++j) {
      const double a = p.d[i * p.n + j], b = p.d[j * p.n + i];
      if (std::abs(a - b) > 1e-12 * std::max({1.0, std::abs(a), std::abs(b)})) {
        p.symmetric = false;
        break;
      }
    }
  if (labels.empty())
    for (std::size_t i = 0; i < p.n; ++i) labels.push_back(std::to_string(i + 1));
  if (labels.size() != p.n)
    throw InputError({p.name, 0, "labels"}, std::to_string(labels.size()), "label count differs from node count", std::to_string(p.n));
  p.labels = std::move(labels);
  p.model = std::move(model);
  return p;
}

double route_cost(const SequencingProblem& p, const std::vector<int>& order) {
  double sum = 0;
  for (std::size_t k = 1; k < order.size(); ++k) sum += p.c(order[k - 1], order[k]);
  if (p.closed() && order.size() > 1) sum += p.c(order.back(), order.front());
  return sum;
}

std::string route_violation(const SequencingProblem& p, const std::vector<int>& order) {
  if (order.size() != p.n) return "route has " + std::to_string(order.size()) + " visits, expected " + std::to_string(p.n);
  std::vector<char> seen(p.n, 0);
  for (int v : order) {
    if (v < 0 || static_cast<std::size_t>(v) >= p.n) return "node index " + std::to_string(v) + " out of range";
    if (seen[static_cast<std::size_t>(v)]++) return "node " + p.labels[static_cast<std::size_t>(v)] + " visited twice";
  }
  if (p.start >= 0 && order.front() != p.start) return "route does not begin at the start node " + p.labels[static_cast<std::size_t>(p.start)];
  if (p.end == EndRule::Fixed && order.back() != p.end_node)
    return "route does not end at the end node " + p.labels[static_cast<std::size_t>(p.end_node)];
  return {};
}

}  // namespace pickopt
