#pragma once
// Typed errors thrown at the edges (files, command line, options). Each names where the bad input is,
// which key, the bad value and what is allowed, so a user can fix it without reading the code.
// Every echoed piece of input passes through printable() in the message: control characters and invalid
// bytes are escaped and long values cut, so a hostile file cannot drive the terminal or flood it.
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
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

/// `text` safe to print on a terminal: printable ASCII and valid UTF-8 kept; \n \r \t as escapes; every
/// other control character, DEL and invalid byte as \xNN; cut after `max_bytes` input bytes with
/// "... (N bytes)" appended (0 = no cut).
std::string printable(std::string_view text, std::size_t max_bytes = 0);
/// How long an echoed value may be in a message before it is cut.
inline constexpr std::size_t kMaxEchoedBytes = 120;

/// Parse a finite double; throws InputError naming `where` when text is not a finite number.
double parse_finite_double(const std::string& text, const InputError::Where& where);
/// Parse a comma-separated list of finite doubles (e.g. "--joints 0.1,0.2").
std::vector<double> parse_double_list(const std::string& text, const InputError::Where& where);

/// The one numeric-parsing path for options, descriptors and files. Whole text (surrounding blanks
/// allowed), decimal, no wrapping: "-5" for a count, "1e3" for an integer, or a value beyond the type
/// is an InputError naming `where`, the value and the allowed range (readable, e.g. ">= 1", "[0, 1]").
long long parse_integer(std::string_view text, const InputError::Where& where, long long lo, long long hi);
std::uint64_t parse_unsigned(std::string_view text, const InputError::Where& where, std::uint64_t lo,
                             std::uint64_t hi = std::numeric_limits<std::uint64_t>::max());
/// A real in [lo, hi] (closed ends). NaN is always refused; +-inf only when `allow_inf` (the option's doc
/// says what inf means), written "inf" / "-inf".
double parse_real(std::string_view text, const InputError::Where& where, double lo, double hi, bool allow_inf = false);
/// true|false (also yes|no, 1|0); anything else, "maybe" or "", is an InputError.
bool parse_bool(std::string_view text, const InputError::Where& where);
/// "[lo, hi]" with the open-ended sides as ">= lo" / "<= hi"; integers print without exponents.
std::string range_text(long long lo, long long hi);
std::string range_text(std::uint64_t lo, std::uint64_t hi);
std::string range_text(double lo, double hi);

}  // namespace pickopt
