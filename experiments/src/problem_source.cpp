#include "pickopt/experiments/problem_source.hpp"

#include <filesystem>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/tsplib.hpp"

namespace pickopt::experiments {
namespace {
int find_label(const std::vector<std::string>& labels, const std::string& id, const std::string& option) {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == id) return static_cast<int>(i);
  throw InputError({"command line", 0, option}, id, "no node with this id",
                   labels.empty() ? std::string("a node id") : "a node id (" + labels.front() + " .. " + labels.back() + ")");
}
}  // namespace

SequencingProblem build_problem(const ProblemSpec& spec) {
  const int sources = !spec.instance.empty() + !spec.fruits.empty() + (spec.generate_n > 0);
  if (sources != 1)
    throw InputError({"command line", 0, "--instance/--fruits"}, std::to_string(sources) + " given",
                     "exactly one problem source is needed", "--instance FILE.tsp or --fruits FILE.csv");
  std::shared_ptr<const CostModel> model;
  std::vector<std::string> labels;
  std::string name;
  if (!spec.instance.empty()) {
    TsplibInstance inst = read_tsplib(spec.instance);
    model = inst.cost;
    labels = inst.labels;
    name = inst.name.empty() ? std::filesystem::path(spec.instance).stem().string() : inst.name;
  } else {
    std::vector<Fruit> fruits;
    if (!spec.fruits.empty()) {
      fruits = read_fruits_csv(spec.fruits);
      name = std::filesystem::path(spec.fruits).stem().string();
    } else {
      fruits = generate_fruits_disc(spec.generate_n, spec.radius_m, spec.height_m, spec.scene_seed);
      name = "disc" + std::to_string(spec.generate_n) + "-seed" + std::to_string(spec.scene_seed);
    }
    int dims = 0;
    if (spec.metric == "2d") dims = 2;
    else if (spec.metric == "3d") dims = 3;
    else throw InputError({"command line", 0, "--metric"}, spec.metric, "unknown metric", "2d, 3d");
    std::vector<Eigen::Vector3d> pts;
    for (const auto& f : fruits) {
      pts.push_back(f.position_m);
      labels.push_back(f.id);
    }
    model = std::make_shared<EuclideanCost>(std::move(pts), dims);
  }
  const int start = spec.start.empty() ? -1 : find_label(labels, spec.start, "--start");
  EndRule end = EndRule::Closed;
  int end_node = -1;
  if (spec.end == "closed") end = EndRule::Closed;
  else if (spec.end == "free") end = EndRule::Free;
  else {
    end = EndRule::Fixed;
    end_node = find_label(labels, spec.end, "--end");
  }
  return make_problem(model, name, start, end, end_node, labels);
}

}  // namespace pickopt::experiments
