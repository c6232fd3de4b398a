// readTextFile (cdist/text_file.hpp).
#include <cdist/error.hpp>
#include <cdist/text_file.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace cdist {

std::string readTextFile(const std::string& path, const std::string& what) {
  // An ifstream opens a directory without complaint and then reads nothing: say so instead.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(ErrorCode::FileNotFound, path + ": is a directory, not a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::FileNotFound, path + ": cannot open the " + what + " (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace cdist
