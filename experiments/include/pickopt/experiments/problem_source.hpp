#pragma once
// Where a sequencing problem comes from: a TSPLIB file, a fruit CSV, or a generated fruit set.
// Shared by `pickopt solve`, `pickopt bench` and experiment descriptors.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/sequencing.hpp"

namespace pickopt::experiments {

/// Where each part of a ProblemSpec was given, so errors point there: the command line's options by default,
/// a descriptor's file:line: key when it fills them.
struct ProblemWhere {
  InputError::Where source{"command line", 0, "--instance/--fruits"};
  InputError::Where objective{"command line", 0, "--objective"};
  InputError::Where start{"command line", 0, "--start"};
  InputError::Where end{"command line", 0, "--end"};
};

struct ProblemSpec {
  std::string instance;         ///< TSPLIB .tsp path (or empty)
  std::string fruits;           ///< fruit CSV path (or empty)
  std::size_t generate_n = 0;   ///< generated fruit set when > 0 (core/fruits.hpp generators)
  std::string shape = "disc";   ///< disc (Zhang setting) | rectangle | clusters | trellis
  double radius_m = 0.8;        ///< disc, clusters: radius of the disc
  double height_m = 0.6;        ///< picking plane (trellis: lowest wire)
  double width_m = 1.2;         ///< rectangle, trellis: extent along y
  double depth_m = 0.8;         ///< rectangle: extent along x
  std::size_t clusters = 5;     ///< clusters: number of bunches
  double cluster_radius_m = 0.08;
  std::size_t rows = 3;         ///< trellis: wires
  double row_spacing_m = 0.25;
  double distance_m = 0.6;      ///< trellis: the wall's distance along x
  double jitter_m = 0.02;
  std::uint64_t scene_seed = 2024;
  std::string objective;        ///< fruits: a fruit-space cost model (cost_models.hpp); empty = distance-2d (Zhang)
  std::string start;            ///< node id (TSPLIB 1-based id or fruit id); empty = any
  std::string end = "closed";   ///< closed | free | node id
  ProblemWhere where;
};

/// The checks that need no file: exactly one source, a known fruit-space objective (none for a TSPLIB instance, which
/// brings its own cost), a generated size that fits in memory.
/// InputError at the spec's `where`.
void check_problem_spec(const ProblemSpec& spec);

/// The objective a fruit problem of the spec is built with ("" for a TSPLIB instance).
std::string objective_of(const ProblemSpec& spec);

/// Build the problem; errors name the spec's locations (options or descriptor lines) or the file.
/// Plausibility warnings of the readers (e.g. fruit coordinates that look like millimetres) are appended to
/// `warnings` when given.
/// `positions`, when given, receives the nodes' coordinates in metres (fruit sets; TSPLIB coordinates as given with
/// z = 0; empty for an instance without coordinates).
SequencingProblem build_problem(const ProblemSpec& spec, std::vector<std::string>* warnings = nullptr,
                                std::vector<Eigen::Vector3d>* positions = nullptr);

/// The generated fruit set of a spec with generate_n > 0 (its shape and parameters).
std::vector<Fruit> generate_fruits(const ProblemSpec& spec);

/// One row of a TSPLIB optima table (shared/data/tsplib/optima.csv: name,type,n,optimum).
struct TourOptimum {
  std::string name;
  std::size_t n = 0;
  double optimum = 0;  ///< proven optimal closed-tour length
};
/// Read an optima table; InputError at file:line for a malformed row (4 columns, n >= 1, optimum > 0).
std::vector<TourOptimum> read_tour_optima(const std::string& path);

/// A proven optimum for a problem, with where it came from.
struct KnownOptimum {
  double value = 0;
  std::string source;  ///< e.g. "optima.csv" or "open_path_optima.csv (start 1, end free)"
};
/// The proven optimum of a TSPLIB instance's problem, looked up beside the .tsp file: a closed tour (any start) in
/// optima.csv, an open path in open_path_optima.csv (rows with concorde_proven = yes for the spec's start and end).
/// nullopt when the spec is no instance or no table lists its case; a table that exists but is malformed is an
/// InputError at its line.
std::optional<KnownOptimum> lookup_optimum(const ProblemSpec& spec, const std::string& instance_name);

}  // namespace pickopt::experiments
