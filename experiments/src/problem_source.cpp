#include "pickopt/experiments/problem_source.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <limits>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/tsplib.hpp"
#include "pickopt/experiments/cost_models.hpp"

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
  if (!spec.instance.empty() && !spec.objective.empty())
    throw InputError(spec.where.objective, spec.objective, "a TSPLIB instance brings its own cost (its EDGE_WEIGHT_TYPE)",
                     "no objective with a TSPLIB instance; distance-2d, distance-3d with fruits");
  if (spec.instance.empty()) fruit_cost_model(objective_of(spec), spec.where.objective);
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

std::string objective_of(const ProblemSpec& spec) {
  if (!spec.instance.empty()) return "";
  return spec.objective.empty() ? "distance-2d" : spec.objective;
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
    std::vector<Eigen::Vector3d> pts;
    for (const auto& f : fruits) {
      if (positions) positions->push_back(f.position_m);
      pts.push_back(f.position_m);
      labels.push_back(f.id);
    }
    model = fruit_cost_model(objective_of(spec), spec.where.objective).fruits(std::move(pts));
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

/// Largest n in an optima table: far above any instance with a proven optimum; the problem readers cap sizes.
constexpr std::uint64_t kMaxTableNodes = 100'000'000;

std::vector<TourOptimum> read_tour_optima(const std::string& path) {
  const std::string text = read_text_file(path, "TSPLIB optima table", "a CSV name,type,n,optimum");
  const auto lines = split_lines(text);
  std::vector<TourOptimum> out;
  for (std::size_t i = 1; i < lines.size(); ++i) {  // line 1 is the header name,type,n,optimum
    const int lineno = static_cast<int>(i + 1);
    if (trim(lines[i]).empty()) continue;
    const auto cells = split_trimmed(lines[i], ',');
    if (cells.size() != 4) throw InputError({path, lineno, ""}, lines[i], "expected 4 columns", "name,type,n,optimum");
    TourOptimum o;
    o.name = cells[0];
    o.n = parse_unsigned(cells[2], {path, lineno, "n"}, 1, kMaxTableNodes);
    o.optimum = parse_real(cells[3], {path, lineno, "optimum"}, 0, std::numeric_limits<double>::max());
    if (o.optimum <= 0) throw InputError({path, lineno, "optimum"}, cells[3], "a gap needs a positive optimum", "a tour length > 0");
    out.push_back(o);
  }
  return out;
}

namespace {
// open_path_optima.csv: name,n,start,end,lkh_path_len,lkh_wall_s,concorde_path_len,concorde_proven,concorde_wall_s
std::optional<KnownOptimum> lookup_open_path(const std::string& path, const std::string& name, const std::string& start,
                                             const std::string& end) {
  const auto lines = split_lines(read_text_file(path, "TSPLIB open-path optima table", "a CSV as in shared/data/tsplib"));
  if (lines.empty()) return std::nullopt;
  const auto header = split_trimmed(lines[0], ',');
  auto column = [&](const char* key) -> std::size_t {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == key) return c;
    throw InputError({path, 1, key}, lines[0], "missing column", "a header with name, start, end, concorde_path_len, concorde_proven");
  };
  const std::size_t c_name = column("name"), c_start = column("start"), c_end = column("end"), c_len = column("concorde_path_len"),
                    c_proven = column("concorde_proven");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const auto cells = split_trimmed(lines[i], ',');
    const int lineno = static_cast<int>(i + 1);
    if (cells.size() != header.size())
      throw InputError({path, lineno, ""}, lines[i], fmt::format("expected {} columns", header.size()), lines[0]);
    if (cells[c_name] != name || cells[c_start] != start || cells[c_end] != end || cells[c_proven] != "yes") continue;
    const double len = parse_real(cells[c_len], {path, lineno, "concorde_path_len"}, 0, std::numeric_limits<double>::max());
    return KnownOptimum{len, fmt::format("open_path_optima.csv (start {}, end {})", start, end)};
  }
  return std::nullopt;
}
}  // namespace

std::optional<KnownOptimum> lookup_optimum(const ProblemSpec& spec, const std::string& instance_name) {
  if (spec.instance.empty()) return std::nullopt;
  const std::filesystem::path dir = std::filesystem::path(spec.instance).parent_path();
  std::error_code ec;
  if (spec.end == "closed") {  // a closed tour's optimum does not depend on the start
    const std::string table = (dir / "optima.csv").string();
    if (!std::filesystem::exists(table, ec)) return std::nullopt;
    for (const auto& o : read_tour_optima(table))
      if (o.name == instance_name) return KnownOptimum{o.optimum, "optima.csv"};
    return std::nullopt;
  }
  if (spec.start.empty()) return std::nullopt;  // the open-path table lists paths from a given start
  const std::string table = (dir / "open_path_optima.csv").string();
  if (!std::filesystem::exists(table, ec)) return std::nullopt;
  return lookup_open_path(table, instance_name, spec.start, spec.end);
}

}  // namespace pickopt::experiments
