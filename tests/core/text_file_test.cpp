// readTextFile (cdist/text_file.hpp): the contents, or one FileNotFound naming the path.
#include <cdist/error.hpp>
#include <cdist/text_file.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace cdist {
namespace {

void expectNotFound(const std::string& path, const std::string& message) {
  try {
    readTextFile(path, "scene file");
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_EQ(std::string(e.what()), path + message);
  }
}

TEST(TextFile, ReadsTheWholeFileOrNamesWhyNot) {
  const auto dir = std::filesystem::temp_directory_path() / ("cdist_text_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.json").string();
  std::ofstream(path, std::ios::binary) << "{\"a\":\n1}";
  EXPECT_EQ(readTextFile(path, "scene file"), "{\"a\":\n1}");
  expectNotFound((dir / "missing.json").string(), ": cannot open the scene file (does it exist?)");
  expectNotFound(dir.string(), ": is a directory, not a scene file");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cdist
