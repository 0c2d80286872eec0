// libFuzzer target: picking-scene YAML reader (pickopt::parse_pick_scene, core/src/picking.cpp), then the IK cycles
// of the scene it returns (build_pick_cycles). The input is the scene YAML, optionally followed by a line "%%" and
// the fruit CSV the scene's `fruits:` names (else a fixed five-fruit CSV with masses). Files are never opened: the
// robot must be a shipped name (a path is refused as an InputError by the harness), the fruits come from the input.
#include "fuzz_common.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/picking.hpp"
#include "pickopt/core/robot_io.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};

constexpr const char* kDefaultFruits =
    "id,x,y,z,mass_g\n1,0.45,0.10,0.35,130\n2,0.40,-0.15,0.30,105\n3,0.50,0.05,0.45,90\n4,0.35,0.20,0.40,121.8\n5,0.42,-0.05,0.50,0\n";
constexpr std::size_t kMaxFruitsForIk = 12;  // IK of every waypoint: keep an execution short
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input = pickopt_fuzz::as_text(data, size);
  const std::size_t split = input.find("\n%%\n");
  const std::string yaml = input.substr(0, split);
  const std::string csv = split == std::string::npos ? kDefaultFruits : input.substr(split + 4);
  pickopt::SceneFiles files;
  files.robot = [](const std::string& name, const pickopt::InputError::Where& where) {
    if (name.find('/') != std::string::npos || name.find(".y") != std::string::npos)
      throw pickopt::InputError(where, name, "fuzz harness: robot files are not opened", "a shipped robot name");
    return pickopt::load_robot(name, where);
  };
  files.fruits = [&csv](const std::string& path) { return pickopt::parse_fruits_csv(csv, path); };
  pickopt_fuzz::expect_clean(
      [&] {
        const pickopt::PickScene s = pickopt::parse_pick_scene(yaml, "fuzz-scene.yaml", "/nonexistent-base", files);
        using pickopt_fuzz::require;
        require(!s.fruits.empty(), "at least one fruit");
        require(s.initial.size() == static_cast<Eigen::Index>(s.robot.dof()), "one initial angle per joint");
        require(s.pre_pick_offset_m >= 0 && s.dwell_s >= 0, "offsets and dwell >= 0");
        for (const auto& g : s.grades) require(g.drop_off < s.drop_offs.size(), "every grade names an existing drop-off");
        if (s.fruits.size() > kMaxFruitsForIk) return;
        const pickopt::PickCycles c = pickopt::build_pick_cycles(s);
        require(c.cycles.size() + c.unreachable.size() == s.fruits.size(), "every fruit is a cycle or reported unreachable");
        for (const auto& cy : c.cycles) require(!cy.pick.branches.empty() && !cy.pre_pick.branches.empty(), "a cycle has branches");
      },
      kKnown);
  return 0;
}
