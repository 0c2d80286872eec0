// What meta.json records about the build (experiments/CMakeLists.txt defines these at configure time).
#include <nlohmann/json.hpp>

#include "pickopt/experiments/runner.hpp"

#ifndef PICKOPT_VERSION
#define PICKOPT_VERSION "unknown"
#endif
#ifndef PICKOPT_GIT_COMMIT
#define PICKOPT_GIT_COMMIT ""
#endif
#ifndef PICKOPT_GIT_DIRTY
#define PICKOPT_GIT_DIRTY -1
#endif
#ifndef PICKOPT_COMPILER
#define PICKOPT_COMPILER "unknown"
#endif
#ifndef PICKOPT_CXX_FLAGS
#define PICKOPT_CXX_FLAGS ""
#endif
#ifndef PICKOPT_BUILD_TYPE
#define PICKOPT_BUILD_TYPE ""
#endif

namespace pickopt::experiments {

nlohmann::json build_info() {
  nlohmann::json j{{"pickopt_version", PICKOPT_VERSION},
                   {"compiler", PICKOPT_COMPILER},
                   {"compiler_flags", PICKOPT_CXX_FLAGS},
                   {"build_type", PICKOPT_BUILD_TYPE}};
  const std::string commit = PICKOPT_GIT_COMMIT;
  j["git_commit"] = commit.empty() ? nlohmann::json(nullptr) : nlohmann::json(commit);  // null: not built from a git checkout
  j["git_dirty"] = PICKOPT_GIT_DIRTY < 0 ? nlohmann::json(nullptr) : nlohmann::json(PICKOPT_GIT_DIRTY == 1);
  return j;
}

}  // namespace pickopt::experiments
