#pragma once
// Typed errors thrown at the edges (files, command line, options). Each names where the bad input is,
// which key, the bad value and what is allowed, so a user can fix it without reading the code.
#include <stdexcept>
#include <string>
#include <vector>

namespace pickopt {

/// Bad user input: a file, a command-line option or a solver/method option.
class InputError : public std::runtime_error {
 public:
  struct Where {
    std::string file;  ///< file path, or "command line" / "option"
    int line = 0;      ///< 1-based line, 0 when not applicable
    std::string key;   ///< key, column or option name
  };
  InputError(Where where, std::string value, std::string problem, std::string allowed = {});
  const Where& where() const noexcept { return where_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& allowed() const noexcept { return allowed_; }

 private:
  Where where_;
  std::string value_;
  std::string allowed_;
};

/// A request that is well-formed but cannot be carried out (problem too large, unreachable pose, ...).
class InfeasibleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parse a finite double; throws InputError naming `where` when text is not a finite number.
double parse_finite_double(const std::string& text, const InputError::Where& where);
/// Parse a comma-separated list of finite doubles (e.g. "--joints 0.1,0.2").
std::vector<double> parse_double_list(const std::string& text, const InputError::Where& where);

}  // namespace pickopt
