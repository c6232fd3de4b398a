// `cdist disp` against inputs a lenient reader gets wrong (the audit of FORMATS.md): extreme
// but valid numbers read as IEEE doubles, results that overflow, lone CRs, huge or binary
// fields quoted briefly, `--output` through symbolic links, FIFOs and descriptor paths, and
// usage errors as one "cdist: error:" line. Each test failed before its fix.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "cli_run.hpp"
#include "support/two_link_arm.hpp"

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

TEST_F(AuditCli, OutputNamesUpToTheLongestValidOneAreWritten) {
  // Before: the temporary ("." + name + ".tmp.XXXXXX") exceeded NAME_MAX for names of 244 to
  // 255 bytes, and the command failed ("File name too long") where `> name` works.
  const std::string name(255, 'y');
  const std::string expected = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n").out;
  const CliRun r = disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n", {"--output", name});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(dir / name), expected);
  EXPECT_EQ(files(), (std::set<std::string>{"tet.obj", "p.csv", name}));
}

TEST_F(AuditCli, AReaderThatGoesAwayIsAFailedWriteNotASignal) {
  // Before: `cdist disp ... | head -c 10` died of SIGPIPE (status 141, no message). 20,000
  // result lines are far more than a pipe holds, so the write after head has gone fails.
  std::string csv;
  for (int i = 0; i < 20000; ++i) csv += "0,0,0,1,0,0,0,1,2,2,1,0,0,0\n";
  writeFile(dir / "p.csv", csv);
  const std::string command = "cd " + shellQuote(dir.string()) + " && (" + shellQuote(binary()) +
                              " disp --mesh tet.obj --poses p.csv 2> err.txt; echo $? > rc.txt) | head -c 10 > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(readFile(dir / "rc.txt"), "2\n") << readFile(dir / "err.txt");
  const std::string err = readFile(dir / "err.txt");
  EXPECT_EQ(err.rfind("cdist: error: ", 0), 0u) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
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
  // A repeated flag too (it was accepted silently).
  expectOneError(run({"disp", "--mesh", "tet.obj", "--poses", "p.csv", "--timing", "--timing"}), {"--timing"});
  // An empty value is not a missing option (an unset shell variable): `--output ""` wrote to
  // stdout, `--tolerance ""` took the default.
  expectOneError(run({"disp", "--mesh", "tet.obj", "--poses", "p.csv", "--output", ""}), {"--output", "empty"});
  expectOneError(run({"disp", "--mesh", "", "--poses", "p.csv"}), {"--mesh", "empty"});
  // No arguments at all: the usage, then the error, on stderr.
  const CliRun none = run({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.out, "");
  EXPECT_NE(none.err.find("Subcommands:"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("cdist: error: a subcommand is required"), std::string::npos) << none.err;
}

TEST_F(AuditCli, NumericOptionValuesAreDecimalAsInPoseFiles) {
  // Before: CLI11's own conversions: "--tolerance 0x10" was 16 and "--max-iterations 0x10"
  // 16, which a pose file refuses; a trailing space was an error and a leading one was not.
  // A bar spinning ten turns next to a ball it never reaches.
  writeFile(dir / "scene.json", R"({"a": {"box": [7, 0.2, 0.2], "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw",
    "axis_point": [0,0,0], "axis_direction": [0,0,1], "angle": 62.83185307179586, "translation": 0}},
    "b": {"sphere": 0.5, "pose": [0,4.05,0,1,0,0,0]}})");
  const std::vector<std::string> ccd{"ccd", "--scene", "scene.json", "--no-swept-sets", "--no-periodicity"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = ccd;
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  expectOneError(with({"--tolerance", "0x10"}), {"--tolerance", "\"0x10\" is not a decimal number"});
  expectOneError(with({"--tolerance", "1e999"}), {"--tolerance", "NaN or infinite"});
  expectOneError(with({"--tolerance", "nan"}), {"--tolerance", "NaN or infinite"});
  for (const char* bad : {"0x10", "1e3", "1.0", "0b11", "ten"})
    expectOneError(with({"--max-iterations", bad}), {"--max-iterations", "is not a decimal integer"});
  expectOneError(run({"demo", "--pairs", "0x10"}), {"--pairs", "is not a decimal integer"});
  expectOneError(run({"demo", "--min-time", "0x1"}), {"--min-time", "is not a decimal number"});
  // Spaces around a value are trimmed, as in a CSV field; "010" is ten, not eight.
  for (const char* tolerance : {"1e-3 ", " 1e-3", "+1e-3"}) {
    const CliRun r = with({"--tolerance", tolerance});
    EXPECT_EQ(r.exit_code, 0) << tolerance << r.err;
  }
  const CliRun ten = with({"--max-iterations", "010"});
  ASSERT_EQ(ten.exit_code, 0) << ten.err;
  const auto j = nlohmann::json::parse(ten.out);
  EXPECT_EQ(j["status"], "unresolved");
  EXPECT_EQ(j["iterations"].get<int>() + j["reused_steps"].get<int>(), 10);
}

TEST_F(AuditCli, OutputNamingAnInputIsRefused) {
  // Before: exit 0, and the poses file (or the mesh) was replaced by the result CSV.
  const std::string pairs = "0,0,0,1,0,0,0,1,2,2,1,0,0,0\n";
  writeFile(dir / "p.csv", pairs);
  std::filesystem::create_symlink("p.csv", dir / "link.csv");
  std::filesystem::create_hard_link(dir / "p.csv", dir / "hard.csv");
  for (const auto& [output, option] : std::vector<std::pair<std::string, std::string>>{
           {"p.csv", "--poses p.csv"}, {"link.csv", "--poses p.csv"}, {"hard.csv", "--poses p.csv"},
           {"tet.obj", "--mesh tet.obj"}}) {
    SCOPED_TRACE(output);
    expectOneError(run({"disp", "--mesh", "tet.obj", "--poses", "p.csv", "--output", output}),
                   {output + ": --output names the same file as " + option});
  }
  EXPECT_EQ(readFile(dir / "p.csv"), pairs);
  EXPECT_EQ(readFile(dir / "tet.obj").substr(0, 8), "v 0 0 0\n");
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.csv"));
}

TEST_F(AuditCli, OutputThroughALoopOfSymlinksIsAnError) {
  // Before: exit 0, and l1 was replaced by a regular file (the loop was given up after 40 hops).
  std::filesystem::create_symlink("l2", dir / "l1");
  std::filesystem::create_symlink("l1", dir / "l2");
  expectOneError(disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n", {"--output", "l1"}), {"l1: ", "symbolic links"});
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "l1"));
  EXPECT_EQ(files(), (std::set<std::string>{"tet.obj", "p.csv", "l1", "l2"}));
}

TEST_F(AuditCli, TimingLineThatCannotBeWrittenIsAnError) {
  // Before: exit 0 although the --timing line was lost.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  writeFile(dir / "p.csv", "0,0,0,1,0,0,0,1,2,2,1,0,0,0\n");
  EXPECT_EQ(runInShell("disp --mesh tet.obj --poses p.csv --timing --output o.csv 2>/dev/full"), 2);
  EXPECT_EQ(readFile(dir / "o.csv"), disp("0,0,0,1,0,0,0,1,2,2,1,0,0,0\n").out);  // the results are complete
}

TEST_F(AuditCli, ModelRangeErrorsNameTheMeshFile) {
  // Before: "rigid model: vertex 1 has a coordinate beyond 1e150 ..." without the file.
  writeFile(dir / "far.off", "OFF\n2 0 0\n0 0 0\n1e200 0 0\n");
  writeFile(dir / "p.csv", "0,0,0,1,0,0,0,1,2,2,1,0,0,0\n");
  expectOneError(run({"disp", "--mesh", "far.off", "--poses", "p.csv"}), {"far.off: ", "vertex 1", "beyond 1e150"});
  expectOneError(run({"demo", "--mesh", "far.off", "--min-time", "0", "--pairs", "1"}),
                 {"far.off: ", "vertex 1", "beyond 1e150"});
}

// ---- the robot subcommands, when the build has them ----

// A continuous joint, then a fixed joint 1e200 away from a box: DISP overflows (R08).
const char* kHugeChainUrdf = R"(<robot name="r"><link name="base"/><link name="L1"/>
<link name="L2"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
<joint name="j" type="continuous"><parent link="base"/><child link="L1"/><axis xyz="0 0 1"/></joint>
<joint name="k" type="fixed"><parent link="L1"/><child link="L2"/><origin xyz="1e200 0 0"/></joint></robot>
)";

// The two-link arm and the post in its sweep (support/two_link_arm.hpp).
const char* const kArmUrdf = kTwoLinkArmUrdf;
const char* const kPostEnv = R"({"b": {"box": [0.1, 0.1, 0.4], "pose": [0.55, 0.55, 0.1, 1, 0, 0, 0]}})";

class RobotAuditCli : public AuditCli {
 protected:
  void SetUp() override {
    AuditCli::SetUp();
    if (HasFatalFailure()) return;
    writeFile(dir / "arm.urdf", kArmUrdf);
    writeFile(dir / "env.json", kPostEnv);
  }
  // Whether the executable was built with `subcommand` (the robot layers are optional).
  bool has(const std::string& subcommand) { return run({subcommand, "--help"}).exit_code == 0; }
  CliRun ccdRobot(const std::string& from, const std::string& to, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"ccd-robot", "--urdf", "arm.urdf", "--env", "env.json", "--from", from, "--to", to};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  }
};

TEST_F(RobotAuditCli, DispRobotOverflowIsAnErrorNotInf) {
  // Before: "inf,L2" and exit 0 (the true DISP is 2e200 sin(0.5)).
  if (!has("disp-robot")) GTEST_SKIP() << "built without the robot layer";
  writeFile(dir / "huge.urdf", kHugeChainUrdf);
  writeFile(dir / "j.csv", "# q0, q1\n0,1\n");
  expectOneError(run({"disp-robot", "--urdf", "huge.urdf", "--joints", "j.csv", "--output", "o.csv"}),
                 {"j.csv:2: ", "overflows"});
  EXPECT_FALSE(std::filesystem::exists(dir / "o.csv"));
}

TEST_F(RobotAuditCli, DispRobotOutputNamingAnInputIsRefused) {
  if (!has("disp-robot")) GTEST_SKIP() << "built without the robot layer";
  writeFile(dir / "j.csv", "0,0,1,0\n");
  for (const auto& [output, option] :
       std::vector<std::pair<std::string, std::string>>{{"j.csv", "--joints j.csv"}, {"arm.urdf", "--urdf arm.urdf"}})
    expectOneError(run({"disp-robot", "--urdf", "arm.urdf", "--joints", "j.csv", "--output", output}),
                   {output + ": --output names the same file as " + option});
  EXPECT_EQ(readFile(dir / "j.csv"), "0,0,1,0\n");
  EXPECT_EQ(readFile(dir / "arm.urdf"), kArmUrdf);
}

TEST_F(RobotAuditCli, JointVectorNumbersReadAsInTheCsv) {
  // Before: --from/--to rejected 1e-320 and 1e-400 as "not finite" and took 0x1 as 1, the
  // CSV of disp-robot the opposite; a newline in the value went raw into the message.
  if (!has("ccd-robot")) GTEST_SKIP() << "built without the robot CCD layer";
  for (const std::string small : {"1e-320", "1e-400", "-4.9e-324"}) {
    SCOPED_TRACE(small);
    const CliRun r = ccdRobot(small + ",0", "0," + small);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\"status\":\"free\""), std::string::npos) << r.out;
  }
  expectOneError(ccdRobot("0x1,0", "0,0"), {"--from: value 1 '0x1' is not a number"});
  expectOneError(ccdRobot("0,0", "0, 1e999"), {"--to: value 2 '1e999' is NaN or infinite"});
  expectOneError(ccdRobot("0,0", "0,0\n"), {"--to: value 2 '0\\n' is not a number"});
  expectOneError(ccdRobot("0,\x1b[31m", "0,0"), {"--from: value 2 '\\x1b[31m' is not a number"});
  if (!has("disp-robot")) return;
  writeFile(dir / "j.csv", "1e-320,0,1e-400,0\n");
  EXPECT_EQ(run({"disp-robot", "--urdf", "arm.urdf", "--joints", "j.csv"}).exit_code, 0);
  writeFile(dir / "j.csv", "0x1,0,0,0\n");
  expectOneError(run({"disp-robot", "--urdf", "arm.urdf", "--joints", "j.csv"}), {"j.csv:1: field 1 ('0x1') is not a number"});
}

TEST_F(RobotAuditCli, CcdRobotOutputNamingAnInputIsRefused) {
  if (!has("ccd-robot")) GTEST_SKIP() << "built without the robot CCD layer";
  for (const auto& [output, option] : std::vector<std::pair<std::string, std::string>>{
           {"env.json", "--env env.json"}, {"arm.urdf", "--urdf arm.urdf"}})
    expectOneError(ccdRobot("0,0", "1,0", {"--output", output}), {output + ": --output names the same file as " + option});
  EXPECT_EQ(readFile(dir / "env.json"), kPostEnv);
  EXPECT_EQ(readFile(dir / "arm.urdf"), kArmUrdf);
}

}  // namespace
}  // namespace cdist::testing
