#pragma once
// Helpers of the experiment tasks' translation units (tasks.cpp, allocate_task.cpp); not installed.
#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "pickopt/experiments/task.hpp"

namespace pickopt::experiments::task_support {

using Type = ScenarioParam::Type;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct NoOptions {
  static const OptionTable<NoOptions>& table() {
    static const OptionTable<NoOptions> t;
    return t;
  }
};

inline ScenarioParam param(std::string key, Type type, std::string def, std::string doc) {
  ScenarioParam p;
  p.key = std::move(key);
  p.type = type;
  p.default_value = std::move(def);
  p.doc = std::move(doc);
  return p;
}
inline ScenarioParam real(std::string key, std::string def, double lo, bool lo_open, std::string doc, double hi = kInf) {
  ScenarioParam p = param(std::move(key), Type::Real, std::move(def), std::move(doc));
  p.lo = lo;
  p.lo_open = lo_open;
  p.hi = hi;
  return p;
}
inline ScenarioParam integer(std::string key, std::string def, double lo, double hi, std::string doc) {
  ScenarioParam p = param(std::move(key), Type::Integer, std::move(def), std::move(doc));
  p.lo = lo;
  p.hi = hi;
  return p;
}
inline ScenarioParam when(ScenarioParam p, std::string key, std::vector<std::string> values) {
  p.when_key = std::move(key);
  p.when_values = std::move(values);
  return p;
}
inline ScenarioParam only(ScenarioParam p, std::vector<std::string> sources) {
  p.only_sources = std::move(sources);
  return p;
}
inline ScenarioParam required(ScenarioParam p) {
  p.required = true;
  return p;
}
inline ScenarioParam choice(std::string key, std::string def, std::vector<std::string> choices, std::string doc) {
  ScenarioParam p = param(std::move(key), Type::Choice, std::move(def), std::move(doc));
  p.choices = std::move(choices);
  return p;
}

inline double elapsed_s(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Registers the `allocate` task (allocate_task.cpp).
void add_allocate_task(TaskRegistry& registry);

}  // namespace pickopt::experiments::task_support
