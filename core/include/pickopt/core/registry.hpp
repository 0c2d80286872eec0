#pragma once
// One registry template for everything a user picks by name: sequencing solvers, point-pair calibration
// methods, hand-eye methods and experiment tasks (IOHexperimenter / pagmo style factories).
//
// A registered type T follows one convention:
//   static constexpr const char* kName;      // the name users type
//   static constexpr const char* kSummary;   // one line for listings
//   struct Options {                         // plain struct, in-class defaults
//     static const OptionTable<Options>& table();   // every option declared once: type, bounds, doc
//     void validate() const;                        // optional: rules between options (InputError)
//   };
//   explicit T(Options);                     // T validates its options here too when built directly,
//                                            // through pickopt::validated() (options.hpp)
// and one registration line `registry.add<T>(extra)`. Extra is what a kind lists beyond name, summary and
// options (a solver's capabilities, a method's minimum number of pairs).
//
// Names users get wrong are InputErrors at the location the caller supplies (a descriptor's file:line: key, or
// a command-line option): this layer knows no flag names.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt {

namespace registry_detail {
template <class P>
struct is_unique_ptr : std::false_type {};
template <class B, class D>
struct is_unique_ptr<std::unique_ptr<B, D>> : std::true_type {};
template <class P>
struct is_shared_ptr : std::false_type {};
template <class B>
struct is_shared_ptr<std::shared_ptr<B>> : std::true_type {};
}  // namespace registry_detail

/// Build T's options from settings: table defaults, then each setting in order (unknown keys and bad values are
/// InputErrors at the setting's location), then the cross-field rules.
template <class T>
typename T::Options options_from(const Settings& settings) {
  typename T::Options options;
  T::Options::table().apply(options, settings);
  if constexpr (requires(const typename T::Options& o) { o.validate(); }) options.validate();
  return options;
}

template <class Product, class Extra = std::monostate>
class Registry {
 public:
  struct Info {
    std::string name;
    std::string summary;
    std::vector<OptionInfo> options;  ///< with their defaults
    Extra extra{};
  };
  using Factory = std::function<Product(const Settings&)>;

  /// `kind` names the things registered, for messages: "solver", "point-pair method", "task"; `separator` joins
  /// the names listed as allowed when a name is unknown.
  explicit Registry(std::string kind, std::string separator = ", ")
      : kind_(std::move(kind)), separator_(std::move(separator)) {}

  /// Register by hand. A name registered twice is a programming error (std::logic_error).
  void add(Info info, Factory factory) {
    for (const auto& e : entries_)
      if (e.info.name == info.name) throw std::logic_error(kind_ + " registered twice: " + info.name);
    entries_.push_back({std::move(info), std::move(factory)});
  }

  /// Register a type following the convention at the top of this file. Product is built from T by
  /// `std::make_unique<T>` / `std::make_shared<T>` for smart pointers, else by Product(T(options)).
  template <class T>
  void add(Extra extra = {}) {
    Info info{T::kName, T::kSummary, T::Options::table().describe(), std::move(extra)};
    add(std::move(info), [](const Settings& settings) -> Product {
      auto options = options_from<T>(settings);
      if constexpr (registry_detail::is_unique_ptr<Product>::value) return std::make_unique<T>(std::move(options));
      else if constexpr (registry_detail::is_shared_ptr<Product>::value) return std::make_shared<T>(std::move(options));
      else return Product(T(std::move(options)));
    });
  }

  bool contains(const std::string& name) const { return find(name) != nullptr; }

  /// The entry `name`; an unknown name is an InputError at `where` listing the registered names (did-you-mean).
  const Info& info(const std::string& name, const InputError::Where& where = {}) const { return entry(name, where).info; }

  /// Build `name` from settings (defaults for the rest). Unknown names at `where`; unknown keys and bad values at
  /// each setting's location.
  Product create(const std::string& name, const Settings& settings = {}, const InputError::Where& where = {}) const {
    return entry(name, where).factory(settings);
  }

  std::vector<Info> list() const {
    std::vector<Info> out;
    for (const auto& e : entries_) out.push_back(e.info);
    return out;
  }
  std::vector<std::string> name_list() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.info.name);
    return out;
  }
  /// "a, b, c" (or joined by the separator given) in registration order.
  std::string names() const {
    std::string s;
    for (const auto& e : entries_) s += (s.empty() ? "" : separator_) + e.info.name;
    return s;
  }
  const std::string& kind() const { return kind_; }
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    Info info;
    Factory factory;
  };
  const Entry* find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.info.name == name) return &e;
    return nullptr;
  }
  const Entry& entry(const std::string& name, const InputError::Where& where) const {
    if (const Entry* e = find(name)) return *e;
    InputError::Where w = where;
    if (w.key.empty()) w.key = kind_;
    throw InputError(w, name, "unknown " + kind_ + did_you_mean(name, name_list()), names());
  }

  std::string kind_;
  std::string separator_;
  std::vector<Entry> entries_;
};

}  // namespace pickopt
