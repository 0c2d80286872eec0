// Shared text helpers for the file readers (see text_io.hpp).
#include "pickopt/core/text_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pickopt/core/errors.hpp"

namespace pickopt {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string to_lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string to_upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back(cur);
      cur.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::vector<std::string> split_trimmed(const std::string& line, char delimiter) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == delimiter) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::string_view strip_bom(std::string_view text) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.remove_prefix(3);
  return text;
}

std::string read_text_file(const std::string& path, const std::string& what, const std::string& allowed, const std::string& key) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError({path, 0, key}, path, "is a directory, not a " + what, allowed);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const bool exists = std::filesystem::exists(path, ec);
    throw InputError({path, 0, key}, path, exists ? "cannot open " + what : "cannot open " + what + ": file not found", allowed);
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxInputFileBytes)
    throw InputError({path, 0, key}, std::to_string(size) + " bytes", what + " too large",
                     "at most " + std::to_string(kMaxInputFileBytes >> 20) + " MiB");
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputFileBytes)  // a pipe or special file has no size up front
      throw InputError({path, 0, key}, "more than " + std::to_string(kMaxInputFileBytes) + " bytes", what + " too large",
                       "at most " + std::to_string(kMaxInputFileBytes >> 20) + " MiB");
  }
  if (in.bad()) throw InputError({path, 0, key}, path, "reading the " + what + " failed", allowed);
  const std::string_view body = strip_bom(text);
  if (body.size() != text.size()) text.erase(0, 3);
  return text;
}

std::size_t invalid_utf8_offset(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b == 0) return i;
    if (b < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned cp = 0, min = 0;
    if (b >= 0xC2 && b <= 0xDF) len = 2, cp = b & 0x1Fu, min = 0x80;
    else if (b >= 0xE0 && b <= 0xEF) len = 3, cp = b & 0x0Fu, min = 0x800;
    else if (b >= 0xF0 && b <= 0xF4) len = 4, cp = b & 0x07u, min = 0x10000;
    else return i;
    if (i + len > s.size()) return i;
    for (std::size_t k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (c & 0x3Fu);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
    i += len;
  }
  return std::string_view::npos;
}

void check_nesting_depth(std::string_view text, const std::string& source, int max_depth) {
  int depth = 0, line = 1;
  bool in_string = false, escaped = false;
  char quote = 0;
  for (char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\' && quote == '"') escaped = true;
      else if (c == quote) in_string = false;
      continue;
    }
    if (c == '"') {  // only double quotes: an apostrophe in a YAML plain scalar is not a string
      in_string = true;
      quote = c;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw InputError({source, line, "nesting"}, "more than " + std::to_string(max_depth) + " levels",
                         "nested too deeply", "at most " + std::to_string(max_depth) + " levels of [ ] / { }");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& names) {
  const std::string w = to_lower(word);
  std::size_t best = std::string::npos;
  std::string best_name;
  for (const auto& name : names) {
    const std::string n = to_lower(name);
    // Levenshtein distance, two rows
    std::vector<std::size_t> prev(n.size() + 1), cur(n.size() + 1);
    for (std::size_t j = 0; j <= n.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= w.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= n.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (w[i - 1] == n[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    if (prev[n.size()] < best) {
      best = prev[n.size()];
      best_name = name;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, w.size() / 3);
  if (best_name.empty() || best > limit || best_name == word) return "";
  return "; did you mean '" + best_name + "'?";
}

}  // namespace pickopt
