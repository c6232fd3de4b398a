// `cdist demo`: runs on the embedded model and on a given mesh, prints every section with the
// methods agreeing with brute force, and rejects bad options with exit 2.
#include <regex>

#include "cli_run.hpp"
#include "support/mesh_paths.hpp"

namespace cdist::testing {
namespace {

class DemoCli : public CliTest {};

// Every "max rel. diff" column entry (each method against brute force) is tiny, and so is the
// "largest relative difference X" of section 1 (DISP against Eq. 3's closed form) unless
// `closed_form` is false.
void expectAgreement(const std::string& out, bool closed_form = true) {
  std::smatch m;
  if (closed_form) {
    const std::regex agreement("relative difference ([0-9.e+-]+)");
    ASSERT_TRUE(std::regex_search(out, m, agreement)) << out;
    EXPECT_LE(std::stod(m[1]), 1e-12) << out;
  }
  for (const std::string method : {"brute", "hull", "axis", "walk", "ssv", "auto="}) {
    const std::regex row("\\n  " + method + "[a-z]* +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +([0-9.e+-]+)\\n");
    ASSERT_TRUE(std::regex_search(out, m, row)) << method << "\n" << out;
    EXPECT_LE(std::stod(m[1]), 1e-12) << method;
  }
}

TEST_F(DemoCli, RunsOnTheEmbeddedModel) {
  const CliRun r = run({"demo", "--min-time", "0.001", "--pairs", "50"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("embedded trefoil knot tube"), std::string::npos);
  EXPECT_NE(r.out.find("1. What DISP is"), std::string::npos);
  EXPECT_NE(r.out.find("2. How the methods compare in time"), std::string::npos);
  EXPECT_NE(r.out.find("half turn"), std::string::npos);
  expectAgreement(r.out);
}

TEST_F(DemoCli, RunsOnAGivenMesh) {
  writeFile(dir / "tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  const CliRun r = run({"demo", "--mesh", "tet.obj", "--min-time", "0", "--pairs", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Model: tet.obj"), std::string::npos) << r.out;
  expectAgreement(r.out);
}

TEST_F(DemoCli, RunsOnDegenerateModels) {
  for (const std::string name : {"point.ply", "segment.obj", "flat_square.obj"}) {
    const std::string path = projectMesh(name);
    if (!fileExists(path)) GTEST_SKIP() << path << " is missing";
    const CliRun r = run({"demo", "--mesh", path, "--min-time", "0", "--pairs", "10"});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    expectAgreement(r.out);
  }
}

// A small model 1e6 from its file's origin: the CCD section used to stop with "tolerance too
// small for this scene" (exit 2) after printing the DISP sections; it now builds its scene
// about the model's centre.
TEST_F(DemoCli, RunsOnAModelFarFromItsOrigin) {
  const std::string path = projectMesh("far_knot.obj");
  if (!fileExists(path)) GTEST_SKIP() << path << " is missing";
  const CliRun r = run({"demo", "--mesh", path, "--min-time", "0", "--pairs", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("far (3.5)"), std::string::npos) << r.out;
  // Section 1's closed form is that of the ideal motions, whose world poses are stored with the
  // rounding of coordinates 1e6 from the origin (2e-11 of the model's size here); the methods
  // are compared with brute force on the stored poses, to 1e-12.
  expectAgreement(r.out, false);
}

// A model 1e150 in size: DISP works, but the CCD section's wall (4 × the model's size) is
// beyond what a body may hold. The demo used to stop there with an error that named no file;
// the section now says why it is not shown, and the demo completes.
TEST_F(DemoCli, ASectionThatCannotRunOnTheModelSaysWhy) {
  writeFile(dir / "huge.obj", "v 1e150 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\n");
  const CliRun r = run({"demo", "--mesh", "huge.obj", "--min-time", "0", "--pairs", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("(not shown for huge.obj: box side x is beyond 1e150"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2. "), std::string::npos) << r.out;  // the DISP sections ran
}

TEST_F(DemoCli, BadOptionsExitTwo) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"demo", "--mesh", "nosuch.obj"},
                                                                 {"demo", "--pairs", "0"},
                                                                 {"demo", "--pairs", "many"},
                                                                 {"demo", "--min-time", "-1"},
                                                                 {"demo", "--min-time", "nan"},
                                                                 {"demo", "--bogus"}}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << (args.size() > 2 ? args[2] : "");
    EXPECT_FALSE(r.err.empty());
  }
  EXPECT_NE(run({"demo", "--mesh", "nosuch.obj"}).err.find("cdist: error: nosuch.obj"), std::string::npos);
}

}  // namespace
}  // namespace cdist::testing
