#pragma once
// Property helpers shared by every test suite (STYLE.md practice 9): write once, use everywhere.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "pickopt/core/errors.hpp"

namespace pickopt::test {

/// A file of ../shared/data (env PICKOPT_SHARED_DATA, else the folder CMake configured); empty when absent.
inline std::string shared_data(const std::string& relative) {
  const char* dir = std::getenv("PICKOPT_SHARED_DATA");
#ifdef PICKOPT_SHARED_DATA_DIR
  if (!dir) dir = PICKOPT_SHARED_DATA_DIR;
#endif
  if (!dir) return {};
  const std::filesystem::path p = std::filesystem::path(dir) / relative;
  return std::filesystem::exists(p) ? p.string() : std::string{};
}

/// Skip the test cleanly when a shared data file is absent.
#define PICKOPT_REQUIRE_DATA(var, relative)                                             \
  const std::string var = ::pickopt::test::shared_data(relative);                       \
  if (var.empty()) GTEST_SKIP() << "shared data " << (relative) << " not found; skipped"

/// Rows of a comma-separated file with a header line, as column name -> cell text (no quoting; empty lines skipped).
inline std::vector<std::map<std::string, std::string>> csv_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ls(line);
    std::map<std::string, std::string> row;
    std::size_t k = 0;
    for (std::string v; std::getline(ls, v, ',') && k < header.size(); ++k) row[header[k]] = v;
    rows.push_back(row);
  }
  return rows;
}

/// The InputError f throws, or nullopt when it throws none (other exceptions propagate).
inline std::optional<InputError> input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

/// Fixture base: a fresh temporary directory per test, <prefix>_<test name>_<pid> under the system temp folder,
/// removed after the test; write(name, text) puts a file in it and returns the file's path.
class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / (prefix_ + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

inline ::testing::AssertionResult poses_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol) {
  const double dt = (a.translation() - b.translation()).norm();
  const double dr = (a.linear() - b.linear()).norm();
  if (dt <= tol && dr <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "poses differ: |dt| = " << dt << " m, |dR|_F = " << dr << " (tol " << tol << ")";
}

inline ::testing::AssertionResult is_rotation(const Eigen::Matrix3d& r, double tol = 1e-9) {
  const double ortho = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (ortho <= tol && std::abs(r.determinant() - 1.0) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "not a rotation: |R^T R - I| = " << ortho << ", det = " << r.determinant();
}

/// `order` holds every value of `expected` exactly once.
inline ::testing::AssertionResult is_permutation_of(std::vector<int> order, std::vector<int> expected) {
  std::sort(order.begin(), order.end());
  std::sort(expected.begin(), expected.end());
  if (order == expected) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "not a permutation of the expected ids (" << order.size() << " vs "
                                       << expected.size() << " entries)";
}

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Run the built pickopt executable (env PICKOPT_EXE, else the path CMake compiled in) with shell-quoted
/// arguments, through /bin/sh -c; `redirect` is appended to the command line as it is (e.g. ">/dev/full", ">&-").
inline CommandResult run_pickopt(const std::vector<std::string>& args, const std::string& redirect = "") {
  const char* exe = std::getenv("PICKOPT_EXE");
#ifdef PICKOPT_EXE_PATH
  if (!exe) exe = PICKOPT_EXE_PATH;
#endif
  CommandResult r;
  if (!exe) {
    ADD_FAILURE() << "run_pickopt: no pickopt executable configured";
    return r;
  }
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("pickopt_err_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                    std::to_string(reinterpret_cast<std::uintptr_t>(&r)));
  std::string cmd = std::string("'") + exe + "'";
  for (const auto& a : args) {
    std::string q;
    for (char c : a) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    cmd += " '" + q + "'";
  }
  cmd += " 2>'" + tmp.string() + "'";
  if (!redirect.empty()) cmd += " " + redirect;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = std::fopen(tmp.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) r.err.append(buf.data(), n);
    std::fclose(f);
  }
  std::filesystem::remove(tmp);
  return r;
}

/// `err` is exactly one line `pickopt: error: ...` (after any `pickopt: warning: ...` lines), with no raw control
/// character in it.
inline ::testing::AssertionResult is_one_error_line(const std::string& err) {
  std::vector<std::string> lines;
  std::stringstream ss(err);
  for (std::string l; std::getline(ss, l);)
    if (l.rfind("pickopt: warning: ", 0) != 0) lines.push_back(l);
  if (err.empty() || err.back() != '\n' || lines.size() != 1 || lines[0].rfind("pickopt: error: ", 0) != 0)
    return ::testing::AssertionFailure() << "not one 'pickopt: error:' line: " << err;
  for (char c : lines[0])
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) return ::testing::AssertionFailure() << "raw control byte in: " << err;
  return ::testing::AssertionSuccess();
}

}  // namespace pickopt::test
