// `cdist joints` and `cdist disp-robot` end to end (FORMATS.md): the joint order of the file,
// a CSV equal to what the library computes (17 significant digits, `disp,link`), package
// options, and exit 2 with one message and no output file on bad input.
#include <cdist/robot/robot_disp.hpp>
#include <cdist/robot/urdf.hpp>

#include <nlohmann/json.hpp>

#include <iomanip>
#include <sstream>

#include "cli/cli_run.hpp"
#include "robot_test_util.hpp"

namespace cdist::testing {
namespace {

class RobotCli : public CliTest {};

TEST_F(RobotCli, JointsInFileOrder) {
  writeFile(dir / "all.urdf", robot::test_util::kAllJointsUrdf);
  const CliRun r = run({"joints", "--urdf", "all.urdf"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "planar_base\nfree\nshoulder\nslide\nspin\n");
  EXPECT_EQ(r.err, "");
}

TEST_F(RobotCli, JointsFailedStdoutWriteIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  writeFile(dir / "all.urdf", robot::test_util::kAllJointsUrdf);
  EXPECT_EQ(runInShell("joints --urdf all.urdf >/dev/full 2>err.txt"), 2);
  EXPECT_NE(readFile(dir / "err.txt").find("cannot write the result to stdout"), std::string::npos);
}

TEST_F(RobotCli, LinkNamesWithCommasAreQuotedCsvFields) {
  // Every link a comma (and one a quote) in its name: each row must still be two CSV fields.
  std::string urdf = robot::test_util::kAllJointsUrdf;
  for (const std::string name : {"base", "float_link", "follower", "slider", "tool", "upper", "wrist"}) {
    const std::string renamed = name == "tool" ? "to,o\"l" : name + ",x";
    for (const std::string attr : {"link name=\"", "link=\""}) {
      for (std::size_t at = urdf.find(attr + name + "\""); at != std::string::npos; at = urdf.find(attr + name + "\"", at + 1))
        urdf.replace(at + attr.size(), name.size(), name == "tool" ? "to,o&quot;l" : renamed);
    }
  }
  writeFile(dir / "comma.urdf", urdf);
  const robot::RobotDisp robot(robot::loadUrdfString(urdf, (dir / "comma.urdf").string()));
  std::mt19937_64 rng(8);
  std::ostringstream csv;
  csv << std::setprecision(17);
  for (int i = 0; i < 30; ++i) {
    const auto q0 = robot::test_util::randomJoints(robot.model(), rng), q1 = robot::test_util::randomJoints(robot.model(), rng);
    for (std::size_t k = 0; k < q0.size() + q1.size(); ++k) csv << (k ? "," : "") << (k < q0.size() ? q0[k] : q1[k - q0.size()]);
    csv << "\n";
  }
  writeFile(dir / "pairs.csv", csv.str());
  const CliRun r = run({"disp-robot", "--urdf", "comma.urdf", "--joints", "pairs.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "disp,link");
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    const std::size_t comma = line.find(',');
    ASSERT_NE(comma, std::string::npos) << line;
    const std::string link = line.substr(comma + 1);
    EXPECT_TRUE(link == "\"to,o\"\"l\"" || (link.size() > 4 && link.front() == '"' && link.substr(link.size() - 3) == ",x\""))
        << line;
  }
  EXPECT_EQ(rows, 30);
}

TEST_F(RobotCli, DispRobotMatchesLibrary) {
  std::filesystem::create_directories(dir / "pkg" / "m");
  writeFile(dir / "pkg" / "m" / "tetra.obj", robot::test_util::kTetraObj);
  std::string urdf = robot::test_util::kAllJointsUrdf;
  urdf.insert(urdf.find("</robot>"), "<link name=\"extra\"><collision><geometry><mesh filename=\"package://pkg/m/tetra.obj\"/>"
                                     "</geometry></collision></link><joint name=\"e\" type=\"fixed\"><parent link=\"tool\"/>"
                                     "<child link=\"extra\"/></joint>\n");
  std::filesystem::create_directories(dir / "elsewhere" / "urdf");
  writeFile(dir / "elsewhere" / "urdf" / "r.urdf", urdf);
  robot::UrdfOptions options;
  options.packages["pkg"] = (dir / "pkg").string();
  const robot::RobotDisp robot(robot::loadUrdf((dir / "elsewhere" / "urdf" / "r.urdf").string(), options));
  std::mt19937_64 rng(5);
  std::ostringstream csv, expected;
  csv << std::setprecision(17) << "# q0 then q1\n\n";
  expected << std::setprecision(17) << "disp,link\n";
  for (int i = 0; i < 20; ++i) {
    const auto q0 = robot::test_util::randomJoints(robot.model(), rng), q1 = robot::test_util::randomJoints(robot.model(), rng);
    for (std::size_t k = 0; k < q0.size() + q1.size(); ++k) csv << (k ? "," : "") << (k < q0.size() ? q0[k] : q1[k - q0.size()]);
    csv << "\n";
    const auto res = robot.disp(q0, q1);
    expected << res.disp << "," << robot.model().links()[res.link].name << "\n";
  }
  writeFile(dir / "pairs.csv", csv.str());
  for (const std::string method : {"auto", "brute", "hull", "cull"}) {
    const CliRun r = run({"disp-robot", "--urdf", "elsewhere/urdf/r.urdf", "--joints", "pairs.csv", "--package",
                          "pkg=" + (dir / "pkg").string(), "--method", method});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Same numbers up to the last digit or two (methods differ in rounding).
    std::istringstream got(r.out), want(expected.str());
    std::string g, w;
    std::getline(got, g), std::getline(want, w);
    EXPECT_EQ(g, "disp,link");
    while (std::getline(want, w)) {
      ASSERT_TRUE(std::getline(got, g)) << method;
      EXPECT_NEAR(std::stod(g), std::stod(w), 1e-12 * std::max(1.0, std::stod(w))) << method;
      EXPECT_EQ(g.substr(g.find(',')), w.substr(w.find(','))) << method;
    }
    EXPECT_FALSE(std::getline(got, g));
  }
  const CliRun t = run({"disp-robot", "--urdf", "elsewhere/urdf/r.urdf", "--joints", "pairs.csv", "--package",
                        "pkg=" + (dir / "pkg").string(), "--timing"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.err.find("\"ns_per_query_median\""), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("\"hull_vertices\""), std::string::npos) << t.err;
}

TEST_F(RobotCli, BadInputExitsTwoWithoutOutput) {
  writeFile(dir / "all.urdf", robot::test_util::kAllJointsUrdf);
  writeFile(dir / "short.csv", "0,0,0\n");
  writeFile(dir / "nan.csv", std::string(25, '0').replace(0, 25, "0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,x"));
  // Links without collision geometry are ignored (FORMATS.md); a robot with none left used to
  // give DISP 0 and exit 0.
  writeFile(dir / "bare.urdf", "<robot name='r'><link name='a'/><link name='b'><visual><geometry><box size='1 1 1'/>"
                               "</geometry></visual></link><joint name='j' type='continuous'><parent link='a'/>"
                               "<child link='b'/></joint></robot>");
  writeFile(dir / "pair.csv", "0,1\n");
  writeFile(dir / "ball.urdf", "<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='ball'>"
                               "<parent link='a'/><child link='b'/></joint></robot>");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"disp-robot", "--urdf", "all.urdf", "--joints", "short.csv", "--output", "out.csv"},
       "short.csv:1: expected 26 comma-separated numbers (two joint vectors of 13 values each, for the joints "},
      {{"disp-robot", "--urdf", "all.urdf", "--joints", "nan.csv", "--output", "out.csv"}, "nan.csv:1"},
      {{"disp-robot", "--urdf", "bare.urdf", "--joints", "pair.csv", "--output", "out.csv"},
       "bare.urdf: no link has collision geometry"},
      {{"disp-robot", "--urdf", "nosuch.urdf", "--joints", "short.csv", "--output", "out.csv"}, "nosuch.urdf"},
      {{"disp-robot", "--urdf", "ball.urdf", "--joints", "short.csv", "--output", "out.csv"}, "unknown type 'ball'"},
      {{"disp-robot", "--urdf", "all.urdf", "--joints", "short.csv", "--method", "fast"}, "'fast'"},
      {{"disp-robot", "--urdf", "all.urdf", "--joints", "short.csv", "--cull-order", "random"}, "'random'"},
      {{"joints", "--urdf", "all.urdf", "--package", "nodir"}, "NAME=DIR"},
      {{"joints", "--urdf", "all.urdf", "--package", "p=a", "--package", "p=b"}, "package 'p' is given twice"},
      {{"joints"}, "--urdf"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << message;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv")) << message;
  }
}

// A joints file with no pairs (only comments) is valid input: the header alone, exit 0.
TEST_F(RobotCli, JointsFileWithoutPairsGivesTheHeaderOnly) {
  writeFile(dir / "all.urdf", robot::test_util::kAllJointsUrdf);
  writeFile(dir / "empty.csv", "# nothing\n\n");
  const CliRun r = run({"disp-robot", "--urdf", "all.urdf", "--joints", "empty.csv", "--timing"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "disp,link\n");
  const auto json = nlohmann::json::parse(r.err);
  EXPECT_EQ(json["queries"], 0);
  EXPECT_TRUE(json["ns_per_query_median"].is_null());
  EXPECT_TRUE(json["mean_links_evaluated"].is_null());
}

}  // namespace
}  // namespace cdist::testing
