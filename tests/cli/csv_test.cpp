// The CLI's CSV reader and atomic writer as units: field syntax (signs, spaces, exponents,
// byte-order mark), every error naming file and line, and writeResult leaving either the
// complete file or none.
#include <cdist/error.hpp>

#include "../../src/cli/output_file.hpp"
#include "../../src/cli/pose_csv.hpp"
#include "cli_run.hpp"

#include <sys/stat.h>
#include <unistd.h>

namespace cdist::testing {
namespace {

class CsvTest : public CliTest {
 protected:
  std::string path(const std::string& name) const { return (dir / name).string(); }

  // Expects readPosePairs to throw `code` with every needle in the message.
  void expectError(const std::string& text, ErrorCode code, const std::vector<std::string>& needles) {
    writeFile(dir / "p.csv", text);
    try {
      cli::readPosePairs(path("p.csv"));
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
  }
};

TEST_F(CsvTest, AcceptsSignsSpacesExponentsAndBom) {
  writeFile(dir / "p.csv", "\xEF\xBB\xBF +1 , -2,3e0,\t1,0,0,0 ,0,0,0,2,0,0,0\r\n#x\n1.5E+1,0,0,1,0,0,0,0,0,0,1,0,0,0");
  const auto pairs = cli::readPosePairs(path("p.csv"));
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].q0.translation(), Vec3(1, -2, 3));
  EXPECT_TRUE(pairs[0].q1.linear().isApprox(Mat3::Identity(), 0.0));  // (2,0,0,0) normalised
  EXPECT_EQ(pairs[1].q0.translation().x(), 15.0);
}

TEST_F(CsvTest, QuaternionIsNormalised) {
  writeFile(dir / "p.csv", "0,0,0,0,0,0,3,0,0,0,1,1,1,1\n");
  const auto pairs = cli::readPosePairs(path("p.csv"));
  EXPECT_NEAR((pairs[0].q0.linear() * Vec3::UnitX() - Vec3(-1, 0, 0)).norm(), 0.0, 1e-15);  // half turn about z
  EXPECT_NEAR((pairs[0].q1.linear() * Mat3::Identity()).determinant(), 1.0, 1e-15);
}

TEST_F(CsvTest, ErrorsNameFileLineAndField) {
  const std::string ok = "0,0,0,1,0,0,0,0,0,0,1,0,0,0\n";
  expectError(ok + "0,0,0,1,0,0,0,0,0,0,1,0,0,x\n", ErrorCode::UnreadableFile, {"p.csv:2:", "field 14", "'x'"});
  expectError(ok + "0,0,0,1,0,0,0,0,0,0,1,0,0,1 2\n", ErrorCode::UnreadableFile, {"p.csv:2:", "'1 2'"});
  expectError(ok + "0,0,0,1,0,0,0,0,0,0,1,0,0,0x1\n", ErrorCode::UnreadableFile, {"p.csv:2:", "not a number"});
  expectError("0;0;0;1;0;0;0;0;0;0;1;0;0;0\n", ErrorCode::UnreadableFile, {"p.csv:1:", "field 1"});
  expectError(ok + ok + "1,2,3\n", ErrorCode::UnreadableFile, {"p.csv:3:", "expected 14", "found 3"});
  expectError("nan,0,0,1,0,0,0,0,0,0,1,0,0,0\n", ErrorCode::NonFiniteValue, {"p.csv:1:", "field 1"});
  // A sign after the '+' that from_chars cannot take: "+-1" used to read as -1.
  expectError("+-1,0,0,1,0,0,0,0,0,0,1,0,0,0\n", ErrorCode::UnreadableFile, {"p.csv:1:", "field 1", "'+-1'"});
  expectError("0,++1,0,1,0,0,0,0,0,0,1,0,0,0\n", ErrorCode::UnreadableFile, {"p.csv:1:", "field 2", "'++1'"});
  expectError("0,0,0,1,0,0,0,0,0,0,-0,0,0,0\n", ErrorCode::InvalidArgument, {"p.csv:1:", "q1", "zero"});
}

TEST_F(CsvTest, NoPairsIsAnEmptyList) {
  for (const char* text : {"", "\n", "# a comment\n  \r\n#\n"}) {
    writeFile(dir / "p.csv", text);
    EXPECT_TRUE(cli::readPosePairs(path("p.csv")).empty()) << text;
  }
}

TEST_F(CsvTest, MissingFile) {
  try {
    cli::readNumericCsv(path("none.csv"), 3, "a point");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_NE(std::string(e.what()).find("none.csv"), std::string::npos);
  }
}

TEST_F(CsvTest, GenericRowsKeepLineNumbers) {
  writeFile(dir / "r.csv", "# a\n1,2\n\n3,4\n");
  const auto rows = cli::readNumericCsv(path("r.csv"), 2, "a point");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 2u);
  EXPECT_EQ(rows[1].line, 4u);
  EXPECT_EQ(rows[1].values, (std::vector<double>{3, 4}));
}

TEST_F(CsvTest, OneNumberSyntax) {
  // The rules of docs/cli.md, shared by the CSV reader and --from/--to.
  using cli::NumberField;
  double v = -1;
  EXPECT_EQ(cli::parseNumber("1e-320", v), NumberField::Number);
  EXPECT_EQ(v, 1e-320);  // a subnormal is itself
  EXPECT_EQ(cli::parseNumber("-1e-400", v), NumberField::Number);
  EXPECT_EQ(v, 0.0);     // below the double range: rounded to (negative) zero
  EXPECT_EQ(cli::parseNumber("+.5", v), NumberField::Number);
  EXPECT_EQ(v, 0.5);
  EXPECT_EQ(cli::parseNumber("1.5E+1", v), NumberField::Number);
  EXPECT_EQ(v, 15.0);
  for (const char* bad : {"0x1", "", "-", "+-1", "1 2", "1,", "1e", "0,0\n"})
    EXPECT_EQ(cli::parseNumber(bad, v), NumberField::NotANumber) << bad;
  for (const char* huge : {"1e999", "-1e999", "inf", "nan", "NaN"})
    EXPECT_EQ(cli::parseNumber(huge, v), NumberField::NonFinite) << huge;
  EXPECT_EQ(cli::trimField(" \t1\r "), "1");
}

TEST_F(CsvTest, WriteProtectedFileIsNotReplaced) {
  // Before: rename (which needs only the folder's permission) replaced a 0444 file. The
  // superuser may write any file: run as root, the test drops to "nobody" for the write.
  writeFile(dir / "ro.csv", "old\n");
  ::chmod((dir / "ro.csv").c_str(), 0444);
  const bool root = ::geteuid() == 0;
  if (root) {
    ::chmod(dir.c_str(), 0777);
    ASSERT_EQ(::seteuid(65534), 0);
  }
  std::string message;
  try {
    cli::writeResult(path("ro.csv"), "new\n");
  } catch (const std::exception& e) {
    message = e.what();
  }
  if (root) {
    ASSERT_EQ(::seteuid(0), 0);
  }
  EXPECT_NE(message.find("ro.csv: cannot replace the output file: Permission denied"), std::string::npos) << message;
  EXPECT_EQ(readFile(dir / "ro.csv"), "old\n");
  EXPECT_EQ(files(), std::set<std::string>{"ro.csv"});
}

TEST_F(CsvTest, AtomicWriteReplacesOrLeavesNothing) {
  cli::writeResult(path("out.csv"), "first\n");
  cli::writeResult(path("out.csv"), "second\n");
  EXPECT_EQ(readFile(dir / "out.csv"), "second\n");
  EXPECT_EQ(files(), std::set<std::string>{"out.csv"});
  EXPECT_THROW(cli::writeResult(path("missing/out.csv"), "x"), Error);
  EXPECT_EQ(files(), std::set<std::string>{"out.csv"});
}

}  // namespace
}  // namespace cdist::testing
