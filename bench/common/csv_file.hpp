#pragma once
// Shared by the benchmarks' --csv FILE option (FORMATS.md: every benchmark writes
// machine-readable results): the rows go to FILE.tmp, renamed to FILE once the run is
// complete, so that a failed run never leaves a partial FILE.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cdist::bench {

class CsvFile {
 public:
  CsvFile() = default;
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  ~CsvFile() {  // not committed: the run failed
    if (f_) {
      std::fclose(f_);
      std::remove(tmp_.c_str());
    }
  }
  bool open(const std::string& path) {
    path_ = path, tmp_ = path + ".tmp";
    f_ = std::fopen(tmp_.c_str(), "w");
    return f_ != nullptr;
  }
  std::FILE* get() const { return f_; }
  // Closes FILE.tmp and renames it to FILE; false (and neither file left) on any failure.
  bool commit() {
    const bool written = !std::ferror(f_);
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (written && closed && std::rename(tmp_.c_str(), path_.c_str()) == 0) return true;
    std::remove(tmp_.c_str());
    return false;
  }

 private:
  std::FILE* f_ = nullptr;
  std::string path_, tmp_;
};

/// Whether s is a whole decimal integer (a benchmark's positional size argument).
inline bool isInteger(const char* s) {
  char* end = nullptr;
  std::strtol(s, &end, 10);
  return end != s && *end == '\0';
}

/// The command line of a benchmark with one optional positional size (raised to at least
/// `min_size`), --csv FILE and --help. Returns -1 to go on, else the exit code: 0 after
/// --help (usage on stdout), 2 on bad usage (usage on stderr).
inline int parseSizeAndCsv(int argc, char** argv, const char* usage, int min_size, int& size, std::string& csv_path) {
  bool have_size = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(usage, stdout);
      return 0;
    }
    if (a == "--csv" && i + 1 < argc && argv[i + 1][0] != '\0') {
      csv_path = argv[++i];
    } else if (!have_size && isInteger(argv[i])) {
      size = std::max(min_size, std::atoi(argv[i]));
      have_size = true;
    } else {
      std::fputs(usage, stderr);
      return 2;
    }
  }
  return -1;
}

/// Opens `csv` on `path` (if not empty) and writes the header line; false after printing
/// "PROGRAM: cannot write PATH" if it cannot.
inline bool openCsv(CsvFile& csv, const std::string& path, const char* program, const char* header) {
  if (path.empty()) return true;
  if (!csv.open(path)) {
    std::fprintf(stderr, "%s: cannot write %s\n", program, path.c_str());
    return false;
  }
  std::fputs(header, csv.get());
  return true;
}

/// Commits `csv` if open; false after printing "PROGRAM: cannot write PATH" if that fails.
inline bool commitCsv(CsvFile& csv, const std::string& path, const char* program) {
  if (!csv.get() || csv.commit()) return true;
  std::fprintf(stderr, "%s: cannot write %s\n", program, path.c_str());
  return false;
}

}  // namespace cdist::bench
