#pragma once
// Options declared once (Ipopt / Ceres style): a plain struct with in-class defaults, plus one table that
// names each field with its type, bounds and a line of doc. That single declaration fills the struct from
// `--set key=value` or a descriptor file, validates it (errors name key, value and allowed range), and
// prints `pickopt solvers` / `--help` and the parameter tables of the paper.
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt {

/// What a user sees of one option.
struct OptionInfo {
  std::string name;
  std::string type;     ///< "real", "integer", "bool", "choice"
  std::string default_value;
  std::string allowed;  ///< e.g. "(0, 1)", "[1, 100000]", "true|false", "none|huber|cauchy"
  std::string doc;
};

/// key=value settings in the order given, with where each came from (for error messages).
struct Setting {
  std::string key;
  std::string value;
  InputError::Where where;
};
using Settings = std::vector<Setting>;

/// Parse "key=value" (from --set); throws InputError when there is no '='.
Setting parse_setting(const std::string& text, const InputError::Where& where);

/// Format a double compactly and round-trippably for tables and defaults.
std::string format_number(double v);

template <class T>
class OptionTable {
 public:
  struct Bound {
    double value;
    bool inclusive;
  };
  static Bound closed(double v) { return {v, true}; }
  static Bound open(double v) { return {v, false}; }
  static constexpr double inf = std::numeric_limits<double>::infinity();

  /// A real option in the range lo..hi (inclusive or open ends).
  OptionTable& real(std::string name, double T::*field, Bound lo, Bound hi, std::string doc) {
    Entry e{name, "real", range_text(lo, hi), doc, {}, {}};
    e.set = [field, lo, hi, name, allowed = e.allowed](T& obj, const std::string& text, const InputError::Where& w) {
      // one numeric path (errors.hpp): NaN always refused, inf only where the range is written to include it
      double v = 0;
      try {
        v = parse_real(text, w, -inf, inf, (lo.inclusive && std::isinf(lo.value)) || (hi.inclusive && std::isinf(hi.value)));
      } catch (const InputError&) {
        throw InputError(w, text, "option '" + name + "' is not a finite number", allowed);
      }
      if (!in_range(v, lo, hi)) throw InputError(w, text, "option '" + name + "' out of range", allowed);
      obj.*field = v;
    };
    e.get = [field](const T& obj) { return format_number(obj.*field); };
    entries_.push_back(std::move(e));
    return *this;
  }
  /// An integer option in [lo, hi].
  template <class I>
  OptionTable& integer(std::string name, I T::*field, long long lo, long long hi, std::string doc) {
    Entry e{name, "integer", pickopt::range_text(lo, hi), doc, {}, {}};
    e.set = [field, lo, hi](T& obj, const std::string& text, const InputError::Where& w) {
      obj.*field = static_cast<I>(parse_integer(text, w, lo, hi));  // range-checked, never wrapped
    };
    e.get = [field](const T& obj) { return std::to_string(obj.*field); };
    entries_.push_back(std::move(e));
    return *this;
  }
  OptionTable& boolean(std::string name, bool T::*field, std::string doc) {
    Entry e{name, "bool", "true|false", doc, {}, {}};
    e.set = [field](T& obj, const std::string& text, const InputError::Where& w) {
      obj.*field = parse_bool(text, w);
    };
    e.get = [field](const T& obj) { return std::string(obj.*field ? "true" : "false"); };
    entries_.push_back(std::move(e));
    return *this;
  }
  OptionTable& choice(std::string name, std::string T::*field, std::vector<std::string> choices, std::string doc) {
    std::string allowed;
    for (const auto& c : choices) allowed += (allowed.empty() ? "" : "|") + c;
    Entry e{name, "choice", allowed, doc, {}, {}};
    e.set = [field, choices, name, allowed](T& obj, const std::string& text, const InputError::Where& w) {
      for (const auto& c : choices)
        if (c == text) {
          obj.*field = text;
          return;
        }
      throw InputError(w, text, "option '" + name + "' has no such choice", allowed);
    };
    e.get = [field](const T& obj) { return obj.*field; };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// Apply settings in order; unknown keys throw InputError listing the known ones.
  void apply(T& obj, const Settings& settings) const {
    for (const auto& s : settings) {
      const Entry* e = find(s.key);
      if (!e) {
        std::vector<std::string> names;
        for (const auto& x : entries_) names.push_back(x.name);
        throw InputError(s.where, s.key, "unknown option" + did_you_mean(s.key, names), known_names());
      }
      e->set(obj, s.value, s.where);
    }
  }
  /// Check every field of `obj` against its declaration (range, choices), as if each current value had been
  /// given as a setting: for a struct filled in code rather than from settings. Errors name the option at
  /// {"option", 0, name}.
  void check(const T& obj) const {
    T scratch = obj;
    for (const auto& e : entries_) e.set(scratch, e.get(obj), InputError::Where{"option", 0, e.name});
  }
  std::vector<OptionInfo> describe(const T& defaults = T{}) const {
    std::vector<OptionInfo> out;
    for (const auto& e : entries_) out.push_back({e.name, e.type, e.get(defaults), e.allowed, e.doc});
    return out;
  }
  /// Current values as key -> text (for result rows).
  std::map<std::string, std::string> values(const T& obj) const {
    std::map<std::string, std::string> out;
    for (const auto& e : entries_) out[e.name] = e.get(obj);
    return out;
  }
  std::string known_names() const {
    std::string s;
    for (const auto& e : entries_) s += (s.empty() ? "" : ", ") + e.name;
    return s.empty() ? std::string("(this one takes no options)") : s;
  }

 private:
  struct Entry {
    std::string name, type, allowed, doc;
    std::function<void(T&, const std::string&, const InputError::Where&)> set;
    std::function<std::string(const T&)> get;
  };
  const Entry* find(const std::string& key) const {
    for (const auto& e : entries_)
      if (e.name == key) return &e;
    return nullptr;
  }
  static bool in_range(double v, Bound lo, Bound hi) {
    const bool above = lo.inclusive ? v >= lo.value : v > lo.value;
    const bool below = hi.inclusive ? v <= hi.value : v < hi.value;
    return above && below;
  }
  static std::string range_text(Bound lo, Bound hi) {  // "(0, 1]", "[0, inf)": option tables show both ends
    auto num = [](double v) { return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : format_number(v); };
    std::string s(lo.inclusive ? "[" : "(");
    s.append(num(lo.value));
    s.append(", ");
    s.append(num(hi.value));
    s.append(hi.inclusive ? "]" : ")");
    return s;
  }
  std::vector<Entry> entries_;
};

/// `options` checked as if they had come from settings: each field against Options::table() (range, choices),
/// then the cross-field rules of Options::validate() when it declares them. Every constructor taking an options
/// struct passes it through here, so a solver or method built directly from bad options throws InputError too.
template <class Options>
Options validated(Options options) {
  Options::table().check(options);
  if constexpr (requires(const Options& o) { o.validate(); }) options.validate();
  return options;
}

}  // namespace pickopt
