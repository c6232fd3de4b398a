// `cdist disp` against inputs a lenient reader gets wrong (the audit of FORMATS.md): extreme
// but valid numbers read as IEEE doubles, results that overflow, lone CRs, huge or binary
// fields quoted briefly, `--output` through symbolic links, FIFOs and descriptor paths, and
// usage errors as one "cdist: error:" line. Each test failed before its fix.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "cli_run.hpp"

namespace cdist::testing {
namespace {

// q0 is the identity at the origin; q1 a pure rotation with the quaternion `q` ("qw,qx,qy,qz").
std::string rotationLine(const std::string& q) { return "0,0,0,1,0,0,0,0,0,0," + q + "\n"; }

class AuditCli : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (HasFatalFailure()) return;
    // A tetrahedron with vertices on the axes: a quarter turn about x moves (0,1,0) by sqrt(2).
    writeFile(dir / "tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  }

  CliRun disp(const std::string& csv, std::vector<std::string> extra = {}) {
    writeFile(dir / "p.csv", csv);
    std::vector<std::string> args{"disp", "--mesh", "tet.obj", "--poses", "p.csv"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  }

  // The DISP column of a one-row result ("disp,..." header, then one row); NaN if malformed.
  static double onlyDisp(const CliRun& r) {
    const std::string header = "disp,vertex_x,vertex_y,vertex_z\n";
    if (r.out.rfind(header, 0) != 0 || std::count(r.out.begin(), r.out.end(), '\n') != 2) return std::nan("");
    return std::stod(r.out.substr(header.size()));
  }

  // Exit 2, no stdout, exactly one stderr line "cdist: error: ..." holding every needle.
  static void expectOneError(const CliRun& r, const std::vector<std::string>& needles) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("cdist: error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << n << " not in: " << r.err;
  }
};

TEST_F(AuditCli, ExtremeQuaternionLengthsAreNormalised) {
  // Before: (1e200, 1e200, 0, 0) overflowed to the identity (DISP 0), and a quaternion of
  // length 1e-200 or a subnormal one was rejected as zero.
  const CliRun reference = disp(rotationLine("1,1,0,0"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  EXPECT_NEAR(onlyDisp(reference), std::sqrt(2.0), 1e-15) << reference.out;
  for (const std::string q : {"1e200,1e200,0,0", "1e-200,1e-200,0,0", "4e-320,4e-320,0,0", "1.7e308,1.7e308,0,0"}) {
    SCOPED_TRACE(q);
    const CliRun r = disp(rotationLine(q));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, reference.out);
  }
}

TEST_F(AuditCli, NumbersBelowTheDoubleRangeReadAsZero) {
  // Before: "1e-400" was reported as "NaN or infinite".
  const CliRun r = disp("1e-400,0,-2e-999,1,0,0,0,1,2,2,1,0,0,0\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(onlyDisp(r), 3.0) << r.out;
}

TEST_F(AuditCli, DispThatOverflowsIsAnErrorNotInf) {
  // Before: translations of +-1e308 printed "inf" and exit 0.
  const CliRun r = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n1e308,0,0,1,0,0,0,-1e308,0,0,1,0,0,0\n", {"--output", "o.csv"});
  expectOneError(r, {"p.csv:2:", "overflows"});
  EXPECT_FALSE(std::filesystem::exists(dir / "o.csv"));
}

TEST_F(AuditCli, LoneCarriageReturnsAreNamed) {
  // Before: classic-Mac line ends ran all lines into one and blamed "field 14 ('00')".
  expectOneError(disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\r0,0,0,1,0,0,0,1,2,2,1,0,0,0\r"),
                 {"p.csv:1:", "carriage return"});
}

TEST_F(AuditCli, BadFieldsAreQuotedBriefly) {
  // Before: a 100000-character field was copied whole into the message, a NUL byte raw.
  const CliRun longer = disp(std::string(100000, '7') + "x,0,0,1,0,0,0,1,2,2,1,0,0,0\n");
  expectOneError(longer, {"p.csv:1:", "field 1", "100001 characters", "not a number"});
  EXPECT_LT(longer.err.size(), 200u);
  const CliRun binary = disp(std::string("0,0,0,1,0,0,0,1,2,2,1,0,0,0") + '\0' + "\n");
  expectOneError(binary, {"p.csv:1:", "field 14", "'0\\x00'"});
  EXPECT_EQ(binary.err.find('\0'), std::string::npos);
}

TEST_F(AuditCli, OutputThroughASymlinkReplacesItsTargetAndKeepsTheLink) {
  // Before: the link itself was replaced by a regular file, and the file's mode became 0644.
  writeFile(dir / "real.csv", "old\n");
  ::chmod((dir / "real.csv").c_str(), 0640);
  std::filesystem::create_symlink("real.csv", dir / "link.csv");
  const CliRun r = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n", {"--output", "link.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.csv"));
  const std::string expected = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n").out;
  EXPECT_EQ(readFile(dir / "real.csv"), expected);
  struct stat st {};
  ASSERT_EQ(::stat((dir / "real.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(files(), (std::set<std::string>{"tet.obj", "p.csv", "real.csv", "link.csv"}));
}

TEST_F(AuditCli, OutputIntoAFifoWritesIntoIt) {
  // Before: a temporary was renamed over the FIFO (as over /dev/null, when run as root).
  const auto fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string expected = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n").out;
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const CliRun r = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n", {"--output", "pipe"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  char buffer[256] = {};
  const ssize_t n = ::read(reader, buffer, sizeof buffer - 1);
  ::close(reader);
  EXPECT_EQ(std::string(buffer, n > 0 ? static_cast<std::size_t>(n) : 0), expected);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced";
}

TEST_F(AuditCli, OutputToADescriptorPathWritesToThatDescriptor) {
  // /dev/fd/1 is this process's stdout (here a regular file the shell opened). Before: a
  // temporary was attempted in /dev/fd and the command failed.
  const std::string expected = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n").out;
  const CliRun r = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n", {"--output", "/dev/fd/1"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, expected);
}

TEST_F(AuditCli, UsageErrorsAreOneLineNamingTheProblem) {
  // Before: CLI11's two-line messages without "cdist: error:", and "A subcommand is required"
  // for an unknown option or subcommand.
  expectOneError(run({"--bogus"}), {"--bogus"});
  expectOneError(run({"frobnicate"}), {"frobnicate"});
  expectOneError(run({"disp", "--mesh", "tet.obj"}), {"--poses", "required"});
  expectOneError(run({"disp", "--mesh", "tet.obj", "--poses", "p.csv", "--poses", "p.csv"}), {"--poses"});
  // No arguments at all: the usage, then the error, on stderr.
  const CliRun none = run({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.out, "");
  EXPECT_NE(none.err.find("Subcommands:"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("cdist: error: a subcommand is required"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace cdist::testing
