#pragma once
// Small text helpers shared by the file readers (CSV, TSPLIB, YAML loaders): trimming, case folding, line and cell
// splitting, reading a whole file with an InputError that names the path, bounded nesting, and name suggestions.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "pickopt/core/errors.hpp"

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

/// `text` without a leading UTF-8 byte-order mark (spreadsheets write one).
std::string_view strip_bom(std::string_view text);

/// Offset of the first byte of `text` that does not start a valid UTF-8 sequence (or is NUL), npos when none.
std::size_t invalid_utf8_offset(std::string_view text);

/// Largest input file a reader accepts (the biggest shipped TSPLIB file is 0.1 MB; pr2392 with coordinates 0.1 MB).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{256} << 20;

/// The bytes of the file at `path`, without a leading UTF-8 byte-order mark: every reader goes through here.
/// Throws InputError at {path, 0, key} with the path as the value when it is a directory ("is a directory, not a
/// <what>"), cannot be opened ("cannot open <what>"), or is larger than kMaxInputFileBytes; `allowed` says what is expected.
std::string read_text_file(const std::string& path, const std::string& what, const std::string& allowed,
                           const std::string& key = "file");

/// Deepest nesting of JSON arrays/objects (or YAML flow collections) any reader accepts; real files use < 10.
inline constexpr int kMaxNestingDepth = 64;
/// Refuse text whose bracket nesting ([ and {, outside quoted strings) exceeds `max_depth`, before a parser
/// recurses into it: InputError at the line where the limit is crossed.
void check_nesting_depth(std::string_view text, const std::string& source, int max_depth = kMaxNestingDepth);

/// "; did you mean 'x'?" for the name in `names` nearest to `word` (edit distance <= max(2, |word| / 3)),
/// or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& names);

}  // namespace pickopt
