// readTextFile (cdist/text_file.hpp): the contents, or one FileNotFound naming the path.
#include <cdist/error.hpp>
#include <cdist/text_file.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <sys/stat.h>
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
  expectNotFound((dir / "missing.json").string(), ": cannot open the scene file: No such file or directory");
  expectNotFound(path + "/b.json", ": cannot open the scene file: Not a directory");
  expectNotFound(dir.string(), ": is a directory (the scene file must be a file)");
  expectNotFound("", "empty file name (no scene file given)");
  std::filesystem::remove_all(dir);
}

// A pipe (`--scene <(generate)`) is read once, as it streams; a device is refused before
// opening (/dev/zero never ends). Were the test to block, SIGALRM would end it.
TEST(TextFile, PipesAreReadDevicesAreRefused) {
  ::alarm(60);
  const auto dir = std::filesystem::temp_directory_path() / ("cdist_text_fifo_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "pipe.json").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << "{\"streamed\": 1}"; });
  EXPECT_EQ(readTextFile(fifo, "scene file"), "{\"streamed\": 1}");
  writer.join();
  expectNotFound("/dev/zero", ": not a regular file (a character device)");
  EXPECT_THROW(requireReadableFile(fifo, "model file", false), Error);  // where a pipe cannot serve
  std::filesystem::remove_all(dir);
  ::alarm(0);
}

}  // namespace
}  // namespace cdist
