#include "pickopt/core/options.hpp"

#include <fmt/format.h>

namespace pickopt {

Setting parse_setting(const std::string& text, const InputError::Where& where) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(where, text, "expected key=value", "key=value, e.g. alpha=0.95");
  Setting s{text.substr(0, eq), text.substr(eq + 1), where};
  s.where.key = s.key;
  return s;
}

std::string format_number(double v) { return fmt::format("{}", v); }

}  // namespace pickopt
