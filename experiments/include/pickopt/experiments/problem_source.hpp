#pragma once
// Where a sequencing problem comes from: a TSPLIB file, a fruit CSV, or a generated fruit set.
// Shared by `pickopt solve`, `pickopt bench` and experiment descriptors.
#include <string>

#include "pickopt/core/sequencing.hpp"

namespace pickopt::experiments {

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
};

/// Build the problem; errors name the option (--start, --end, --metric) or the file.
SequencingProblem build_problem(const ProblemSpec& spec);

}  // namespace pickopt::experiments
