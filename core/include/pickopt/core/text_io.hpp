#pragma once
// Small text helpers shared by the file readers (CSV, TSPLIB, YAML loaders): trimming, case folding, line and cell
// splitting, and reading a whole file with an InputError that names the path.
#include <string>
#include <vector>

namespace pickopt {

/// `s` without leading and trailing whitespace (std::isspace).
std::string trim(const std::string& s);
/// ASCII lower-case / upper-case copy of `s`.
std::string to_lower(std::string s);
std::string to_upper(std::string s);

/// Lines without their terminators (\n, \r\n or \r); line k of the file is element k-1. A final line without
/// a terminator is kept; a trailing terminator does not add an empty line.
std::vector<std::string> split_lines(const std::string& text);

/// Cells of `line` split on `delimiter`, each trimmed; "a,,b," gives {"a", "", "b", ""} and "" gives {""}.
std::vector<std::string> split_trimmed(const std::string& line, char delimiter);

/// The bytes of the file at `path`. Throws InputError at {path, 0, key} with the path as the value when it is a
/// directory ("is a directory, not a <what>") or cannot be opened ("cannot open <what>"); `allowed` says what is expected.
std::string read_text_file(const std::string& path, const std::string& what, const std::string& allowed,
                           const std::string& key = "file");

}  // namespace pickopt
