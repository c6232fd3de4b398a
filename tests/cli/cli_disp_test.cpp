// `cdist disp` end to end (FORMATS.md): the executable's CSV equals what the library computes
// for every method, rows in input order with 17 significant digits, comments/blank lines/CRLF
// accepted; `--timing` prints one JSON line with the contract's keys; `--output` writes the
// same CSV atomically; every bad input exits 2 with one message naming the file and line,
// no stdout and no file left behind.
#include <cdist/disp.hpp>
#include <cdist/mesh.hpp>
#include <cdist/pose.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <random>

#include "cli_run.hpp"

namespace cdist::testing {
namespace {

// A non-convex triangle soup whose coordinates are exact in single precision (assimp may
// read them as floats), so that the file and the library see the same numbers.
std::string soupObj(int triangles, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> coord(-2048, 2048);
  std::ostringstream obj;
  obj << std::setprecision(17);
  for (int i = 0; i < 3 * triangles; ++i)
    obj << "v " << coord(rng) / 1024.0 + 3.0 << ' ' << coord(rng) / 1024.0 << ' ' << coord(rng) / 4096.0 << '\n';
  for (int f = 0; f < triangles; ++f) obj << "f " << 3 * f + 1 << ' ' << 3 * f + 2 << ' ' << 3 * f + 3 << '\n';
  return obj.str();
}

struct PairText {
  double v[14];
};

std::vector<PairText> randomPairs(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<PairText> pairs(count);
  for (auto& p : pairs)
    for (double& x : p.v) x = normal(rng);
  return pairs;
}

// PAIRS.csv with a comment, a blank line and CRLF line ends between the data lines.
std::string pairsCsv(const std::vector<PairText>& pairs) {
  std::ostringstream csv;
  csv << std::setprecision(17) << "# q0 (x,y,z,qw,qx,qy,qz), q1\n\n";
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    for (int k = 0; k < 14; ++k) csv << (k ? "," : "") << pairs[i].v[k];
    csv << (i % 2 ? "\r\n" : "\n");
    if (i == 1) csv << "   # an indented comment\n\r\n";
  }
  return csv.str();
}

struct Row {
  double disp;
  Vec3 vertex;
};

std::vector<Row> parseCsv(const std::string& text, std::string* header = nullptr) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (header) *header = line;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r;
    char c1, c2, c3;
    std::istringstream fields(line);
    fields >> r.disp >> c1 >> r.vertex.x() >> c2 >> r.vertex.y() >> c3 >> r.vertex.z();
    EXPECT_TRUE(fields && c1 == ',' && c2 == ',' && c3 == ',') << line;
    rows.push_back(r);
  }
  return rows;
}

class DispCli : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (HasFatalFailure()) return;
    writeFile(dir / "model.obj", soupObj(40, 7));
    pairs = randomPairs(50, 11);
    writeFile(dir / "pairs.csv", pairsCsv(pairs));
  }

  // Expects exit 2, no stdout, one "cdist: error: ..." line holding each of `needles`, and
  // that `dir` holds exactly the files it held before.
  void expectFailure(const std::vector<std::string>& args, const std::vector<std::string>& needles) {
    const auto before = files();
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    for (const auto& needle : needles) EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(files(), before) << "a file was left behind";
  }

  void writePairs(const std::string& text) { writeFile(dir / "bad.csv", text); }
  static std::string goodLine() { return "0,0,0,1,0,0,0,1,2,3,1,0,0,0"; }

  std::vector<PairText> pairs;
};

TEST_F(DispCli, EveryMethodMatchesTheLibrary) {
  const Mesh mesh = loadMesh((dir / "model.obj").string());
  const double size = modelSize(mesh.vertices);
  for (const std::string method : {"auto", "brute", "hull", "axis", "walk", "ssv"}) {
    SCOPED_TRACE(method);
    const CliRun r = run({"disp", "--mesh", "model.obj", "--poses", "pairs.csv", "--method", method});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    std::string header;
    const std::vector<Row> rows = parseCsv(r.out, &header);
    EXPECT_EQ(header, "disp,vertex_x,vertex_y,vertex_z");
    ASSERT_EQ(rows.size(), pairs.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Pose q0 = makePose(pairs[i].v), q1 = makePose(pairs[i].v + 7);
      const double expected = dispBruteForce(mesh.vertices, q0, q1).disp;
      EXPECT_NEAR(rows[i].disp, expected, 1e-12 * std::max(expected, size)) << "row " << i;
      // The vertex is one of the model's, in its own coordinates, and realises the maximum.
      bool found = false;
      for (const auto& v : mesh.vertices) found = found || v == rows[i].vertex;
      EXPECT_TRUE(found) << "row " << i << ": " << rows[i].vertex.transpose();
      EXPECT_NEAR((q1 * rows[i].vertex - q0 * rows[i].vertex).norm(), rows[i].disp, 1e-12 * size) << "row " << i;
    }
  }
}

TEST_F(DispCli, PrintsSeventeenSignificantDigits) {
  // q0 = q1 up to a translation by 1/3 along x: DISP is exactly the double nearest 1/3.
  writeFile(dir / "third.csv", "0,0,0,1,0,0,0,0.33333333333333331,0,0,1,0,0,0\n");
  const CliRun r = run({"disp", "--mesh", "model.obj", "--poses", "third.csv", "--method", "brute"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string row = r.out.substr(r.out.find('\n') + 1);
  EXPECT_EQ(row.substr(0, 20), "0.33333333333333331,") << r.out;
}

TEST_F(DispCli, IdenticalPosesGiveZero) {
  writeFile(dir / "same.csv", "1,2,3,0.5,0.5,0.5,0.5,1,2,3,0.5,0.5,0.5,0.5\n1,2,3,1,0,0,0,1,2,3,-1,0,0,0\n");
  const CliRun r = run({"disp", "--mesh", "model.obj", "--poses", "same.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parseCsv(r.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_LE(rows[0].disp, 1e-14);
  EXPECT_LE(rows[1].disp, 1e-14);  // a quaternion and its negation are the same rotation
}

TEST_F(DispCli, OutputFileHoldsTheSameCsv) {
  const CliRun to_stdout = run({"disp", "--mesh", "model.obj", "--poses", "pairs.csv"});
  const CliRun to_file = run({"disp", "--mesh", "model.obj", "--poses", "pairs.csv", "--output", "out.csv"});
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  EXPECT_EQ(to_file.out, "");
  EXPECT_EQ(readFile(dir / "out.csv"), to_stdout.out);
  EXPECT_EQ(files(), (std::set<std::string>{"model.obj", "pairs.csv", "out.csv"})) << "no temporary file remains";
}

TEST_F(DispCli, FailureKeepsAnExistingOutputFileUnchanged) {
  writeFile(dir / "out.csv", "previous result\n");
  writePairs(goodLine() + "\n1,2\n");
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv", "--output", "out.csv"}, {"bad.csv:2:"});
  EXPECT_EQ(readFile(dir / "out.csv"), "previous result\n");
}

TEST_F(DispCli, TimingPrintsOneJsonLine) {
  const CliRun r = run({"disp", "--mesh", "model.obj", "--poses", "pairs.csv", "--method", "ssv", "--timing"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(parseCsv(r.out).size(), pairs.size());
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "exactly one line: " << r.err;
  const auto json = nlohmann::json::parse(r.err);
  for (const char* key : {"method", "queries", "ns_per_query_median", "ns_per_query_p90", "preprocess_s",
                          "mesh_vertices", "hull_vertices"})
    EXPECT_TRUE(json.contains(key)) << key;
  EXPECT_EQ(json["method"], "ssv");
  EXPECT_EQ(json["queries"], pairs.size());
  EXPECT_GT(json["ns_per_query_median"].get<double>(), 0.0);
  EXPECT_GE(json["ns_per_query_p90"].get<double>(), json["ns_per_query_median"].get<double>());
  EXPECT_GE(json["preprocess_s"].get<double>(), 0.0);
  const Mesh mesh = loadMesh((dir / "model.obj").string());
  EXPECT_EQ(json["mesh_vertices"], mesh.vertices.size());
  EXPECT_EQ(json["hull_vertices"], computeConvexHull(mesh.vertices).vertices.size());
}

TEST_F(DispCli, HelpExitsZero) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--help"}, {"disp", "--help"}, {"demo", "--help"}}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 0) << args.back();
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  }
  EXPECT_NE(run({"disp", "--help"}).out.find("--poses"), std::string::npos);
}

// ---- bad usage and bad input: exit 2, one message, nothing written ----

TEST_F(DispCli, MissingMeshFile) {
  expectFailure({"disp", "--mesh", "nosuch.obj", "--poses", "pairs.csv", "--output", "out.csv"},
                {"cdist: error: ", "nosuch.obj", "cannot open"});
}

TEST_F(DispCli, UnreadableMeshFile) {
  writeFile(dir / "junk.stl", "solid x\n this is not an STL facet\nendsolid\n\x01\x02");
  writeFile(dir / "junk.qqq", "not a model in any format\n");
  expectFailure({"disp", "--mesh", "junk.qqq", "--poses", "pairs.csv", "--output", "out.csv"},
                {"cdist: error: ", "junk.qqq"});
}

TEST_F(DispCli, MissingRequiredOption) {
  expectFailure({"disp", "--poses", "pairs.csv"}, {"--mesh"});
  expectFailure({"disp", "--mesh", "model.obj"}, {"--poses"});
  expectFailure({}, {"subcommand"});
}

TEST_F(DispCli, UnknownOptionOrSubcommand) {
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "pairs.csv", "--bogus"}, {"--bogus"});
  expectFailure({"nosuchcommand"}, {"cdist: error: ", "nosuchcommand"});
  // A typo of a required option is named as unknown, not as "--mesh is required" (CLI11
  // checks required options first).
  expectFailure({"disp", "--mseh", "model.obj", "--poses", "pairs.csv"}, {"not expected", "--mseh"});
  expectFailure({"disp", "--mesh", "model.obj", "stray"}, {"not expected", "stray"});
}

TEST_F(DispCli, BadMethod) {
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "pairs.csv", "--method", "fast", "--output", "o.csv"},
                {"cdist: error: --method: ", "'fast'", "auto, brute, hull, axis, walk or ssv"});
}

TEST_F(DispCli, NonNumberNamesFileAndLine) {
  writePairs("# header comment\n" + goodLine() + "\n0,0,0,1,0,0,0,1,abc,3,1,0,0,0\n");
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv", "--output", "o.csv"},
                {"cdist: error: bad.csv:3:", "field 9", "'abc'", "not a number"});
}

TEST_F(DispCli, WrongFieldCount) {
  writePairs(goodLine() + "\r\n\r\n" + goodLine() + ",5\r\n");
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv"}, {"bad.csv:3:", "expected 14", "found 15"});
  writePairs("1,2,3,4,5,6,7\n");
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv"}, {"bad.csv:1:", "expected 14", "found 7"});
  writePairs(goodLine() + ",\n");  // a trailing comma is an empty 15th field
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv"}, {"bad.csv:1:", "field 15", "not a number"});
}

TEST_F(DispCli, NanAndInfinity) {
  for (const std::string bad : {"nan", "NaN", "inf", "-inf", "1e999"}) {
    SCOPED_TRACE(bad);
    writePairs(goodLine() + "\n" + goodLine() + "\n0,0,0,1,0,0,0,1,2," + bad + ",1,0,0,0\n");
    expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv", "--output", "o.csv"},
                  {"bad.csv:3:", "field 10", "NaN or infinite"});
  }
}

TEST_F(DispCli, ZeroQuaternion) {
  writePairs(goodLine() + "\n0,0,0,0,0,0,0,1,2,3,1,0,0,0\n");
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv", "--output", "o.csv"},
                {"bad.csv:2:", "q0", "quaternion is zero"});
  writePairs(goodLine() + "\n" + goodLine() + "\n1,2,3,1,0,0,0,1,2,3,0,0,0,0\n");
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "bad.csv"}, {"bad.csv:3:", "q1", "quaternion is zero"});
}

// A file with no pairs (empty, or only comments and blank lines, which FORMATS.md skips) is
// valid input: one row per pair is the header alone. (It used to be an error, exit 2.)
TEST_F(DispCli, PosesFileWithoutPairsGivesTheHeaderOnly) {
  for (const char* text : {"", "# only a comment\n\n   \r\n"}) {
    writePairs(text);
    const CliRun r = run({"disp", "--mesh", "model.obj", "--poses", "bad.csv"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "disp,vertex_x,vertex_y,vertex_z\n");
    EXPECT_EQ(r.err, "");
    const CliRun to_file = run({"disp", "--mesh", "model.obj", "--poses", "bad.csv", "--output", "o.csv"});
    EXPECT_EQ(to_file.exit_code, 0) << to_file.err;
    EXPECT_EQ(readFile(dir / "o.csv"), r.out);
  }
  // --timing: no per-query figure exists, so those keys are null; the rest as usual.
  const CliRun timed = run({"disp", "--mesh", "model.obj", "--poses", "bad.csv", "--timing"});
  ASSERT_EQ(timed.exit_code, 0) << timed.err;
  const auto json = nlohmann::json::parse(timed.err);
  EXPECT_EQ(json["queries"], 0);
  EXPECT_TRUE(json["ns_per_query_median"].is_null());
  EXPECT_TRUE(json["ns_per_query_p90"].is_null());
  EXPECT_GT(json["hull_vertices"].get<int>(), 0);
}

TEST_F(DispCli, MissingPosesFile) {
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "nosuch.csv", "--output", "o.csv"},
                {"nosuch.csv", "cannot open"});
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "."}, {"is a directory"});
}

TEST_F(DispCli, UnwritableOutput) {
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "pairs.csv", "--output", "nosuchdir/out.csv"},
                {"nosuchdir/out.csv", "cannot create"});
  expectFailure({"disp", "--mesh", "model.obj", "--poses", "pairs.csv", "--output", "."}, {"is a directory"});
}

}  // namespace
}  // namespace cdist::testing
