#pragma once
// Shared harness for the libFuzzer targets in fuzz/ (one reader per target; see fuzz/README.md).
//
// Oracle: a reader given arbitrary bytes must either return a result or throw pickopt::InputError /
// pickopt::InfeasibleError. Anything else is a finding and aborts, so libFuzzer saves the input:
//  * any other exception (std::bad_alloc, std::out_of_range, YAML::Exception, nlohmann::json::exception, ...):
//    its dynamic type and what() are printed, then abort();
//  * crashes and sanitizer reports (ASan, UBSan with halt_on_error=1, LeakSanitizer), stack overflow;
//  * hangs (-timeout) and memory beyond -rss_limit_mb / -malloc_limit_mb;
//  * an InputError message line with a raw control byte or longer than kMaxMessageBytes (errors.hpp promises that
//    every echoed value goes through printable() and is cut);
//  * a documented property of the result that does not hold (require()).
//
// Known findings can be stepped over while the library fix is pending: set PICKOPT_FUZZ_SKIP_KNOWN=1 and the
// target tolerates exactly the findings listed in its `kKnown` table / skips the inputs its `skip_known_input()`
// recognises (TEMPORARY; each entry names its finding in fuzz/README.md). Without that variable the targets are
// strict, which is what CI runs.
#include <cxxabi.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "pickopt/core/errors.hpp"

// UBSan is compiled in recoverable mode by the preset's -fsanitize=undefined: stop at the first report so that
// libFuzzer records it as a crash. (Both may still be overridden with UBSAN_OPTIONS / ASAN_OPTIONS.)
extern "C" __attribute__((used, visibility("default"))) const char* __ubsan_default_options() {
  return "halt_on_error=1:print_stacktrace=1:print_summary=1";
}
extern "C" __attribute__((used, visibility("default"))) const char* __asan_default_options() {
  return "detect_leaks=1:print_summary=1";
}

namespace pickopt_fuzz {

inline constexpr std::size_t kMaxMessageBytes = 16 * 1024;

/// A finding the target may step over when PICKOPT_FUZZ_SKIP_KNOWN=1 (TEMPORARY, until the library is fixed).
struct Known {
  const char* id;             ///< finding id in fuzz/README.md, e.g. "F3"
  const char* type_contains;  ///< substring of the demangled exception type
  const char* what_contains;  ///< substring of what() ("" = any)
};

inline bool skip_known() {
  static const bool on = [] {
    const char* v = std::getenv("PICKOPT_FUZZ_SKIP_KNOWN");
    return v != nullptr && *v != '\0' && std::strcmp(v, "0") != 0;
  }();
  return on;
}

[[noreturn]] inline void finding(const std::string& kind, std::string_view detail) {
  std::fprintf(stderr, "\n==pickopt-fuzz== FINDING: %s\n==pickopt-fuzz== detail: %s\n", kind.c_str(),
               pickopt::printable(detail, 2000).c_str());
  std::fflush(stderr);
  std::abort();
}

/// A documented property of a reader's result. `known` names a pending finding (fuzz/README.md) that
/// PICKOPT_FUZZ_SKIP_KNOWN=1 steps over.
inline void require(bool ok, const char* property, const char* known = nullptr) {
  if (!ok && !(known != nullptr && skip_known())) finding("result property violated", property);
}

inline std::string current_exception_type() {
  const std::type_info* t = abi::__cxa_current_exception_type();
  if (t == nullptr) return "(unknown)";
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(t->name(), nullptr, nullptr, &status), std::free);
  return status == 0 && name ? std::string(name.get()) : std::string(t->name());
}

/// Every line of a message: at most kMaxMessageBytes and no raw control byte. A descriptor's several problems
/// (InputErrors) are one problem per line, so '\n' separates lines and is the one control byte allowed.
inline void check_message(const std::exception& e) {
  const std::string_view all = e.what();
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = std::min(all.find('\n', start), all.size());
    const std::string_view m = all.substr(start, end - start);
    if (m.size() > kMaxMessageBytes)
      finding("InputError message line of " + std::to_string(m.size()) + " bytes (echoed input not cut)", m.substr(0, 400));
    for (const char c : m) {
      const auto b = static_cast<unsigned char>(c);
      if (b < 0x20 || b == 0x7F) finding("raw control byte in an InputError message (echoed input not escaped)", all);
    }
    start = end + 1;
  }
}

/// Run one reader call under the oracle above.
template <class F>
void expect_clean(F&& call, const std::vector<Known>& known = {}) {
  try {
    call();
  } catch (const pickopt::InputError& e) {
    check_message(e);
  } catch (const pickopt::InfeasibleError&) {
  } catch (const std::exception& e) {
    const std::string type = current_exception_type();
    if (skip_known())
      for (const auto& k : known)
        if (type.find(k.type_contains) != std::string::npos && std::strstr(e.what(), k.what_contains) != nullptr) return;
    finding("unexpected exception " + type, e.what());
  } catch (...) {
    finding("unexpected exception " + current_exception_type() + " (not a std::exception)", "");
  }
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// For readers that only take a path: the input written to a per-process file under /dev/shm (tmpfs), removed
/// at exit. `name` carries the extension the reader expects (e.g. "poses.json").
class InputFile {
 public:
  explicit InputFile(const std::string& name) {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : "/tmp";
    dir_ = base / ("pickopt-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_, ec);
    path_ = (dir_ / name).string();
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Write the bytes and return the path (aborts when the file cannot be written: a harness problem).
  const std::string& write(const std::uint8_t* data, std::size_t size) const {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr) finding("harness: cannot create the input file", path_);
    if (size > 0 && std::fwrite(data, 1, size, f) != size) finding("harness: cannot write the input file", path_);
    std::fclose(f);
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

}  // namespace pickopt_fuzz
