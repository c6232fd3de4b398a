#pragma once
/// @file output_file.hpp
/// Writing a command's complete result, never a partial one (FORMATS.md): the caller builds
/// the whole text first; a file is written to a temporary beside it and renamed into place,
/// so that a failure leaves either the old file or none, never a truncated one.

#include <string>

namespace cdist::cli {

/// Writes `text` to the file `path` atomically (temporary file in the same folder, flushed,
/// then renamed over `path`), or to stdout when `path` is empty. A replaced file keeps its
/// permissions; a symbolic link is followed (the file it names is replaced); a device or FIFO
/// (e.g. /dev/null) is written into directly, never replaced, and /dev/stdout, /dev/stderr,
/// /dev/fd/N, /proc/self/fd/N write to that descriptor of this process.
/// @throws Error FileNotFound (the folder does not exist or is not writable) or
///         UnreadableFile (a write error); no temporary file is left behind.
void writeResult(const std::string& path, const std::string& text);

}  // namespace cdist::cli
