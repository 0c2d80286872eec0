// Safe output files (see file_output.hpp): mkstemp-style exclusive temporary file, fsync, rename.
#include "pickopt/core/file_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

namespace pickopt {
namespace {

mode_t process_umask() {
  static const mode_t mask = [] {  // read once: umask() can only be read by setting it
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

std::string parent_of(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string parent = p.parent_path().string();
  return parent.empty() ? std::string(".") : parent;
}

std::string system_reason(int err) { return std::strerror(err); }

}  // namespace

void check_output_path(const std::string& path, const InputError::Where& where) {
  if (path.empty()) throw InputError(where, "", "empty output path ('')", "a file path");
  if (path.back() == '/') throw InputError(where, path, "output path names a directory", "a file path (not ending in '/')");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(where, path, "output path is a directory", "a file path inside it, e.g. " + path + "/out");
  const std::string parent = parent_of(path);
  if (::stat(parent.c_str(), &st) != 0)
    throw InputError(where, path, "the output file's directory does not exist", "a path in an existing directory");
  if (!S_ISDIR(st.st_mode)) throw InputError(where, path, "the output file's parent is not a directory", "a path in an existing directory");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw InputError(where, path, "cannot write in the output file's directory (" + system_reason(errno) + ")",
                     "a path in a writable directory");
}

void write_file_atomically(const std::string& path, const std::string& contents, const InputError::Where& where) {
  check_output_path(path, where);
  const std::filesystem::path target(path);
  // mkstemp: O_CREAT | O_EXCL with a random suffix; an existing file or planted link makes it pick another name
  const std::string pattern = fmt::format("{}/.{}.pickopt-XXXXXX", parent_of(path), target.filename().string());
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InfeasibleError("cannot create a temporary file beside " + printable(path) + ": " + system_reason(errno));
  const std::string tmp(name.data());
  auto fail = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InfeasibleError(what + " " + printable(path) + " failed: " + system_reason(err));
  };
  struct stat old {};
  const mode_t mode = (::lstat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode)) ? (old.st_mode & 07777) : (0666 & ~process_umask());
  if (::fchmod(fd, mode) != 0) fail("setting the mode of", errno);
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t w = ::write(fd, contents.data() + done, contents.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("writing", errno);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) fail("syncing", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InfeasibleError("writing " + printable(path) + " failed: " + system_reason(err));
  }
  // rename() replaces a link at `path` itself, never the file it points to
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InfeasibleError("replacing " + printable(path) + " failed: " + system_reason(err));
  }
  const int dir = ::open(parent_of(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {  // make the rename durable; a failure here cannot undo it, so it is not an error
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace pickopt
