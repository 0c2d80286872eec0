#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pickopt/core/errors.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::cli {

void add_format_option(CLI::App* sub, Format& format, bool allow_yaml) {
  std::map<std::string, Format> names{{"table", Format::Table}, {"json", Format::Json}};
  if (allow_yaml) names.emplace("yaml", Format::Yaml);
  sub->add_option("--format", format, allow_yaml ? "output format: table (people), json (contract), yaml"
                                                 : "output format: table (people) or json (contract)")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->default_str("table");
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / (target.filename().string() + ".tmp-pickopt");
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    if (!os) throw InputError({path, 0, ""}, path, "cannot write output file", "a writable path");
    os << contents;
    os.flush();
    if (!os) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError({path, 0, ""}, path, "writing the output file failed", "a writable path with free space");
    }
  }
  fs::rename(tmp, target);
}

std::vector<double> parse_numbers_option(const std::string& text, const std::string& option, std::size_t count) {
  const auto v = parse_double_list(text, {"command line", 0, option});
  if (count != 0 && v.size() != count)
    throw InputError({"command line", 0, option}, text, "wrong number of values (" + std::to_string(v.size()) + ")",
                     "exactly " + std::to_string(count) + " comma-separated numbers");
  return v;
}

std::string Table::str() const {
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

}  // namespace pickopt::cli
