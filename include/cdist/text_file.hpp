#pragma once
/// @file text_file.hpp
/// Reading a whole input file (a scene, an environment, a URDF or SRDF document) with the
/// same errors as every other cdist reader when it cannot be read.

#include <fstream>
#include <string>

namespace cdist {

/// Checks, before opening, that `path` names something that can be read as a whole file: a
/// regular file, or (with `allow_pipe`) a pipe — `--scene <(generate)` in a shell — which is
/// read once, as it streams. A device (/dev/zero never ends), a socket or a directory is
/// refused.
/// @param[in] what what the file should be, for the message (e.g. "scene file")
/// @throws Error FileNotFound: "empty file name (no WHAT given)", "PATH: cannot open the WHAT:
///         REASON" (e.g. No such file or directory), "PATH: is a directory (the WHAT must be a
///         file)", "PATH: not a regular file (a character device)".
void requireReadableFile(const std::string& path, const std::string& what, bool allow_pipe);

/// Opens `path` for reading in binary mode after requireReadableFile(path, what, allow_pipe).
/// @throws Error FileNotFound as requireReadableFile, or "PATH: cannot open the WHAT: REASON"
///         (e.g. Permission denied).
std::ifstream openInputFile(const std::string& path, const std::string& what, bool allow_pipe);

/// The contents of the file at `path` (a regular file or a pipe, see requireReadableFile).
/// @param[in] what what the file should be, for the message (e.g. "scene file")
/// @throws Error FileNotFound as requireReadableFile, or "PATH: cannot open the WHAT: REASON".
std::string readTextFile(const std::string& path, const std::string& what);

}  // namespace cdist
