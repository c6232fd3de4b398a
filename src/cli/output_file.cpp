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

// What an --output path names once symbolic links are followed.
struct OutputTarget {
  int descriptor = -1;          // >= 0: /dev/stdout, /dev/fd/N, ...: write to this descriptor
  std::filesystem::path file;   // otherwise: the file to write or replace
  bool exists = false;          // `file` exists (then `status` is its stat)
  struct stat status {};
};

// Follows `path` to what it names, and refuses what the write would get wrong: a directory,
// a loop of symbolic links (which the rename would replace by a regular file), and an
// existing regular file that the user may not write (rename only needs the folder's
// permission, and would replace a write-protected file, which cp or `>` refuse).
OutputTarget resolveOutput(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorCode::InvalidArgument, path + ": is a directory; give a file name for --output");

  // A symbolic link is followed: the file it names is replaced and the link stays a link.
  // A path naming one of this process's descriptors (/dev/stdout, /proc/self/fd/1, ...) is
  // written to that descriptor: its "file" may be a regular file that the shell opened, and
  // must not be replaced.
  constexpr int kMaxLinks = 40;  // Linux's MAXSYMLINKS
  OutputTarget out;
  std::filesystem::path target(path);
  for (int hop = 0;; ++hop) {
    out.descriptor = descriptorOf(target.string());
    if (out.descriptor >= 0) return out;
    if (!std::filesystem::is_symlink(std::filesystem::symlink_status(target, ec))) break;
    if (hop == kMaxLinks)
      throw Error(ErrorCode::InvalidArgument, path + ": cannot write the output file: " + std::strerror(ELOOP) +
                                                  " (a loop of symbolic links?)");
    const std::filesystem::path link = std::filesystem::read_symlink(target, ec);
    if (ec)
      throw Error(ErrorCode::FileNotFound, path + ": cannot follow the symbolic link " + target.string() + ": " +
                                               ec.message());
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
  out.file = target;
  out.exists = ::stat(target.c_str(), &out.status) == 0;
  if (out.exists && S_ISREG(out.status.st_mode) && ::faccessat(AT_FDCWD, target.c_str(), W_OK, AT_EACCESS) != 0)
    throw Error(ErrorCode::FileNotFound, path + ": cannot replace the output file: " + std::strerror(errno));
  return out;
}

}  // namespace

void checkOutput(const std::string& path, const std::vector<InputFile>& inputs) {
  if (path.empty()) return;
  const OutputTarget out = resolveOutput(path);
  // Only a regular file is replaced; a device, FIFO or descriptor is written into.
  if (out.descriptor >= 0 || !out.exists || !S_ISREG(out.status.st_mode)) return;
  for (const InputFile& input : inputs) {
    std::error_code ec;
    if (!input.path.empty() && std::filesystem::equivalent(out.file, input.path, ec))
      throw Error(ErrorCode::InvalidArgument, path + ": --output names the same file as " + input.option + " " +
                                                  input.path + " (refusing to replace an input file)");
  }
}

void writeResult(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) throw Error(ErrorCode::UnreadableFile, "cannot write the result to stdout");
    return;
  }
  const OutputTarget out = resolveOutput(path);
  if (out.descriptor >= 0) {
    if (!writeAll(out.descriptor, text))
      throw Error(ErrorCode::UnreadableFile, path + ": cannot write the output: " + std::strerror(errno));
    return;
  }
  const std::filesystem::path& target = out.file;
  const bool exists = out.exists;
  const struct stat& existing = out.status;
  if (exists && !S_ISREG(existing.st_mode)) {
    writeIntoSpecialFile(path, target.string(), text);
    return;
  }

  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  // The temporary beside the target: "." + its name (cut to 200 bytes, so that the 12 added
  // bytes stay within NAME_MAX = 255 for any valid name) + ".tmp.XXXXXX".
  std::string pattern = (folder / ("." + target.filename().string().substr(0, 200) + ".tmp.XXXXXX")).string();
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
