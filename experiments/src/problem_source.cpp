#include "pickopt/experiments/problem_source.hpp"

#include <filesystem>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/tsplib.hpp"

namespace pickopt::experiments {
namespace {
int find_label(const std::vector<std::string>& labels, const std::string& id, const InputError::Where& where) {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == id) return static_cast<int>(i);
  throw InputError(where, id, "no node with this id",
                   labels.empty() ? std::string("a node id") : "a node id (" + labels.front() + " .. " + labels.back() + ")");
}
}  // namespace

void check_problem_spec(const ProblemSpec& spec) {
  const int sources = !spec.instance.empty() + !spec.fruits.empty() + (spec.generate_n > 0);
  if (sources != 1)
    throw InputError(spec.where.source, std::to_string(sources) + " given", "exactly one problem source is needed",
                     "a TSPLIB instance, a fruit CSV or a generated fruit set");
  if (spec.instance.empty() && spec.metric != "2d" && spec.metric != "3d")
    throw InputError(spec.where.metric, spec.metric, "unknown metric", "2d, 3d");
  if (spec.generate_n > 0) check_problem_size(spec.generate_n, spec.where.source);
}

std::vector<Fruit> generate_fruits(const ProblemSpec& spec) {
  const std::size_t n = spec.generate_n;
  if (spec.shape == "disc") return generate_fruits_disc(n, spec.radius_m, spec.height_m, spec.scene_seed);
  if (spec.shape == "rectangle") return generate_fruits_rectangle(n, spec.width_m, spec.depth_m, spec.height_m, spec.scene_seed);
  if (spec.shape == "clusters")
    return generate_fruits_clusters(n, spec.clusters, spec.radius_m, spec.cluster_radius_m, spec.height_m, spec.scene_seed);
  if (spec.shape == "trellis")
    return generate_fruits_trellis(n, spec.rows, spec.width_m, spec.distance_m, spec.height_m, spec.row_spacing_m, spec.jitter_m,
                                   spec.scene_seed);
  throw InputError(spec.where.source, spec.shape, "unknown generator shape", "disc, rectangle, clusters, trellis");
}

SequencingProblem build_problem(const ProblemSpec& spec, std::vector<std::string>* warnings, std::vector<Eigen::Vector3d>* positions) {
  check_problem_spec(spec);
  std::shared_ptr<const CostModel> model;
  std::vector<std::string> labels;
  std::string name;
  if (!spec.instance.empty()) {
    TsplibInstance inst = read_tsplib(spec.instance);
    model = inst.cost;
    labels = inst.labels;
    name = inst.name.empty() ? std::filesystem::path(spec.instance).stem().string() : inst.name;
    if (positions)
      for (const auto& c : inst.coords) positions->emplace_back(c.x(), c.y(), 0.0);
  } else {
    std::vector<Fruit> fruits;
    if (!spec.fruits.empty()) {
      fruits = read_fruits_csv(spec.fruits);
      if (warnings) {
        const auto w = fruit_plausibility_warnings(fruits, spec.fruits);
        warnings->insert(warnings->end(), w.begin(), w.end());
      }
      name = std::filesystem::path(spec.fruits).stem().string();
    } else {
      fruits = generate_fruits(spec);
      name = spec.shape + std::to_string(spec.generate_n) + "-seed" + std::to_string(spec.scene_seed);
    }
    const int dims = spec.metric == "3d" ? 3 : 2;
    std::vector<Eigen::Vector3d> pts;
    for (const auto& f : fruits) {
      if (positions) positions->push_back(f.position_m);
      pts.push_back(f.position_m);
      labels.push_back(f.id);
    }
    model = std::make_shared<EuclideanCost>(std::move(pts), dims);
  }
  const int start = spec.start.empty() ? -1 : find_label(labels, spec.start, spec.where.start);
  EndRule end = EndRule::Closed;
  int end_node = -1;
  if (spec.end == "closed") end = EndRule::Closed;
  else if (spec.end == "free") end = EndRule::Free;
  else {
    end = EndRule::Fixed;
    end_node = find_label(labels, spec.end, spec.where.end);
  }
  return make_problem(model, name, start, end, end_node, labels, {spec.where.start, spec.where.end});
}

}  // namespace pickopt::experiments
