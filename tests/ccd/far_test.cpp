// CCD far from the origin. Every exact distance computes in the pair's own frame, so the
// distance margin grows with the scene's distance from the origin only by 1e-13 of it (the
// rounding of placing points in world coordinates; docs/ccd.md, "Distance margin"). Scenes
// 10⁵ … 10⁷ from the origin are answered at the default tolerance δ = 1e-4 (they used to be
// refused beyond ~1.4e5), and every answer is checked against the ground truth of the same
// scene: free only where it finds no contact, a toc never later than its first contact.
#include <cdist/ccd/ccd.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "ground_truth.hpp"
#include "test_helpers.hpp"
#include "truth_cases.hpp"

namespace cdist::ccd {
namespace {

struct FarScene {
  Motion a, b;
  truth::TruthScene truth;
};

// Body `ta` flies at the static or slowly moving `tb` while turning up to two turns; `frame`
// places the whole scene (the scene's own coordinates are within a few units of its origin).
FarScene farScene(const testing::TruthCase& ta, const testing::TruthCase& tb, std::mt19937_64& rng, const Pose& frame) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const Pose pa = frame * testing::randomPose(rng, 2.5), pb = frame * Pose(Eigen::Quaterniond::UnitRandom());
  const Vec3 centre_a = pa.translation(), centre_b = pb.translation();
  const Vec3 aim = (centre_b - centre_a) + frame.linear() * testing::randomVec(rng, 0.8);
  const Vec3 velocity_a = aim * (0.6 + 0.8 * u01(rng));
  const Vec3 omega_a = frame.linear() * testing::randomVec(rng).normalized() * (4 * 3.14159265358979 * u(rng));
  const bool b_moves = u01(rng) < 0.5;
  const Vec3 velocity_b = b_moves ? Vec3(frame.linear() * testing::randomVec(rng, 0.3)) : Vec3::Zero();
  const Vec3 omega_b = b_moves ? Vec3(frame.linear() * testing::randomVec(rng, 0.5)) : Vec3::Zero();
  FarScene s;
  s.a = Motion::linearAngular(pa, centre_a, velocity_a, omega_a);
  s.b = b_moves ? Motion::linearAngular(pb, centre_b, velocity_b, omega_b) : Motion::stationary(pb);
  s.truth.a = ta.truth, s.truth.a.pose = pa, s.truth.a.motion = truth::linearAngularMotion(centre_a, velocity_a, omega_a);
  s.truth.b = tb.truth, s.truth.b.pose = pb;
  s.truth.b.motion = b_moves ? truth::linearAngularMotion(centre_b, velocity_b, omega_b) : truth::staticMotion();
  return s;
}

TEST(FarFromTheOrigin, AnswersAgreeWithTheGroundTruthAtTheDefaultTolerance) {
  std::mt19937_64 rng(2026'12'24);
  const std::vector<testing::TruthCase> cases = testing::meshBoxCapsule(rng);
  const int pairs[][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 1}};
  int free = 0, contacts = 0, unresolved = 0, truth_hits = 0;
  for (double offset : {1e5, 1e6, 1e7}) {
    truth::TruthOptions truth_options;
    truth_options.distance_error = 1e-9 + 1e-14 * offset;  // its own poses carry ulps of the offset too
    for (const auto& pair : pairs) {
      const CcdChecker checker(cases[pair[0]].body, cases[pair[1]].body);
      for (int trial = 0; trial < 6; ++trial) {
        const Pose frame = Pose(Eigen::Translation3d(testing::randomVec(rng).normalized() * offset)) *
                           Pose(Eigen::Quaterniond::UnitRandom());
        const FarScene scene = farScene(cases[pair[0]], cases[pair[1]], rng, frame);
        const std::string what = "offset " + std::to_string(offset) + " pair " + std::to_string(pair[0]) + "-" +
                                 std::to_string(pair[1]) + " trial " + std::to_string(trial);
        CcdResult r;
        ASSERT_NO_THROW(r = checker.query(scene.a, scene.b)) << what;
        const truth::TruthResult tr = truth::groundTruth(scene.truth, truth_options);
        ASSERT_FALSE(tr.exhausted) << what;
        truth_hits += tr.collides;
        if (tr.collides) {
          EXPECT_TRUE(r.collides) << what << ": a contact reported free";
        }
        if (r.collides && r.status != CcdStatus::Unresolved) {
          EXPECT_LE(r.toc, tr.collides ? tr.toc_hi : 1.0) << what;
          if (!tr.collides) {  // a contact the truth does not see: within δ (plus its ε) of touching
            EXPECT_LE(tr.min_distance, CcdOptions{}.tolerance + 1e-6) << what;
          }
        }
        free += r.status == CcdStatus::Free;
        contacts += r.status == CcdStatus::Contact || r.status == CcdStatus::InitialContact;
        unresolved += r.status == CcdStatus::Unresolved;
      }
    }
  }
  std::printf("free %d contacts %d truth hits %d unresolved %d\n", free, contacts, truth_hits, unresolved);
  EXPECT_GE(free, 15);
  EXPECT_GE(contacts, 15);
  EXPECT_GE(truth_hits, 15);
  EXPECT_EQ(unresolved, 0);
}

}  // namespace
}  // namespace cdist::ccd
