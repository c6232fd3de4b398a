// readTextFile (cdist/text_file.hpp).
#include <cdist/error.hpp>
#include <cdist/text_file.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cdist {
namespace {

// "a FIFO", "a character device", ... for a message about a file that is not regular.
std::string kindOf(std::filesystem::file_type type) {
  switch (type) {
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    case std::filesystem::file_type::socket: return "a socket";
    default: return "neither a file nor a directory";
  }
}

}  // namespace

void requireReadableFile(const std::string& path, const std::string& what, bool allow_pipe) {
  if (path.empty()) throw Error(ErrorCode::FileNotFound, "empty file name (no " + what + " given)");
  // An ifstream opens a directory without complaint and then reads nothing, and /dev/zero
  // never ends: say so instead, before opening.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec) throw Error(ErrorCode::FileNotFound, path + ": cannot open the " + what + ": " + ec.message());
  if (std::filesystem::is_directory(status))
    throw Error(ErrorCode::FileNotFound, path + ": is a directory (the " + what + " must be a file)");
  const bool pipe = status.type() == std::filesystem::file_type::fifo;
  if (!std::filesystem::is_regular_file(status) && !(pipe && allow_pipe))
    throw Error(ErrorCode::FileNotFound, path + ": not a regular file (" + kindOf(status.type()) + ")");
}

std::ifstream openInputFile(const std::string& path, const std::string& what, bool allow_pipe) {
  requireReadableFile(path, what, allow_pipe);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(ErrorCode::FileNotFound,
                path + ": cannot open the " + what + (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
  return in;
}

std::string readTextFile(const std::string& path, const std::string& what) {
  std::ifstream in = openInputFile(path, what, true);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace cdist
