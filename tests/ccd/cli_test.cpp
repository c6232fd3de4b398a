// `cdist ccd` (FORMATS.md): the JSON on stdout for a contact and a free scene, with both
// bounds and the option overrides; exit status 2 with one message naming the file and key on
// stderr (and nothing on stdout) for bad scenes and bad options.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string out, err;
};

class CcdCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* binary = std::getenv("CDIST_BINARY");
    if (!binary || !fs::exists(binary)) GTEST_SKIP() << "CDIST_BINARY not set (run through ctest)";
    binary_ = binary;
    dir_ = fs::temp_directory_path() / ("cdist_ccd_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  std::string scene(const std::string& text) {
    const std::string path = (dir_ / "scene.json").string();
    std::ofstream(path) << text;
    return path;
  }

  CliRun run(const std::string& args) {
    const std::string out = (dir_ / "out.txt").string(), err = (dir_ / "err.txt").string();
    const int raw = std::system((binary_ + " " + args + " >" + out + " 2>" + err).c_str());
    CliRun r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::stringstream o, e;
    o << std::ifstream(out).rdbuf();
    e << std::ifstream(err).rdbuf();
    r.out = o.str(), r.err = e.str();
    return r;
  }

  std::string binary_;
  fs::path dir_;
};

// Spheres closing at speed 10 from a gap of 3: first contact at t = 0.3.
const char* kContact = R"({"a": {"sphere": 1, "pose": [-5,0,0,1,0,0,0],
  "motion": {"type": "linear_angular", "center": [-5,0,0], "velocity": [10,0,0], "angular_velocity": [0,0,25]}},
  "b": {"box": [2,2,2], "pose": [0,0,0,1,0,0,0]}, "tolerance": 1e-6})";

TEST_F(CcdCli, ContactAsJson) {
  const std::string path = scene(kContact);
  for (const char* bound : {"displacement", "trajectory"}) {
    const CliRun r = run("ccd --scene " + path + " --bound " + bound);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["collides"], true);
    EXPECT_EQ(j["status"], "contact");
    EXPECT_LE(j["toc"].get<double>(), 0.3);
    EXPECT_GE(j["toc"].get<double>(), 0.3 - 1e-6);
    for (const char* key : {"iterations", "distance_calls", "seconds"}) EXPECT_TRUE(j[key].is_number()) << key;
    for (const char* key : {"point_a", "point_b", "normal"}) EXPECT_EQ(j[key].size(), 3u) << key;
    EXPECT_NEAR(j["normal"][0].get<double>(), 1.0, 1e-6);
  }
}

// A PLY of points without faces is a point set, as for `cdist disp`: its points hit the box.
// The point (1, 0, 0), moved by 3 along x, reaches the face x = 2.25 at τ = 1.25 / 3. (Before:
// "body mesh has no triangles".)
TEST_F(CcdCli, APointSetSceneBodyIsItsPoints) {
  std::ofstream(dir_ / "points.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                         "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string path = scene(R"({"a": {"mesh": "points.ply", "pose": [0,0,0,1,0,0,0],
    "motion": {"type": "screw_to", "pose": [3,0,0,1,0,0,0]}},
    "b": {"box": [0.5,0.5,0.5], "pose": [2.5,0.1,0.1,1,0,0,0]}})");
  const CliRun r = run("ccd --scene " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "contact");
  EXPECT_LE(j["toc"].get<double>(), 1.25 / 3);
  EXPECT_GE(j["toc"].get<double>(), (1.25 - 1e-4) / 3);
}

TEST_F(CcdCli, FreeHasNullTocAndOptionsOverride) {
  const std::string path = scene(R"({"a": {"capsule": [0.2, 1], "pose": [0,0,0,1,0,0,0],
    "motion": {"type": "screw", "axis_point": [0,0,0], "axis_direction": [1,0,0], "angle": 62.83, "translation": 0}},
    "b": {"cylinder": [0.5, 1], "pose": [0,3,0,1,0,0,0]}})");
  CliRun r = run("ccd --scene " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "free");
  EXPECT_EQ(j["collides"], false);
  EXPECT_TRUE(j["toc"].is_null());
  // An iteration budget of one on a contact scene: unresolved, the last safe time.
  r = run("ccd --scene " + scene(kContact) + " --max-iterations 1 --tolerance 1e-3");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unresolved");
  EXPECT_EQ(j["collides"], true);
  EXPECT_EQ(j["iterations"], 1);
  // A time budget far below the query's time on a spin that takes hundreds of turns near a
  // cylinder: unresolved after at least one turn.
  r = run("ccd --scene " + path + " --no-swept-sets --no-periodicity --tolerance 1e-7 --max-seconds 1e-9");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unresolved");
  EXPECT_GE(j["iterations"].get<int>(), 1);
}

TEST_F(CcdCli, InitialContact) {
  const CliRun r = run("ccd --scene " + scene(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]},
    "b": {"box": [1,1,1], "pose": [1.2,0,0,1,0,0,0]}})"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "initial_contact");
  EXPECT_EQ(j["toc"], 0.0);
}

TEST_F(CcdCli, BadInputExitsTwoWithOneMessage) {
  const std::string good = scene(kContact);
  struct Case {
    std::string args, needle;
  };
  const std::string bad_axis = (dir_ / "bad_axis.json").string();
  std::ofstream(bad_axis) << R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw",
    "axis_point": [0,0,0], "axis_direction": [0,0,0], "angle": 1, "translation": 0}},
    "b": {"sphere": 1, "pose": [3,0,0,1,0,0,0]}})";
  const std::string bad_motion = (dir_ / "bad_motion.json").string();
  std::ofstream(bad_motion) << R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "teleport"}},
    "b": {"sphere": 1, "pose": [3,0,0,1,0,0,0]}})";
  const std::string far = (dir_ / "far.json").string();
  std::ofstream(far) << R"({"a": {"sphere": 0.5, "pose": [9999999997,0,0,1,0,0,0], "motion": {"type": "linear_angular",
    "center": [9999999997,0,0], "velocity": [4,0,0], "angular_velocity": [0,0,0]}},
    "b": {"box": [1,1,1], "pose": [10000000000,0,0,1,0,0,0]}})";
  const Case cases[] = {
      {"ccd --scene " + bad_axis, "a.motion.axis_direction"},
      {"ccd --scene " + bad_motion, "a.motion.type"},
      {"ccd --scene " + (dir_ / "missing.json").string(), "missing.json"},
      {"ccd --scene " + good + " --bound fastest", "--bound: unknown bound 'fastest'"},
      // The rounding margin at 1e10 from the origin exceeds a quarter of δ = 1e-4: the message
      // names the scene file (it used to name nothing).
      {"ccd --scene " + far, far + ": CCD tolerance 0.0001 is too small for this scene"},
      {"ccd --scene " + good + " --tolerance 0", "tolerance"},
      {"ccd --scene " + good + " --max-iterations 0", "max-iterations"},
      {"ccd --scene " + good + " --max-seconds 0", "--max-seconds must be a positive number of seconds"},
      {"ccd --scene " + good + " --max-seconds -1", "--max-seconds must be a positive number of seconds"},
      {"ccd", "--scene"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args << ": " << r.out;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
  }
}

}  // namespace
