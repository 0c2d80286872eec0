// libFuzzer target: URDF chain import (pickopt::load_urdf_chain, core/src/urdf_chain.cpp, via urdfdom/TinyXML).
// The reader takes a path: the input goes to a per-process file on /dev/shm. The chain is asked for between the
// links "base_link" and "tool0" (the seeds use those names), then once more between "world" and "tool0".
#include "fuzz_common.hpp"
#include "pickopt/core/robot.hpp"
#include "pickopt/core/robot_io.hpp"

// Finding F3 in fuzz/README.md, upstream: Debian's urdfdom 3.0.1 parseURDF leaks the links of a cyclic link graph
// (a shared_ptr cycle through Link::child_links), also when it then rejects the file. Not pickopt's memory, and a
// few hundred bytes per rejected file: suppressed for good, every other leak still fails the target.
extern "C" __attribute__((used, visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:urdf::parseURDF\n";
}

namespace {
// Findings to step over with PICKOPT_FUZZ_SKIP_KNOWN=1 while a library fix is pending (none now; fuzz/README.md).
const std::vector<pickopt_fuzz::Known> kKnown = {};

void load(const std::string& path, const char* base, const char* tip) {
  const pickopt::RobotModel m = pickopt::load_urdf_chain(path, base, tip);
  using pickopt_fuzz::require;
  require(m.dof() >= 1 && m.dof() <= static_cast<std::size_t>(pickopt::kMaxJoints), "1..kMaxJoints movable joints");
  require(m.joints.size() == m.dof(), "one joint spec per chain joint");
  for (const auto& j : m.joints) require(j.lower_rad < j.upper_rad, "lower limit < upper limit");
  const pickopt::JointVector q = pickopt::JointVector::Zero(static_cast<Eigen::Index>(m.dof()));
  (void)pickopt::fk(m, q, true);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pickopt_fuzz::InputFile file("robot.urdf");
  const std::string& path = file.write(data, size);
  pickopt_fuzz::expect_clean([&] { load(path, "base_link", "tool0"); }, kKnown);
  pickopt_fuzz::expect_clean([&] { load(path, "world", "tool0"); }, kKnown);
  return 0;
}
