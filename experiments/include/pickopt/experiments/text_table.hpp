#pragma once
// An aligned plain-text table for people (the JSON formats are the machine contract). Library code (reports,
// the run summary) uses it without the command-line parser.
#include <string>
#include <vector>

namespace pickopt::experiments {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  /// First column left-aligned, the others right-aligned, a dashed rule under the header.
  std::string str() const;
  /// GitHub Markdown (first column left-aligned, the others right-aligned).
  std::string markdown() const;
  /// A LaTeX tabular with booktabs rules; cells are escaped.
  std::string latex() const;
  const std::vector<std::string>& header() const { return header_; }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// `text` with LaTeX's special characters escaped (\ { } $ & # ^ _ % ~).
std::string latex_escape(const std::string& text);

}  // namespace pickopt::experiments
