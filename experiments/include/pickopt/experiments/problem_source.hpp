#pragma once
// Where a sequencing problem comes from: a TSPLIB file, a fruit CSV, or a generated fruit set.
// Shared by `pickopt solve`, `pickopt bench` and experiment descriptors.
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/sequencing.hpp"

namespace pickopt::experiments {

/// Where each part of a ProblemSpec was given, so errors point there: the command line's options by default,
/// a descriptor's file:line: key when it fills them.
struct ProblemWhere {
  InputError::Where source{"command line", 0, "--instance/--fruits"};
  InputError::Where metric{"command line", 0, "--metric"};
  InputError::Where start{"command line", 0, "--start"};
  InputError::Where end{"command line", 0, "--end"};
};

struct ProblemSpec {
  std::string instance;         ///< TSPLIB .tsp path (or empty)
  std::string fruits;           ///< fruit CSV path (or empty)
  std::size_t generate_n = 0;   ///< generated disc fruit set when > 0 (Zhang setting)
  double radius_m = 0.8;
  double height_m = 0.6;
  std::uint64_t scene_seed = 2024;
  std::string metric = "2d";    ///< fruits: "2d" (Zhang ignores z) or "3d"
  std::string start;            ///< node id (TSPLIB 1-based id or fruit id); empty = any
  std::string end = "closed";   ///< closed | free | node id
  ProblemWhere where;
};

/// The checks that need no file: exactly one source, a known metric, a generated size that fits in memory.
/// InputError at the spec's `where`.
void check_problem_spec(const ProblemSpec& spec);

/// Build the problem; errors name the spec's locations (options or descriptor lines) or the file.
/// Plausibility warnings of the readers (e.g. fruit coordinates that look like millimetres) are appended to
/// `warnings` when given.
SequencingProblem build_problem(const ProblemSpec& spec, std::vector<std::string>* warnings = nullptr);

}  // namespace pickopt::experiments
