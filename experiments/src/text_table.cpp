#include "pickopt/experiments/text_table.hpp"

#include <algorithm>
#include <sstream>

namespace pickopt::experiments {

std::string TextTable::str() const {
  std::vector<std::size_t> width(header_.size(), 0);
  auto grow = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < r.size() && i < width.size(); ++i) width[i] = std::max(width[i], r[i].size());
  };
  grow(header_);
  for (const auto& r : rows_) grow(r);
  std::ostringstream os;
  auto emit = [&](const std::vector<std::string>& r) {
    std::string line;
    for (std::size_t i = 0; i < width.size(); ++i) {
      const std::string cell = i < r.size() ? r[i] : "";
      if (i) line += "  ";
      if (i == 0) line += cell + std::string(width[i] - cell.size(), ' ');
      else line += std::string(width[i] - cell.size(), ' ') + cell;
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    os << line << "\n";
  };
  emit(header_);
  std::size_t total = 0;
  for (auto w : width) total += w;
  os << std::string(total + 2 * (width.size() - 1), '-') << "\n";
  for (const auto& r : rows_) emit(r);
  return os.str();
}

std::string TextTable::markdown() const {
  auto cell = [](std::string s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::ostringstream os;
  os << "|";
  for (const auto& h : header_) os << " " << cell(h) << " |";
  os << "\n|";
  for (std::size_t i = 0; i < header_.size(); ++i) os << (i == 0 ? "---|" : "---:|");
  os << "\n";
  for (const auto& r : rows_) {
    os << "|";
    for (std::size_t i = 0; i < header_.size(); ++i) os << " " << cell(i < r.size() ? r[i] : "") << " |";
    os << "\n";
  }
  return os.str();
}

std::string latex_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '\\': out += "\\textbackslash{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '{': case '}': case '$': case '&': case '#': case '_': case '%':
        out += '\\';
        out += c;
        break;
      default: out += c;
    }
  }
  return out;
}

std::string TextTable::latex() const {
  std::ostringstream os;
  os << "\\begin{tabular}{l" << std::string(header_.empty() ? 0 : header_.size() - 1, 'r') << "}\n\\toprule\n";
  auto emit = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < header_.size(); ++i) os << (i ? " & " : "") << latex_escape(i < r.size() ? r[i] : "");
    os << " \\\\\n";
  };
  emit(header_);
  os << "\\midrule\n";
  for (const auto& r : rows_) emit(r);
  os << "\\bottomrule\n\\end{tabular}\n";
  return os.str();
}

}  // namespace pickopt::experiments
