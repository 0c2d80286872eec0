// libFuzzer target: multi-arm layout YAML reader (pickopt::allocation::parse_layout, allocation/src/layout.cpp), then
// the allocation problem of a few fixed fruits on its plane (layout_problem: IK reach per fruit and arm) and Zhang's
// greedy on it. Files are never opened: the robot must be a shipped name (a path is refused as an InputError by the
// harness).
#include "fuzz_common.hpp"
#include "pickopt/allocation/allocation.hpp"
#include "pickopt/allocation/layout.hpp"
#include "pickopt/core/robot_io.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
constexpr std::size_t kMaxArmsForIk = 6;  // IK of every fruit and arm (and a circle fit): keep an execution short
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml = pickopt_fuzz::as_text(data, size);
  const auto robots = [](const std::string& name, const pickopt::InputError::Where& where) {
    if (name.find('/') != std::string::npos || name.find(".y") != std::string::npos)
      throw pickopt::InputError(where, name, "fuzz harness: robot files are not opened", "a shipped robot name");
    return pickopt::load_robot(name, where);
  };
  pickopt_fuzz::expect_clean(
      [&] {
        namespace al = pickopt::allocation;
        const al::Layout l = al::parse_layout(yaml, "fuzz-layout.yaml", "/nonexistent-base", robots);
        using pickopt_fuzz::require;
        require(!l.arms.empty() && l.arms.size() <= al::kMaxArms, "1 to kMaxArms arms");
        for (std::size_t i = 0; i < l.arms.size(); ++i) {
          require(l.arms[i].home.size() == static_cast<Eigen::Index>(l.arms[i].robot.dof()), "one home angle per joint");
          for (std::size_t j = i + 1; j < l.arms.size(); ++j)
            require((l.arms[i].base_m - l.arms[j].base_m).norm() >= l.min_base_separation_m, "bases apart");
        }
        if (l.arms.size() > kMaxArmsForIk) return;
        std::vector<pickopt::Fruit> fruits;
        const Eigen::Vector3d b = l.arms.front().base_m;
        for (int k = 0; k < 4; ++k)
          fruits.push_back({std::to_string(k + 1), Eigen::Vector3d(b.x() + 0.15 * k, b.y() + 0.1 * (k % 2), l.plane_height_m), 0});
        const al::LayoutProblem lp = al::layout_problem(l, fruits, "fuzz-fruits.csv");
        require(lp.problem.arms.size() == l.arms.size() && lp.problem.reach.size() == fruits.size(), "one reach mask per fruit");
        const auto sets = al::zhang_greedy_sets(lp.problem);
        std::size_t placed = 0;
        for (const auto& s : sets) placed += s.size();
        require(placed + al::unreachable(lp.problem).size() == fruits.size(), "every fruit allocated once or unreachable");
      },
      kKnown);
  return 0;
}
