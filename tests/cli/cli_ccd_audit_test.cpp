// `cdist ccd` against inputs from the audit of FORMATS.md: a 20π spin finds the same first
// contact with both bounds; a misspelt or repeated key is one error naming it (a misspelt
// "motion" used to make the body static and prove "free"); a result that cannot be written
// to stdout is exit 2, not 0.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "cli_run.hpp"

namespace cdist::testing {
namespace {

class CcdAuditCli : public CliTest {
 protected:
  CliRun ccd(const std::string& scene, std::vector<std::string> extra = {}) {
    writeFile(dir / "scene.json", scene);
    std::vector<std::string> args{"ccd", "--scene", "scene.json"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  }
};

// A 7 x 0.2 x 0.2 bar spinning ten turns about z, and a ball of radius 0.5 at (0, 3, 0).
const char* kSpin = R"({"a": {"box": [7, 0.2, 0.2], "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw",
  "axis_point": [0,0,0], "axis_direction": [0,0,1], "angle": 62.83185307179586, "translation": 0}},
  "b": {"sphere": 0.5, "pose": [0,3,0,1,0,0,0]}})";

TEST_F(CcdAuditCli, TwentyPiSpinWithBothBounds) {
  // The bar's side face (0.1 from its axis) first touches the ball when the bar is at the
  // angle β below the ball's direction with 3 sin β - 0.1 = 0.5 (the foot, 3 cos β ≈ 2.94,
  // lies on the bar): at the rotation angle φ = π/2 - asin(0.2), i.e. τ = φ / 20π.
  const double toc_true = (M_PI / 2 - std::asin(0.2)) / (20 * M_PI);
  for (const char* bound : {"displacement", "trajectory"}) {
    SCOPED_TRACE(bound);
    const CliRun r = ccd(kSpin, {"--bound", bound});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "contact");
    EXPECT_EQ(j["collides"], true);
    EXPECT_EQ(j["bound"], bound);
    const double toc = j["toc"].get<double>();
    EXPECT_LE(toc, toc_true + 1e-12) << "never later than the true first contact";
    // Within the tolerance 1e-4 of contact: the face moves at most 3.5 per radian.
    EXPECT_GT(toc, toc_true - 1e-4 / (3.0 * 20 * M_PI) - 1e-9);
  }
}

TEST_F(CcdAuditCli, SpinNextToABallIsOneSweptCheckUnlessThePlainLoopIsAsked) {
  // The bar of kSpin with the ball at (0, 4.1, 0): its near side at 3.6 is beyond the 3.5014
  // that the bar's corners reach (sqrt(3.5² + 0.1²)), so the spin is free for any number of
  // turns, and the swept-set certificate proves it at once.
  std::string scene = kSpin;
  scene.replace(scene.find("[0,3,0,1,0,0,0]"), 15, "[0,4.1,0,1,0,0,0]");
  for (const char* bound : {"displacement", "trajectory"}) {
    SCOPED_TRACE(bound);
    CliRun r = ccd(scene, {"--bound", bound});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "free");
    EXPECT_EQ(j["iterations"], 1);
    EXPECT_EQ(j["swept_checks"], 1);
    r = ccd(scene, {"--bound", bound, "--no-swept-sets"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "free");
    EXPECT_GT(j["iterations"].get<int>(), 10);
    EXPECT_EQ(j["swept_checks"], 0);
  }
}

TEST_F(CcdAuditCli, ReusedDistancesSpareEvaluationsUnlessTurnedOff) {
  // The bar of kSpin with the ball at (0, 4.05, 0): its near side at 3.55 is 0.05 beyond the
  // corners' reach, so the swept set touches nothing, but without it the loop walks round ten times; from the second turn
  // on, the distances of the first serve again (displacement bound only).
  std::string scene = kSpin;
  scene.replace(scene.find("[0,3,0,1,0,0,0]"), 15, "[0,4.05,0,1,0,0,0]");
  // (Without periodicity too: the loop would otherwise stop after the first turn.)
  CliRun r = ccd(scene, {"--no-swept-sets", "--no-periodicity"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto reused = nlohmann::json::parse(r.out);
  r = ccd(scene, {"--no-swept-sets", "--no-periodicity", "--no-reuse"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto plain = nlohmann::json::parse(r.out);
  r = ccd(scene, {"--no-swept-sets", "--no-periodicity", "--bound", "trajectory"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto mu = nlohmann::json::parse(r.out);
  for (const auto& j : {reused, plain, mu}) EXPECT_EQ(j["status"], "free");
  EXPECT_GT(reused["reused_steps"].get<int>(), 0);
  EXPECT_EQ(plain["reused_steps"], 0);
  EXPECT_EQ(mu["reused_steps"], 0);
  EXPECT_LT(2 * reused["iterations"].get<int>(), plain["iterations"].get<int>());
}

TEST_F(CcdAuditCli, ASpinInPlaceStopsAfterItsFirstTurnUnlessTurnedOff) {
  // The bar and ball of the test above, without the swept set: the bar spins in place next to
  // a static ball, so its configuration repeats every tenth of the interval ("period"), and
  // the loop proves one turn only. The key is null for a motion that does not repeat (here
  // the same spin with a slide along the axis).
  std::string scene = kSpin;
  scene.replace(scene.find("[0,3,0,1,0,0,0]"), 15, "[0,4.05,0,1,0,0,0]");
  CliRun r = ccd(scene, {"--no-swept-sets"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto periodic = nlohmann::json::parse(r.out);
  r = ccd(scene, {"--no-swept-sets", "--no-periodicity"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto walked = nlohmann::json::parse(r.out);
  std::string sliding = scene;
  sliding.replace(sliding.find("\"translation\": 0"), 16, "\"translation\": 0.001");
  r = ccd(sliding, {"--no-swept-sets"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto slides = nlohmann::json::parse(r.out);
  for (const auto& j : {periodic, walked, slides}) EXPECT_EQ(j["status"], "free");
  EXPECT_NEAR(periodic["period"].get<double>(), 0.1, 1e-9);
  EXPECT_TRUE(walked["period"].is_null());
  EXPECT_TRUE(slides["period"].is_null());
  const auto turns = [](const nlohmann::json& j) { return j["iterations"].get<int>() + j["reused_steps"].get<int>(); };
  EXPECT_LT(5 * turns(periodic), turns(walked));
  EXPECT_LT(5 * turns(periodic), turns(slides));
}

TEST_F(CcdAuditCli, APartCarriedWithItsGripperIsFreeInOneTurnUnlessTurnedOff) {
  // A gripper (box) and the ball it holds 2e-4 below it, both carried by screw_to from one
  // placement to another: a turn of 2 acos(0.6) ≈ 106° about x and a translation of 3 (the
  // ball's end: R (0, 0, −0.2502) + (3, 0, 0)). The two screws are the same motion given
  // about different points (to the rounding of the decimals); the distance never changes.
  const char* scene = R"({"a": {"box": [0.3, 0.3, 0.3], "pose": [0,0,0,1,0,0,0],
      "motion": {"type": "screw_to", "pose": [3,0,0,0.6,0.8,0,0]}},
    "b": {"sphere": 0.1, "pose": [0,0,-0.2502,1,0,0,0],
      "motion": {"type": "screw_to", "pose": [3,0.240192,0.070056,0.6,0.8,0,0]}}})";
  CliRun r = ccd(scene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto together = nlohmann::json::parse(r.out);
  r = ccd(scene, {"--no-relative-motion"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto own = nlohmann::json::parse(r.out);
  for (const auto& j : {together, own}) EXPECT_EQ(j["status"], "free");
  EXPECT_EQ(together["iterations"], 1);
  EXPECT_EQ(together["relative_steps"], 1);
  EXPECT_EQ(own["relative_steps"], 0);
  EXPECT_GT(own["iterations"].get<int>(), 100);
}

TEST_F(CcdAuditCli, ABoxGlidingOverAFloorTakesFewTurnsUnlessTheTriangleSlabsAreOff) {
  // A cube mesh (side 0.4) gliding 1e-3 above a floor towards a wall 0.75 ahead, moving 0.5:
  // free. The floor's slabs do not close, so the triangle slabs step over the whole glide in a
  // few turns; without them every step is the floor gap's worth.
  writeFile(dir / "cube.obj",
            "v -0.2 -0.2 -0.2\nv 0.2 -0.2 -0.2\nv -0.2 0.2 -0.2\nv 0.2 0.2 -0.2\n"
            "v -0.2 -0.2 0.2\nv 0.2 -0.2 0.2\nv -0.2 0.2 0.2\nv 0.2 0.2 0.2\n"
            "f 1 3 7\nf 1 7 5\nf 2 6 8\nf 2 8 4\nf 1 5 6\nf 1 6 2\nf 3 4 8\nf 3 8 7\n"
            "f 1 2 4\nf 1 4 3\nf 5 7 8\nf 5 8 6\n");
  // The floor [−2, 2]², and a wall 0.1 thick from x = 0.95 (its face towards the cube).
  writeFile(dir / "room.obj",
            "v -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\n"
            "v 0.95 -2 0\nv 1.05 -2 0\nv 0.95 2 0\nv 1.05 2 0\nv 0.95 -2 1\nv 1.05 -2 1\nv 0.95 2 1\nv 1.05 2 1\n"
            "f 1 2 3\nf 1 3 4\n"
            "f 5 7 11\nf 5 11 9\nf 6 10 12\nf 6 12 8\nf 5 9 10\nf 5 10 6\nf 7 8 12\nf 7 12 11\nf 9 11 12\nf 9 12 10\n");
  const char* scene = R"({"a": {"mesh": "cube.obj", "pose": [0,0,0.201,1,0,0,0],
      "motion": {"type": "linear_angular", "center": [0,0,0.201], "velocity": [0.5,0,0], "angular_velocity": [0,0,0]}},
    "b": {"mesh": "room.obj", "pose": [0,0,0,1,0,0,0]}})";
  CliRun r = ccd(scene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto slabs = nlohmann::json::parse(r.out);
  r = ccd(scene, {"--no-triangle-slabs"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plain = nlohmann::json::parse(r.out);
  for (const auto& j : {slabs, plain}) EXPECT_EQ(j["status"], "free");
  EXPECT_GT(slabs["triangle_slab_steps"].get<int>(), 0);
  EXPECT_LE(slabs["iterations"].get<int>(), 6);
  EXPECT_EQ(plain["triangle_slab_steps"], 0);
  EXPECT_GT(plain["iterations"].get<int>(), 100);
}

TEST_F(CcdAuditCli, MisspeltOrRepeatedKeysAreOneError) {
  const char* bodies = R"("b": {"sphere": 1, "pose": [5,0,0,1,0,0,0]})";
  for (const auto& [scene, needle] : std::vector<std::pair<std::string, std::string>>{
           {std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motoin": {"type": "linear_angular",
              "center": [0,0,0], "velocity": [9,0,0], "angular_velocity": [0,0,0]}}, )") + bodies + "}",
            "\"a.motoin\": unknown key"},
           {std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )") + bodies + R"(, "tolerance": 1,
              "tolerance": 1e-4})",
            "\"tolerance\": given twice"},
           // "obstacles" (read by ccd-robot) used to be ignored: "free" although one is hit.
           {std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )") + bodies +
                R"(, "obstacles": [{"sphere": 1, "pose": [0.5,0,0,1,0,0,0]}]})",
            "\"obstacles\": cdist ccd checks the bodies"}}) {
    const CliRun r = ccd(scene);
    EXPECT_EQ(r.exit_code, 2) << scene;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("cdist: error: scene.json: key ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  }
}

TEST_F(CcdAuditCli, FailedStdoutWriteIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  writeFile(dir / "scene.json", kSpin);
  const auto err = dir / "err.txt";
  EXPECT_EQ(runInShell("ccd --scene scene.json >/dev/full 2>err.txt"), 2);
  EXPECT_NE(readFile(err).find("cannot write the result to stdout"), std::string::npos) << readFile(err);
}

}  // namespace
}  // namespace cdist::testing
