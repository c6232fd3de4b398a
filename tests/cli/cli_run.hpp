#pragma once
// Running the built `cdist` executable from a test: its path comes from the environment
// variable CDIST_BINARY (set by cdist_add_test) or, failing that, from the compile definition
// CDIST_BINARY_PATH (tests/cli/CMakeLists.txt), its output is captured in files of a
// temporary folder that the fixture creates and removes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <stdlib.h>
#include <sys/wait.h>

namespace cdist::testing {

/// What one run of the executable did.
struct CliRun {
  int exit_code = -1;   ///< the process's exit status (-1 if it did not exit normally)
  std::string out;      ///< everything written to stdout
  std::string err;      ///< everything written to stderr
};

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// Single-quotes an argument for /bin/sh.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A fixture with a fresh temporary folder `dir` and a way to run `cdist`.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* binary = std::getenv("CDIST_BINARY");
#ifdef CDIST_BINARY_PATH
    if (binary == nullptr || *binary == '\0') binary = CDIST_BINARY_PATH;
#endif
    ASSERT_TRUE(binary != nullptr && *binary) << "CDIST_BINARY is not set (run the test through ctest)";
    binary_ = binary;
    std::string pattern = (std::filesystem::temp_directory_path() / "cdist_cli_test_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir = pattern;
    io_ = std::filesystem::path(pattern + "_io");
    std::filesystem::create_directory(io_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::remove_all(io_, ec);
  }

  /// Runs `cdist <args>` in `dir` (stdout and stderr go to files outside `dir`, so that `dir`
  /// holds only what the test and the command wrote).
  CliRun run(const std::vector<std::string>& args) const {
    std::string command = "cd " + shellQuote(dir.string()) + " && " + shellQuote(binary_);
    for (const auto& a : args) command += " " + shellQuote(a);
    command += " > " + shellQuote((io_ / "stdout").string()) + " 2> " + shellQuote((io_ / "stderr").string());
    const int status = std::system(command.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(io_ / "stdout");
    r.err = readFile(io_ / "stderr");
    return r;
  }

  /// Runs `cdist <command_line>` in `dir` through the shell, its redirections included
  /// (e.g. "joints --urdf r.urdf >/dev/full 2>err.txt"), and returns the exit code.
  int runInShell(const std::string& command_line) const {
    const int status = std::system(("cd " + shellQuote(dir.string()) + " && " + shellQuote(binary_) + " " + command_line).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /// The names of the files in `dir`.
  std::set<std::string> files() const {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) names.insert(entry.path().filename().string());
    return names;
  }

  /// The path of the `cdist` executable under test.
  const std::string& binary() const { return binary_; }

  std::filesystem::path dir;

 private:
  std::string binary_;
  std::filesystem::path io_;
};

}  // namespace cdist::testing
