#pragma once
/// @file text_file.hpp
/// Reading a whole text file (a scene, an environment, a URDF or SRDF document) with the
/// same error as every other cdist reader when it cannot be read.

#include <string>

namespace cdist {

/// The contents of the file at `path`.
/// @param[in] what what the file should be, for the message (e.g. "scene file")
/// @throws Error FileNotFound: "PATH: is a directory, not a WHAT" or "PATH: cannot open the
///         WHAT (does it exist?)".
std::string readTextFile(const std::string& path, const std::string& what);

}  // namespace cdist
