// Face contacts: a body resting a hair's breadth above a wide floor (a box on a table, a
// cylinder lying on the ground), sliding along it and turning about the vertical — the
// commonest near-contact of a dynamics engine. The hulls' slab (hull_gap.cpp) must certify
// the gap along the floor's normal, so that motion along the floor costs nothing: GJK's own
// direction, a vector of length 3e-7 combined from vertices 100 away, is off by ~1e-8 rad,
// and the support gap along it over a floor 200 wide came out ≤ 0. The loop then crept along
// at 3e-7 per turn and ended unresolved, or not, by which of the floor's tied corners GJK
// happened to meet first: it depended on the order of the floor's vertices.
//
// The ground truth is analytic: every motion here keeps the body's lowest points at the same
// height (translation along the floor, rotation about a vertical axis through the body), so
// the gap is the starting gap throughout, and every answer must be free.
#include <cdist/ccd/ccd.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Resting {
  std::string name;
  Body body;
  Pose pose;  // lowest points at z = 0
};

std::vector<Resting> restingBodies() {
  const Pose lying = Pose(Eigen::AngleAxisd(0.5 * kPi, Vec3::UnitY()));  // axis along x
  return {
      {"box", Body::box(Vec3(1.0, 0.5, 0.3)), testing::at(0.1, 0.2, 0.15)},
      {"box mesh", Body::mesh(testing::boxMesh(Vec3(0.4, 0.7, 0.2))), testing::at(-0.3, 0.1, 0.1)},
      {"lying cylinder", Body::cylinder(0.1, 1.0), testing::at(0.1, 0.2, 0.1) * lying},
      {"lying capsule", Body::capsule(0.1, 1.0), testing::at(0.1, 0.2, 0.1) * lying},
  };
}

std::vector<std::pair<std::string, Body>> wideFloors() {
  const Mesh slab = testing::boxMesh(Vec3(200, 200, 1));
  std::vector<std::pair<std::string, Body>> floors = {{"box floor", Body::box(Vec3(200, 200, 1))}};
  for (std::uint64_t seed : {0, 1, 2, 3, 4, 5, 6, 7})
    floors.push_back({"mesh floor, vertex order " + std::to_string(seed), Body::mesh(testing::withShuffledVertices(slab, seed))});
  return floors;
}

TEST(FaceContacts, BodiesSlidingJustAboveAWideFloorAreFreeInAFewTurns) {
  CcdOptions options;
  options.tolerance = 6e-8;
  int cases = 0;
  for (const auto& [floor_name, floor] : wideFloors())
    for (const Resting& body : restingBodies()) {
      const CcdChecker checker(body.body, floor);
      for (double yaw : {0.0, 0.3, 0.25 * kPi, 1.0})
      for (double gap : {3e-7, 2e-6}) {
        const Pose floor_pose = testing::at(0, 0, -0.5) * Pose(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));  // top face at z = 0
        Pose start = body.pose;
        start.translation().z() += gap;
        const Vec3 centre = start.translation();
        for (const Motion& motion : {Motion::linearAngular(start, centre, Vec3(1.0, 0, 0), Vec3::Zero()),
                                     Motion::linearAngular(start, centre, Vec3(0, -1.0, 0), Vec3::Zero()),
                                     Motion::linearAngular(start, centre, Vec3(1.0, 0.3, 0), Vec3::Zero()),
                                     Motion::linearAngular(start, centre, Vec3(-0.5, 2.0, 0), Vec3(0, 0, 3.0)),
                                     Motion::linearAngular(start, centre, Vec3::Zero(), Vec3(0, 0, -40.0))}) {
          const CcdResult r = checker.query(motion, Motion::stationary(floor_pose), options);
          const std::string what = body.name + " over " + floor_name + " turned by " + std::to_string(yaw) + ", gap " +
                                   (gap < 1e-6 ? "3e-7" : "2e-6");
          EXPECT_EQ(r.status, CcdStatus::Free) << what << ": " << toString(r.status) << " after " << r.iterations;
          EXPECT_LE(r.iterations, 3) << what;
          ++cases;
        }
      }
    }
  EXPECT_EQ(cases, 9 * 4 * 4 * 2 * 5);
}

}  // namespace
}  // namespace cdist::ccd
