#include "pickopt/core/errors.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace pickopt {
namespace {
std::string compose(const InputError::Where& w, const std::string& value, const std::string& problem,
                    const std::string& allowed) {
  std::ostringstream os;
  os << (w.file.empty() ? std::string("input") : printable(w.file, 4 * kMaxEchoedBytes));
  if (w.line > 0) os << ":" << w.line;
  if (!w.key.empty()) os << ": key '" << printable(w.key, kMaxEchoedBytes) << "'";
  os << ": " << printable(problem, 4 * kMaxEchoedBytes);
  if (!value.empty()) os << " (got '" << printable(value, kMaxEchoedBytes) << "')";
  if (!allowed.empty()) os << "; allowed: " << printable(allowed, 8 * kMaxEchoedBytes);
  return os.str();
}

// Length of the valid UTF-8 sequence starting at s[i] (2-4), or 0 when it is not one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  std::size_t len = 0;
  unsigned min = 0;
  unsigned cp = 0;
  if (b >= 0xC2 && b <= 0xDF) len = 2, cp = b & 0x1F, min = 0x80;
  else if (b >= 0xE0 && b <= 0xEF) len = 3, cp = b & 0x0F, min = 0x800;
  else if (b >= 0xF0 && b <= 0xF4) len = 4, cp = b & 0x07, min = 0x10000;
  else return 0;
  if (i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    const auto c = static_cast<unsigned char>(s[i + k]);
    if ((c & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (c & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  if (cp >= 0x80 && cp <= 0x9F) return 0;  // C1 controls (e.g. U+009B CSI) drive terminals too
  if (cp == 0xFEFF) return 0;              // an invisible byte-order mark is shown as bytes
  return len;
}

std::string trimmed(std::string_view text) {
  std::size_t b = 0, e = text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
  return std::string(text.substr(b, e - b));
}

template <class I>
I parse_whole_integer(std::string_view text, const InputError::Where& where, I lo, I hi) {
  const std::string t = trimmed(text);
  const std::string allowed = fmt::format("an integer {}", range_text(lo, hi));
  I v{};
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (!t.empty() && t[0] == '+') ++first;  // from_chars takes no '+'
  const auto r = std::from_chars(first, last, v);
  if (t.empty() || r.ec == std::errc::invalid_argument || r.ptr != last) {
    if (!t.empty() && t[0] == '-' && std::is_unsigned_v<I> && t.find_first_not_of("0123456789", 1) == std::string::npos)
      throw InputError(where, std::string(text), "negative", allowed);
    throw InputError(where, std::string(text), "not an integer", allowed);
  }
  if (r.ec == std::errc::result_out_of_range) throw InputError(where, std::string(text), "out of range", allowed);
  if (v < lo || v > hi) throw InputError(where, std::string(text), "out of range", allowed);
  return v;
}

}  // namespace

InputError::InputError(Where where, std::string value, std::string problem, std::string allowed)
    : std::runtime_error(compose(where, value, problem, allowed)),
      where_(std::move(where)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

std::string printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const std::size_t n = max_bytes == 0 ? text.size() : std::min(text.size(), max_bytes);
  out.reserve(n + 16);
  for (std::size_t i = 0; i < n;) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b >= 0x20 && b < 0x7F) {
      out += static_cast<char>(b);
      ++i;
    } else if (b == '\n') {
      out += "\\n", ++i;
    } else if (b == '\r') {
      out += "\\r", ++i;
    } else if (b == '\t') {
      out += "\\t", ++i;
    } else if (const std::size_t len = b >= 0x80 ? utf8_length(text, i) : 0; len > 0 && i + len <= n) {
      out.append(text.substr(i, len));
      i += len;
    } else {
      out += fmt::format("\\x{:02X}", b);
      ++i;
    }
  }
  if (n < text.size()) out += fmt::format("... ({} bytes)", text.size());
  return out;
}

double parse_finite_double(const std::string& text, const InputError::Where& where) {
  return parse_real(text, where, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
}

double parse_real(std::string_view text, const InputError::Where& where, double lo, double hi, bool allow_inf) {
  const std::string t = trimmed(text);
  const std::string range = range_text(lo, hi);
  const std::string allowed = fmt::format("{}{}{}", allow_inf ? "a number or inf" : "a finite number",
                                          range == "(any)" ? "" : " ", range == "(any)" ? "" : range);
  double v = 0;
  const std::string lower = [&] {
    std::string s = t;
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }();
  if (lower == "inf" || lower == "+inf" || lower == "infinity" || lower == "+infinity" || lower == "-inf" ||
      lower == "-infinity") {
    if (!allow_inf) throw InputError(where, std::string(text), "not finite", allowed);
    v = lower[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  } else {
    const char* first = t.data();
    const char* last = t.data() + t.size();
    if (!t.empty() && t[0] == '+') ++first;
    const auto r = std::from_chars(first, last, v, std::chars_format::general);
    if (t.empty() || r.ec == std::errc::invalid_argument || r.ptr != last)
      throw InputError(where, std::string(text), "not a number", allowed);
    if (r.ec == std::errc::result_out_of_range || std::isnan(v) || std::isinf(v)) {
      // from_chars parses "nan" and overflowing literals; neither is a usable value here
      throw InputError(where, std::string(text), std::isnan(v) ? "not finite (NaN)" : "not finite", allowed);
    }
  }
  if (!(v >= lo && v <= hi)) throw InputError(where, std::string(text), "out of range", allowed);
  return v;
}

long long parse_integer(std::string_view text, const InputError::Where& where, long long lo, long long hi) {
  return parse_whole_integer<long long>(text, where, lo, hi);
}

std::uint64_t parse_unsigned(std::string_view text, const InputError::Where& where, std::uint64_t lo, std::uint64_t hi) {
  return parse_whole_integer<std::uint64_t>(text, where, lo, hi);
}

bool parse_bool(std::string_view text, const InputError::Where& where) {
  const std::string t = trimmed(text);
  if (t == "true" || t == "yes" || t == "1") return true;
  if (t == "false" || t == "no" || t == "0") return false;
  throw InputError(where, std::string(text), "not a boolean", "true|false");
}

std::string range_text(long long lo, long long hi) {
  constexpr long long kMin = std::numeric_limits<long long>::min(), kMax = std::numeric_limits<long long>::max();
  if (lo == kMin && hi == kMax) return "(any)";
  if (hi == kMax) return fmt::format(">= {}", lo);
  if (lo == kMin) return fmt::format("<= {}", hi);
  return fmt::format("[{}, {}]", lo, hi);
}

std::string range_text(std::uint64_t lo, std::uint64_t hi) {
  if (hi == std::numeric_limits<std::uint64_t>::max()) return fmt::format("[{}, 2^64-1]", lo);
  return fmt::format("[{}, {}]", lo, hi);
}

std::string range_text(double lo, double hi) {
  const bool no_lo = std::isinf(lo) || lo <= -std::numeric_limits<double>::max();
  const bool no_hi = std::isinf(hi) || hi >= std::numeric_limits<double>::max();
  if (no_lo && no_hi) return "(any)";
  if (no_hi) return fmt::format(">= {}", lo);
  if (no_lo) return fmt::format("<= {}", hi);
  return fmt::format("[{}, {}]", lo, hi);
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
