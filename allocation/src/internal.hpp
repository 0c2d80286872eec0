#pragma once
// Helpers shared by the allocation methods' translation units (not installed).
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

#include "pickopt/allocation/allocation.hpp"

namespace pickopt::allocation::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline int arm_count(std::uint32_t mask) { return std::popcount(mask); }

/// The costliest arm tour.
double makespan_of(const std::vector<ArmPlan>& arms);

/// plan.cost and plan.length_m of arm `arm`'s closed tour home -> plan.order -> home (arm_cost; plane distance).
void price_closed_tour(const AllocationProblem& p, std::size_t arm, ArmPlan& plan);

/// Each arm's set sequenced (sequence_arm), the unreachable fruits and the makespan.
AllocationResult sequenced(const AllocationProblem& p, const std::vector<std::vector<std::size_t>>& sets, const Sequencer& s,
                           const char* method);

/// Registers `makespan` (makespan.cpp).
void add_makespan(AllocationRegistry& reg);

}  // namespace pickopt::allocation::detail
