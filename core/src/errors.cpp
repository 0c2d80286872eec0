#include "pickopt/core/errors.hpp"

#include <cmath>
#include <sstream>

namespace pickopt {
namespace {
std::string compose(const InputError::Where& w, const std::string& value, const std::string& problem,
                    const std::string& allowed) {
  std::ostringstream os;
  os << (w.file.empty() ? std::string("input") : w.file);
  if (w.line > 0) os << ":" << w.line;
  if (!w.key.empty()) os << ": key '" << w.key << "'";
  os << ": " << problem;
  if (!value.empty()) os << " (got '" << value << "')";
  if (!allowed.empty()) os << "; allowed: " << allowed;
  return os.str();
}
}  // namespace

InputError::InputError(Where where, std::string value, std::string problem, std::string allowed)
    : std::runtime_error(compose(where, value, problem, allowed)),
      where_(std::move(where)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

double parse_finite_double(const std::string& text, const InputError::Where& where) {
  std::size_t used = 0;
  double v = 0;
  std::string trimmed = text;
  while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.back()))) trimmed.pop_back();
  std::size_t start = 0;
  while (start < trimmed.size() && std::isspace(static_cast<unsigned char>(trimmed[start]))) ++start;
  trimmed = trimmed.substr(start);
  try {
    v = std::stod(trimmed, &used);
  } catch (const std::exception&) {
    throw InputError(where, text, "not a number", "a finite decimal number");
  }
  if (used != trimmed.size()) throw InputError(where, text, "not a number", "a finite decimal number");
  if (!std::isfinite(v)) throw InputError(where, text, "not finite", "a finite decimal number (no NaN/Inf)");
  return v;
}

std::vector<double> parse_double_list(const std::string& text, const InputError::Where& where) {
  std::vector<double> out;
  std::string item;
  std::istringstream is(text);
  while (std::getline(is, item, ',')) out.push_back(parse_finite_double(item, where));
  if (!text.empty() && text.back() == ',') throw InputError(where, text, "trailing comma", "comma-separated numbers");
  return out;
}

}  // namespace pickopt
