#pragma once
/// @file output_file.hpp
/// Writing a command's complete result, never a partial one (FORMATS.md): the caller builds
/// the whole text first; a file is written to a temporary beside it and renamed into place,
/// so that a failure leaves either the old file or none, never a truncated one.

#include <string>
#include <vector>

namespace cdist::cli {

/// An input file of a command, for checkOutput: the option that names it, and its path.
struct InputFile {
  std::string option;  ///< e.g. "--poses"
  std::string path;    ///< as given ("" : not given, skipped)
};

/// Checks, before any work, that `path` (the --output file; "" for stdout: nothing to check)
/// can be written as writeResult writes it, and that doing so would not replace one of the
/// command's input files.
/// @throws Error InvalidArgument when the output names a directory, a loop of symbolic links,
///         or the same existing regular file as one of `inputs` (std::filesystem::equivalent:
///         through symbolic or hard links too; the message names both); FileNotFound when it
///         names an existing regular file that the user may not write (permission denied).
void checkOutput(const std::string& path, const std::vector<InputFile>& inputs);

/// Writes `text` to the file `path` atomically (temporary file in the same folder, flushed,
/// then renamed over `path`), or to stdout when `path` is empty. A replaced file keeps its
/// permissions; a symbolic link is followed (the file it names is replaced); a device or FIFO
/// (e.g. /dev/null) is written into directly, never replaced, and /dev/stdout, /dev/stderr,
/// /dev/fd/N, /proc/self/fd/N write to that descriptor of this process.
/// An existing regular file that the user may not write (access(2) with the effective user:
/// mode 0444 for its owner, say) is not replaced, as `cp` and shell redirection refuse it.
/// @throws Error FileNotFound (the folder does not exist or is not writable, or the file is
///         not writable), InvalidArgument (a directory, a loop of symbolic links) or
///         UnreadableFile (a write error); no temporary file is left behind.
void writeResult(const std::string& path, const std::string& text);

}  // namespace cdist::cli
