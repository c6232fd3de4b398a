// Atomic result files: temporary + rename (POSIX rename replaces the target atomically).
#include "output_file.hpp"

#include <cdist/error.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <unistd.h>

namespace cdist::cli {
namespace {

// Writes all of `text` to the descriptor; false on any error.
bool writeAll(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

// A device or FIFO (/dev/null, /dev/stdout, a named pipe) is written into directly: renaming
// a temporary over it would replace it by a regular file (with root rights, even /dev/null).
void writeIntoSpecialFile(const std::string& path, const std::string& target, const std::string& text) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw Error(ErrorCode::FileNotFound, path + ": cannot open the output file: " + std::strerror(errno));
  const bool ok = writeAll(fd, text);
  int write_errno = errno;
  const bool closed = ::close(fd) == 0;
  if (ok && !closed) write_errno = errno;
  if (!ok || !closed)
    throw Error(ErrorCode::UnreadableFile, path + ": cannot write the output file: " + std::strerror(write_errno));
}

// The descriptor that /dev/stdout, /dev/stderr, /dev/fd/N or /proc/self/fd/N names, or -1.
int descriptorOf(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::string p(prefix);
    if (path.size() <= p.size() || path.compare(0, p.size(), p) != 0) continue;
    int n = 0;
    for (std::size_t i = p.size(); i < path.size(); ++i) {
      if (path[i] < '0' || path[i] > '9' || n > 100000) return -1;
      n = 10 * n + (path[i] - '0');
    }
    return n;
  }
  return -1;
}

}  // namespace

void writeResult(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) throw Error(ErrorCode::UnreadableFile, "cannot write the result to stdout");
    return;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorCode::InvalidArgument, path + ": is a directory; give a file name for --output");

  // A symbolic link is followed: the file it names is replaced and the link stays a link.
  // A path naming one of this process's descriptors (/dev/stdout, /proc/self/fd/1, ...) is
  // written to that descriptor: its "file" may be a regular file that the shell opened, and
  // must not be replaced.
  std::filesystem::path target(path);
  for (int hop = 0; hop < 40; ++hop) {
    const int descriptor = descriptorOf(target.string());
    if (descriptor >= 0) {
      if (!writeAll(descriptor, text))
        throw Error(ErrorCode::UnreadableFile, path + ": cannot write the output: " + std::strerror(errno));
      return;
    }
    if (!std::filesystem::is_symlink(std::filesystem::symlink_status(target, ec))) break;
    const std::filesystem::path link = std::filesystem::read_symlink(target, ec);
    if (ec) break;
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
  struct stat existing {};
  const bool exists = ::stat(target.c_str(), &existing) == 0;
  if (exists && !S_ISREG(existing.st_mode)) {
    writeIntoSpecialFile(path, target.string(), text);
    return;
  }

  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string pattern = (folder / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw Error(ErrorCode::FileNotFound, path + ": cannot create the output file: " + std::strerror(errno));
  const std::string temp(name.data());
  // mkstemp creates the file 0600: a replaced file keeps its permissions, a new one gets the
  // usual ones (umask applies).
  if (exists) {
    ::fchmod(fd, existing.st_mode & 07777);
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
  }

  const bool ok = writeAll(fd, text) && ::fsync(fd) == 0;
  int write_errno = errno;
  const bool closed = ::close(fd) == 0;
  if (ok && !closed) write_errno = errno;
  if (!ok || !closed) {
    ::unlink(temp.c_str());
    throw Error(ErrorCode::UnreadableFile, path + ": cannot write the output file: " + std::strerror(write_errno));
  }
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int rename_errno = errno;
    ::unlink(temp.c_str());
    throw Error(ErrorCode::UnreadableFile, path + ": cannot write the output file: " + std::strerror(rename_errno));
  }
}

}  // namespace cdist::cli
