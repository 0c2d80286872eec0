#pragma once
// Safe output files. Every file pickopt writes goes through here: the path is checked before any work is
// done, and the contents land through a temporary file created exclusively (O_EXCL, unpredictable name,
// never following a link) in the destination directory, synced, then renamed over the target; the temporary
// file is removed on every failure path, so an interrupted or failed write leaves nothing half-written.
#include <string>

#include "pickopt/core/errors.hpp"

namespace pickopt {

/// Refuse an output path up front (InputError at `where`, value = the path): empty, an existing directory,
/// a path ending in '/', a parent that does not exist or is not a directory, or a parent we cannot write to.
void check_output_path(const std::string& path, const InputError::Where& where);

/// Write `contents` to `path` atomically (see the file comment). The new file gets mode 0666 & ~umask (or the
/// mode of the file it replaces). Errors: InputError for a bad path (as check_output_path), InfeasibleError
/// when the write itself fails (disk full, I/O error), naming the path and the system's reason.
void write_file_atomically(const std::string& path, const std::string& contents, const InputError::Where& where);

}  // namespace pickopt
