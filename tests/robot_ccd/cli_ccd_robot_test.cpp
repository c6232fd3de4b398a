// `cdist ccd-robot` end to end (FORMATS.md, docs/robot.md): the JSON equals what the library
// answers (status, toc, link, obstacle), scene and mesh environments, self-collision and the
// trajectory bound, and exit 2 with one message, nothing on stdout and no output file on
// every bad input (wrong joint vector length, missing files, bad URDF, limits, bad options).
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/robot/urdf.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>

#include "cli/cli_run.hpp"
#include "support/two_link_arm.hpp"

namespace cdist::testing {
namespace {

const char* const kArmUrdf = kTwoLinkArmUrdf;  // support/two_link_arm.hpp

// A post in the arm's sweep at angle ~0.8 rad, and a far sphere.
const char* kEnv = R"({"b": {"box": [0.1, 0.1, 0.4], "pose": [0.55, 0.55, 0.1, 1, 0, 0, 0]},
  "obstacles": [{"sphere": 0.1, "pose": [-2, -2, 0, 1, 0, 0, 0]}], "tolerance": 1e-4})";

const char* kBoxObj = "v -0.05 -0.05 -0.2\nv 0.05 -0.05 -0.2\nv 0.05 0.05 -0.2\nv -0.05 0.05 -0.2\n"
                      "v -0.05 -0.05 0.2\nv 0.05 -0.05 0.2\nv 0.05 0.05 0.2\nv -0.05 0.05 0.2\n"
                      "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
                      "f 4 1 5\nf 4 5 8\n";

class CcdRobotCli : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    writeFile(dir / "arm.urdf", kArmUrdf);
    writeFile(dir / "env.json", kEnv);
  }
};

TEST_F(CcdRobotCli, ContactMatchesLibrary) {
  const CliRun r = run({"ccd-robot", "--urdf", "arm.urdf", "--env", "env.json", "--from", "0,0", "--to", "1.5,0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "contact");
  EXPECT_EQ(j["collides"], true);
  EXPECT_EQ(j["link"], "fore");
  EXPECT_EQ(j["obstacle"], "b");
  EXPECT_TRUE(j["other_link"].is_null());
  for (const char* key : {"iterations", "distance_calls", "point_a", "point_b", "normal", "seconds", "toc"})
    EXPECT_TRUE(j.contains(key)) << key;

  const auto env = ccd::loadEnvironment((dir / "env.json").string());
  const ccd::RobotCcd ccd(robot::loadUrdf((dir / "arm.urdf").string()), env.obstacles);
  const auto lib = ccd.query(std::vector<double>{0, 0}, std::vector<double>{1.5, 0}, env.options());
  EXPECT_EQ(j["toc"].get<double>(), lib.toc);
  EXPECT_EQ(j["distance_calls"].get<int>(), lib.distance_calls);
  EXPECT_GT(lib.toc, 0.3);
  EXPECT_LT(lib.toc, 0.6);
}

// An environment file's settings, where it gives them, over the caller's options (the CLI's
// --tolerance and --max-iterations then override them in turn).
TEST(RobotEnvironment, OptionsTakeTheFilesSettingsWhereGiven) {
  ccd::Environment env;
  ccd::RobotCcdOptions mine;
  mine.check_limits = false;
  mine.max_iterations = 123;
  EXPECT_EQ(env.options(mine).tolerance, mine.tolerance);
  EXPECT_EQ(env.options(mine).max_iterations, 123);
  env.tolerance = 1e-3;
  const ccd::RobotCcdOptions o = env.options(mine);
  EXPECT_EQ(o.tolerance, 1e-3);
  EXPECT_EQ(o.max_iterations, 123);
  EXPECT_FALSE(o.check_limits);
  env.max_iterations = 7;
  EXPECT_EQ(env.options().max_iterations, 7);
  EXPECT_TRUE(env.options().check_limits);
}

TEST_F(CcdRobotCli, NamesThatAreNotUtf8StillGiveValidJson) {
  // A link named with a byte that is not UTF-8 ended the command as an internal failure
  // (exit 1, a JSON library message); its bytes are now replaced by U+FFFD.
  std::string urdf = kArmUrdf;
  for (std::size_t at = urdf.find("\"fore\""); at != std::string::npos; at = urdf.find("\"fore\"", at + 1))
    urdf.replace(at, 6, "\"fore\xff\"");
  writeFile(dir / "odd.urdf", urdf);
  const CliRun r = run({"ccd-robot", "--urdf", "odd.urdf", "--env", "env.json", "--from", "0,0", "--to", "1.5,0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "contact");
  EXPECT_EQ(j["link"], "fore\xef\xbf\xbd");
}

TEST_F(CcdRobotCli, FreeMeshEnvironmentTrajectoryBoundAndOutputFile) {
  writeFile(dir / "post.obj", kBoxObj);  // the same post, at the origin of the mesh file: inside the base
  const CliRun free = run({"ccd-robot", "--urdf", "arm.urdf", "--env", "env.json", "--from", "-1,0", "--to", "-0.5,0.5",
                           "--bound", "trajectory", "--output", "out.json"});
  ASSERT_EQ(free.exit_code, 0) << free.err;
  EXPECT_EQ(free.out, "");
  const auto j = nlohmann::json::parse(readFile(dir / "out.json"));
  EXPECT_EQ(j["status"], "free");
  EXPECT_TRUE(j["toc"].is_null());
  EXPECT_TRUE(j["link"].is_null());
  EXPECT_EQ(j["bound"], "trajectory");
  // A mesh file as the environment: the base box touches the post's mesh at the start.
  const CliRun mesh = run({"ccd-robot", "--urdf", "arm.urdf", "--env", "post.obj", "--from", "0,0", "--to", "1,0"});
  ASSERT_EQ(mesh.exit_code, 0) << mesh.err;
  EXPECT_EQ(nlohmann::json::parse(mesh.out)["status"], "initial_contact");
}

// An environment scene from a pipe (`--env <(generate)` is /dev/fd/N; here /dev/stdin):
// docs/cli.md allows it, and a path without ".json" that is not a regular file can only be a
// scene. It was taken as a mesh and refused ("not a regular file (a FIFO)").
TEST_F(CcdRobotCli, EnvironmentSceneFromAPipe) {
  const CliRun file = run({"ccd-robot", "--urdf", "arm.urdf", "--env", "env.json", "--from", "0,0", "--to", "1.5,0"});
  ASSERT_EQ(file.exit_code, 0) << file.err;
  const std::string command = "cd " + shellQuote(dir.string()) + " && cat env.json | " +
                              shellQuote(binary()) +
                              " ccd-robot --urdf arm.urdf --env /dev/stdin --from 0,0 --to 1.5,0 > piped.json 2> err.txt";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << readFile(dir / "err.txt");
  const auto piped = nlohmann::json::parse(readFile(dir / "piped.json"));
  const auto direct = nlohmann::json::parse(file.out);
  EXPECT_EQ(piped["status"], direct["status"]);
  EXPECT_EQ(piped["toc"], direct["toc"]);
}

// A free answer settled by hull slabs alone (an open triangle turning beside a small box,
// 5e-3 away) reports the closest pair it computed: points 5e-3 apart, not zeros.
TEST_F(CcdRobotCli, FreeAnswerSettledBySlabsReportsItsClosestPoints) {
  writeFile(dir / "tri.obj", "v 0 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 2 3\n");
  writeFile(dir / "plate.urdf", R"(<robot name="r"><link name="base"/>
    <link name="plate"><collision><geometry><mesh filename="tri.obj"/></geometry></collision></link>
    <joint name="j" type="continuous"><parent link="base"/><child link="plate"/><axis xyz="1 0 0"/></joint></robot>)");
  writeFile(dir / "box.json", R"({"obstacles": [{"box": [0.01, 0.01, 0.01], "pose": [0.01, 0.02, 0.02, 1, 0, 0, 0]}]})");
  const CliRun r = run({"ccd-robot", "--urdf", "plate.urdf", "--env", "box.json", "--from", "0", "--to", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "free");
  EXPECT_EQ(j["distance_calls"], 0);
  const Vec3 a(j["point_a"][0], j["point_a"][1], j["point_a"][2]), b(j["point_b"][0], j["point_b"][1], j["point_b"][2]);
  EXPECT_NEAR((b - a).norm(), 5e-3, 1e-6);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);  // on the triangle's plane
  EXPECT_NEAR(b.x(), 5e-3, 1e-12);  // on the box's face
}

TEST_F(CcdRobotCli, SelfCollision) {
  // Folding the elbow drives the forearm into the base (non-adjacent); the far sphere only.
  writeFile(dir / "far.json", R"({"obstacles": [{"sphere": 0.1, "pose": [-2, -2, 0, 1, 0, 0, 0]}]})");
  const std::vector<std::string> base = {"ccd-robot", "--urdf", "arm.urdf", "--env", "far.json", "--from", "0,0",
                                         "--to", "0,2.0", "--ignore-limits"};
  CliRun r = run(base);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "free");
  auto with = base;
  with.push_back("--self-collision");
  with[8] = "0,3.0";  // fold further: the forearm reaches the base
  r = run(with);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "contact") << r.out;
  EXPECT_EQ(j["link"], "fore");
  EXPECT_EQ(j["other_link"], "base");
  EXPECT_EQ(j["self_pairs"], 1);
  with.push_back("--skip-pair");
  with.push_back("base,fore");
  r = run(with);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "free");
}

TEST_F(CcdRobotCli, SrdfDisabledPairsAreSkipped) {
  // Folding the elbow drives the forearm into the base; an SRDF that disables that pair
  // leaves no self pair to check, so the same edge is free.
  writeFile(dir / "far.json", R"({"obstacles": [{"sphere": 0.1, "pose": [-2, -2, 0, 1, 0, 0, 0]}]})");
  writeFile(dir / "arm.srdf", "<robot name=\"arm\">\n  <disable_collisions link1=\"fore\" link2=\"base\" reason=\"Never\"/>\n</robot>\n");
  std::vector<std::string> args = {"ccd-robot", "--urdf", "arm.urdf", "--env", "far.json", "--from", "0,0",
                                    "--to", "0,3.0", "--ignore-limits", "--self-collision"};
  CliRun r = run(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "contact");
  args.push_back("--srdf");
  args.push_back("arm.srdf");
  r = run(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "free");
  EXPECT_EQ(j["self_pairs"], 0);
  // An enable_collisions entry brings an adjacent pair back.
  writeFile(dir / "adjacent.srdf", R"(<robot name="arm"><enable_collisions link1="upper" link2="fore"/></robot>)");
  args.back() = "adjacent.srdf";
  r = run(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["self_pairs"], 2);
}

// A robot without actuated joints (a fixture) has the empty joint vector: "" (refused as
// an empty value before). Elsewhere an empty vector is a length error naming the joints.
TEST_F(CcdRobotCli, ARobotWithoutJointsTakesEmptyVectors) {
  writeFile(dir / "fixture.urdf",
            "<robot name='f'><link name='base'><collision><origin xyz='0.55 0.55 0.4'/><geometry><box size='0.1 0.1 0.1'/>"
            "</geometry></collision></link></robot>");
  CliRun r = run({"ccd-robot", "--urdf", "fixture.urdf", "--env", "env.json", "--from", "", "--to", ""});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "free");  // 0.05 above the post
  writeFile(dir / "touching.urdf",
            "<robot name='f'><link name='base'><collision><origin xyz='0.55 0.55 0.2'/><geometry><box size='0.1 0.1 0.1'/>"
            "</geometry></collision></link></robot>");
  r = run({"ccd-robot", "--urdf", "touching.urdf", "--env", "env.json", "--from", "", "--to", ""});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "initial_contact");
  r = run({"ccd-robot", "--urdf", "arm.urdf", "--env", "env.json", "--from", "", "--to", "1,0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a joint vector has 0 values but the robot takes 2 (shoulder, elbow)"), std::string::npos) << r.err;
}

TEST_F(CcdRobotCli, BadInputExitsTwoWithOneMessageAndNoOutput) {
  writeFile(dir / "ball.urdf", std::string(kArmUrdf).replace(std::string(kArmUrdf).find("revolute"), 8, "ball"));
  writeFile(dir / "empty.json", R"({"tolerance": 1e-4})");
  // No link with collision geometry: nothing could collide (it used to answer "free").
  writeFile(dir / "bare.urdf", "<robot name='r'><link name='base'/><link name='l'><visual><geometry><box size='1 1 1'/>"
                               "</geometry></visual></link><joint name='shoulder' type='continuous'><parent link='base'/>"
                               "<child link='l'/></joint><link name='m'/><joint name='elbow' type='continuous'>"
                               "<parent link='l'/><child link='m'/></joint></robot>");
  writeFile(dir / "moving.json", R"({"b": {"sphere": 0.1, "pose": [1, 1, 0, 1, 0, 0, 0],
    "motion": {"type": "screw", "axis_point": [0, 0, 0], "axis_direction": [0, 0, 1], "angle": 1, "translation": 0}}})");
  writeFile(dir / "broken.json", "{\"b\": ");
  // Read as written, not re-serialised: a repeated key (nlohmann would keep the last one) and
  // an unknown key inside an obstacle are errors naming the key, as in `cdist ccd`.
  writeFile(dir / "twice.json", R"({"b": {"sphere": 0.1, "pose": [1, 1, 0, 1, 0, 0, 0]},
    "obstacles": [{"box": [1, 1, 1], "pose": [0, 0, 0, 1, 0, 0, 0], "pose": [5, 0, 0, 1, 0, 0, 0]}]})");
  writeFile(dir / "typo.json", R"({"obstacles": [{"sphere": 0.1, "pose": [1, 1, 0, 1, 0, 0, 0], "scael": 2}]})");
  writeFile(dir / "bad_a.json", R"({"a": {"sphere": -1, "pose": [0, 0, 0, 1, 0, 0, 0]},
    "b": {"sphere": 0.1, "pose": [1, 1, 0, 1, 0, 0, 0]}})");
  std::filesystem::create_directories(dir / "folder.json");
  const std::vector<std::string> ok = {"--urdf", "arm.urdf", "--env", "env.json", "--from", "0,0", "--to", "1,0"};
  auto with = [&](int index, const std::string& value) {
    std::vector<std::string> a = {"ccd-robot"};
    a.insert(a.end(), ok.begin(), ok.end());
    a[index + 1] = value;
    a.push_back("--output");
    a.push_back("out.json");
    return a;
  };
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {with(5, "0,0,0"), "a joint vector has 3 values but the robot takes 2 (shoulder, elbow)"},
      {with(7, "1"), "--to: "},
      {with(5, "0,abc"), "--from: value 2 'abc' is not a number"},
      {with(7, "1,"), "--to: expected comma-separated"},
      {with(7, "2.5,0"), "--to: joint 'shoulder' = 2.5 is outside its limits [-2, 2]"},
      {with(3, "nosuch.json"), "nosuch.json: cannot open"},
      {with(3, "nosuch.obj"), "nosuch.obj"},
      {with(3, "empty.json"), "empty.json: no obstacles"},
      {with(3, "moving.json"), "b.motion"},
      {with(3, "broken.json"), "broken.json"},
      {with(3, "twice.json"), "twice.json: key \"obstacles[0].pose\": given twice"},
      {with(3, "typo.json"), "typo.json: key \"obstacles[0].scael\": unknown key"},
      {with(3, "bad_a.json"), "bad_a.json: key \"a."},
      {with(3, "folder.json"), "folder.json: is a directory"},
      {with(1, "nosuch.urdf"), "nosuch.urdf"},
      {with(1, "ball.urdf"), "unknown type 'ball'"},
      {with(1, "bare.urdf"), "bare.urdf: no link has collision geometry"},
  };
  writeFile(dir / "typo.srdf", "<robot>\n<disable_collisions link1=\"base\" link2=\"forearm\"/>\n</robot>");
  for (const auto& [args, message] : cases) {
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2) << message << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << "expected '" << message << "' in: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(std::filesystem::exists(dir / "out.json")) << message;
  }
  // Bad options.
  for (const auto& extra : std::vector<std::vector<std::string>>{{"--bound", "chord"},
                                                                {"--tolerance", "-1"},
                                                                {"--max-iterations", "0"},
                                                                {"--max-seconds", "0"},
                                                                {"--skip-pair", "base,fore"},
                                                                {"--self-collision", "--skip-pair", "base"},
                                                                {"--self-collision", "--skip-pair", "base,nosuch"},
                                                                {"--srdf", "typo.srdf"},
                                                                {"--self-collision", "--srdf", "nosuch.srdf"},
                                                                {"--self-collision", "--srdf", "typo.srdf"}}) {
    std::vector<std::string> a = {"ccd-robot"};
    a.insert(a.end(), ok.begin(), ok.end());
    a.insert(a.end(), extra.begin(), extra.end());
    a.push_back("--output");
    a.push_back("out.json");
    const CliRun r = run(a);
    EXPECT_EQ(r.exit_code, 2) << extra[0] << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));
  }
  // The SRDF's error names the file, the line and the link.
  std::vector<std::string> srdf = {"ccd-robot"};
  srdf.insert(srdf.end(), ok.begin(), ok.end());
  for (const char* extra : {"--self-collision", "--srdf", "typo.srdf"}) srdf.push_back(extra);
  const CliRun typo = run(srdf);
  EXPECT_NE(typo.err.find("typo.srdf:2: <disable_collisions> names link 'forearm'"), std::string::npos) << typo.err;
  // A missing required option is bad usage as well.
  const CliRun r = run({"ccd-robot", "--urdf", "arm.urdf", "--env", "env.json", "--from", "0,0"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace cdist::testing
