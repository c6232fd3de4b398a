// Every DISP method returns what brute force over all vertices returns (Theorem 1 and the
// exactness of each acceleration), on random pose pairs and on edge poses.
#include <cdist/disp.hpp>
#include <cdist/error.hpp>
#include <gtest/gtest.h>

#include "support/mesh_paths.hpp"

#include <limits>
#include <random>

using namespace cdist;

namespace {
std::vector<Vec3> randomCloud(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> N;
  std::vector<Vec3> p(n);
  for (auto& v : p) v = Vec3(N(rng), 0.5 * N(rng), 2 * N(rng));
  return p;
}
Pose randomPose(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> N;
  return makePose(Vec3(N(rng), N(rng), N(rng)) * scale, N(rng), N(rng), N(rng), N(rng));
}
}  // namespace

TEST(DispMethods, AllEqualBruteForceOnRandomPoses) {
  std::mt19937_64 rng(1);
  const auto pts = randomCloud(2000, rng);
  RigidModel model(pts);
  for (int i = 0; i < 10000; ++i) {
    const Pose q0 = randomPose(rng, 3), q1 = randomPose(rng, 3);
    const double ref = dispBruteForce(pts, q0, q1).disp;
    for (auto m : {DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv,
                   DispMethod::Auto}) {
      const auto r = model.disp(q0, q1, m);
      ASSERT_NEAR(r.disp, ref, 1e-12 * std::max(1.0, ref)) << toString(m) << " query " << i;
      ASSERT_NEAR(dispBruteForce({pts[r.vertex]}, q0, q1).disp, ref, 1e-12 * std::max(1.0, ref)) << toString(m);
    }
  }
}

// The batch query (one q0, many q1; split over threads when large) answers exactly as the
// single query, in input order.
TEST(DispMethods, BatchEqualsSingleQueries) {
  std::mt19937_64 rng(2);
  const auto pts = randomCloud(500, rng);
  RigidModel model(pts);
  const Pose q0 = randomPose(rng, 2);
  std::vector<Pose> q1(10000);
  for (auto& q : q1) q = randomPose(rng, 2);
  std::vector<DispResult> out(q1.size());
  for (auto m : {DispMethod::Ssv, DispMethod::Hull, DispMethod::Walk})
    for (unsigned threads : {0u, 1u, 3u}) {
      std::fill(out.begin(), out.end(), DispResult{-1.0, 0});
      model.dispBatch(q0, q1.data(), q1.size(), out.data(), m, threads);
      for (std::size_t i = 0; i < q1.size(); ++i) {
        const auto single = model.disp(q0, q1[i], m);
        ASSERT_EQ(out[i].disp, single.disp) << toString(m) << " threads " << threads << " #" << i;
        ASSERT_EQ(out[i].vertex, single.vertex) << toString(m) << " threads " << threads << " #" << i;
      }
    }
}

// A non-finite pose in a batch split over threads: one typed error once every thread has
// finished, never std::terminate (an error thrown in a worker, or one thrown on the calling
// thread while the workers were still joinable, aborted the process). Any chunk may hold it.
TEST(DispMethods, BatchOverThreadsReportsABadPoseAsAnError) {
  std::mt19937_64 rng(5);
  const RigidModel model(randomCloud(200, rng));
  std::vector<Pose> q1(6000);
  for (auto& q : q1) q = randomPose(rng, 1.0);
  std::vector<DispResult> out(q1.size());
  for (std::size_t bad : {std::size_t{10}, std::size_t{2999}, q1.size() - 1})
    for (unsigned threads : {0u, 2u, 3u}) {
      std::vector<Pose> poses = q1;
      poses[bad].matrix()(0, 3) = std::numeric_limits<double>::quiet_NaN();
      EXPECT_THROW(model.dispBatch(Pose::Identity(), poses.data(), poses.size(), out.data(), DispMethod::Auto, threads),
                   Error)
          << "bad pose " << bad << ", threads " << threads;
    }
}

// Edge poses: identical poses, pure translation, a quaternion and its negation, tiny angles,
// angles at and near π, and a model far from the origin.
TEST(DispMethods, EdgePosesEqualBruteForce) {
  std::mt19937_64 rng(3);
  for (double offset : {0.0, 1e6}) {
    auto pts = randomCloud(800, rng);
    for (auto& p : pts) p += Vec3(offset, -offset, 0.5 * offset);
    RigidModel model(pts);
    const Vec3 centre(offset, -offset, 0.5 * offset);
    std::vector<std::pair<Pose, Pose>> cases;
    const Pose base = randomPose(rng, 1);
    cases.push_back({base, base});
    Pose shifted = base;
    shifted.translation() += Vec3(0.3, -0.2, 0.7);
    cases.push_back({base, shifted});
    // 2 acos(1/4) ≈ 151°: where the body-frame screw switches from the trace form of the
    // rotation's quaternion to Eigen's conversion (body_screw.hpp).
    const double switch_angle = 2 * std::acos(0.25);
    for (double angle : {1e-12, 1e-8, 1e-3, 2.0, switch_angle - 1e-9, switch_angle, switch_angle + 1e-9, 2.9,
                         M_PI - 1e-9, M_PI}) {
      for (int k = 0; k < 4; ++k) {
        const Vec3 axis = Vec3::Random().normalized();
        Pose q1 = Pose::Identity();
        q1.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * base.linear();
        // rotate about the model's own centre and about the world origin, with a translation
        q1.translation() = base.translation() + (k % 2 ? Vec3::Zero() : Vec3(Vec3::Random()));
        if (k >= 2) q1.translation() += (base.linear() - q1.linear()) * centre;
        cases.push_back({base, q1});
      }
    }
    const Eigen::Quaterniond q(base.linear());
    cases.push_back({makePose(base.translation(), q.w(), q.x(), q.y(), q.z()),
                     makePose(base.translation() + Vec3(1, 2, 3), -q.w(), -q.x(), -q.y(), -q.z())});
    const double size = modelSize(pts);
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const auto& [q0, q1] = cases[c];
      const double ref = dispBruteForce(pts, q0, q1).disp;
      // Poses far from the origin carry rounding of ε·|t| in the input itself.
      const double tol = 1e-12 * std::max({1.0, ref, size}) + 1e-15 * offset * 8;
      for (auto m : {DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv,
                     DispMethod::Auto})
        EXPECT_NEAR(model.disp(q0, q1, m).disp, ref, tol) << toString(m) << " case " << c << " offset " << offset;
    }
  }
}

namespace {

// Random pose pairs for a model: half rotate about the world origin, half about the model's
// own centre (the precise regime for a model far from the origin).
std::pair<Pose, Pose> randomPair(std::mt19937_64& rng, const Vec3& centre, double size, bool about_centre) {
  Pose q0 = randomPose(rng, size), q1 = randomPose(rng, size);
  if (about_centre) {
    q0.translation() += centre - q0.linear() * centre;
    q1.translation() += centre - q1.linear() * centre;
  }
  return {q0, q1};
}

void expectAllMethodsMatchBruteForce(const std::vector<Vec3>& pts, int pairs, std::uint64_t seed,
                                     const std::string& name) {
  RigidModel model(pts);
  std::mt19937_64 rng(seed);
  Vec3 lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 centre = 0.5 * (lo + hi);
  const double size = std::max(modelSize(pts), 1e-3);
  int failures = 0;
  for (int i = 0; i < pairs && failures < 5; ++i) {
    const auto [q0, q1] = randomPair(rng, centre, size, i % 2 == 1);
    const double ref = dispBruteForce(pts, q0, q1).disp;
    // The issue's tolerance, plus the rounding that poses far from the origin carry.
    const double tol = 1e-12 * std::max(ref, size) + 16e-16 * (centre.norm() + q0.translation().norm());
    for (auto m : {DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv,
                   DispMethod::Auto}) {
      const auto r = model.disp(q0, q1, m);
      const double realised = dispBruteForce({pts[r.vertex]}, q0, q1).disp;
      if (std::abs(r.disp - ref) > tol || std::abs(realised - ref) > tol) {
        ADD_FAILURE() << name << ": " << toString(m) << " pair " << i << " gives " << r.disp << " (vertex "
                      << r.vertex << " realises " << realised << "), brute force " << ref;
        ++failures;
      }
    }
  }
}

}  // namespace

// 10,000 random pose pairs on every small model the project owns, degenerate ones included.
TEST(DispMethods, ProjectModelsEqualBruteForce) {
  const char* models[] = {"tetrahedron.obj", "cube.off", "cube.stl", "flat_square.obj", "segment.obj",
                          "point.ply", "repeated_point.obj", "duplicates.ply", "torus_knot.ply",
                          "far_knot.obj", "cloud.ply", "cloud.obj", "multi_object.obj", "scene.dae"};
  std::uint64_t seed = 100;
  for (const char* name : models) {
    const Mesh mesh = loadMesh(cdist::testing::projectMesh(name));
    expectAllMethodsMatchBruteForce(mesh.vertices, 10000, seed++, name);
  }
}

// Hundreds of random pose pairs on each real benchmark model that is present.
TEST(DispMethods, RealModelsEqualBruteForce) {
  const char* models[] = {"dragon.ply",  "dragon_res2.ply", "dragon_res4.ply", "bunny00.off",
                          "bunny_lowres.ply", "armadillo.off", "hand.off", "fandisk.off"};
  int found = 0;
  std::uint64_t seed = 200;
  for (const char* name : models) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (path.empty()) continue;
    ++found;
    const Mesh mesh = loadMesh(path);
    expectAllMethodsMatchBruteForce(mesh.vertices, mesh.vertices.size() > 100000 ? 200 : 500, seed++, name);
  }
  if (found == 0) GTEST_SKIP() << cdist::testing::missingMeshMessage("dragon.ply (and the other models)");
}

// DISP(q, q) is exactly zero for every method, not merely within rounding.
TEST(DispMethods, IdenticalPosesGiveExactlyZero) {
  std::mt19937_64 rng(4);
  const auto pts = randomCloud(300, rng);
  RigidModel model(pts);
  for (int i = 0; i < 200; ++i) {
    const Pose q = randomPose(rng, 5);
    for (auto m : {DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv,
                   DispMethod::Auto})
      ASSERT_EQ(model.disp(q, q, m).disp, 0.0) << toString(m);
  }
}

namespace {
// max over the points of the distance to the line through a along w (w = 0: to the point a).
double bruteDistanceToLine(const std::vector<Vec3>& pts, const Vec3& a, const Vec3& w) {
  const double n = w.norm();
  double best = 0;
  for (const auto& p : pts) {
    const Vec3 r = p - a;
    best = std::max(best, n > 0 ? (r - w * (w.dot(r) / (n * n))).norm() : r.norm());
  }
  return best;
}
}  // namespace

// η (the largest distance of the model to a line) for lines through the model and up to 10^7
// model sizes away: the single-precision SSV search with its double-precision decision, and,
// beyond 10^6 sizes, the plain scan that takes over.
TEST(DispMethods, MaxDistanceToNearAndFarLinesEqualsBruteForce) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> N;
  std::vector<std::vector<Vec3>> models = {randomCloud(3000, rng), loadMesh(cdist::testing::projectMesh("torus_knot.ply")).vertices,
                                           loadMesh(cdist::testing::projectMesh("far_knot.obj")).vertices};
  for (const auto& pts : models) {
    RigidModel model(pts);
    const double size = modelSize(pts);
    Vec3 centre = Vec3::Zero();
    for (const auto& p : pts) centre += p / double(pts.size());
    for (double reach : {0.0, 0.3, 1.0, 10.0, 1e3, 1e5, 9e5, 1.1e6, 1e7}) {
      for (int i = 0; i < 200; ++i) {
        const Vec3 w(N(rng), N(rng), N(rng));
        const Vec3 a = centre + Vec3(N(rng), N(rng), N(rng)).normalized() * reach * size;
        const double ref = bruteDistanceToLine(pts, a, w);
        ASSERT_NEAR(model.maxDistanceToLine(a, w), ref, 1e-12 * ref) << "reach " << reach << " line " << i;
        const double ref_point = bruteDistanceToLine(pts, a, Vec3::Zero());
        ASSERT_NEAR(model.maxDistanceToPoint(a), ref_point, 1e-12 * ref_point) << "reach " << reach;
      }
    }
  }
}

// Quad precision where the compiler has it, for a reference independent of double's rounding.
#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 Quad;
#else
typedef long double Quad;
#endif

// ‖q1 p − q0 p‖² over the points, every product and sum in quad precision from the poses'
// own numbers.
double quadDispSq(const std::vector<Vec3>& pts, const Pose& q0, const Pose& q1) {
  Quad best = 0;
  for (const Vec3& p : pts) {
    Quad sum = 0;
    for (int i = 0; i < 3; ++i) {
      Quad d = Quad(q1.translation()[i]) - Quad(q0.translation()[i]);
      for (int j = 0; j < 3; ++j) d += (Quad(q1.linear()(i, j)) - Quad(q0.linear()(i, j))) * Quad(p[j]);
      sum += d * d;
    }
    best = std::max(best, sum);
  }
  return double(best);
}

// Models 1e3 to 1e9 from their frame's origin meet the contract itself — relative 1e-12, or
// 1e-12 of the model's size — against a quad-precision reference: a pure translation (the
// body-frame screw formed R0ᵀR1 − I, ~1e-16 whatever the motion: 1.5e-11 off at 1e6), turns
// about the model's centre (the centre's displacement cancelled in double: 1.8e-10 off at 1e6,
// brute force included) and random placements.
TEST(DispMethods, ModelsFarFromTheOriginMeetTheContract) {
  std::mt19937_64 rng(77);
  std::normal_distribution<double> N;
  for (double far : {1e3, 1e6, 1e9}) {
    const Vec3 offset = Vec3(N(rng), N(rng), N(rng)).normalized() * far;
    std::vector<Vec3> pts = randomCloud(500, rng);
    for (Vec3& p : pts) p += offset;
    RigidModel model(pts);
    const double size = modelSize(pts);
    int failures = 0;
    for (int i = 0; i < 300 && failures < 5; ++i) {
      const Mat3 r0 = makePose(Vec3::Zero(), N(rng), N(rng), N(rng), N(rng)).linear();
      Pose q0 = Pose::Identity(), q1 = Pose::Identity();
      q0.linear() = r0;
      q0.translation() = Vec3(N(rng), N(rng), N(rng));
      if (i % 3 == 0) {  // the same rotation, translated by about 1
        q1.linear() = r0;
        q1.translation() = q0.translation() + Vec3(N(rng), N(rng), N(rng));
      } else if (i % 3 == 1) {  // a turn about the model's centre, from tiny to large
        const double angle = std::pow(10.0, -8.0 + 8.5 * std::uniform_real_distribution<double>(0, 1)(rng));
        const Mat3 turn = Eigen::AngleAxisd(angle, Vec3(N(rng), N(rng), N(rng)).normalized()).toRotationMatrix();
        q1.linear() = turn * r0;
        const Vec3 world_centre = q0 * offset;
        q1.translation() = world_centre - q1.linear() * offset;
      } else {
        q1 = makePose(Vec3(N(rng), N(rng), N(rng)), N(rng), N(rng), N(rng), N(rng));
      }
      const double ref = std::sqrt(quadDispSq(pts, q0, q1));
      const double tol = 1e-12 * std::max(ref, size);
      const double brute = dispBruteForce(pts, q0, q1).disp;
      if (std::abs(brute - ref) > tol) {
        ADD_FAILURE() << "far " << far << " pair " << i << ": dispBruteForce " << brute << ", quad " << ref;
        ++failures;
      }
      for (auto m : {DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv,
                     DispMethod::Auto}) {
        const auto r = model.disp(q0, q1, m);
        const double realised = std::sqrt(quadDispSq({pts[r.vertex]}, q0, q1));
        if (std::abs(r.disp - ref) > tol || std::abs(realised - ref) > tol) {
          ADD_FAILURE() << "far " << far << " pair " << i << " (kind " << i % 3 << "): " << toString(m) << " gives "
                        << r.disp << " (vertex realises " << realised << "), quad " << ref << ", relative "
                        << std::abs(r.disp - ref) / std::max(ref, size);
          ++failures;
        }
      }
    }
  }
}

// Directions and quaternions of any finite length: their plain norms squared the components,
// so a quaternion of length 1e160 became the identity (a DISP of 2 came out 0) and a line
// direction of 1e200 or 1e-200 measured the distance to the point instead.
TEST(DispMethods, DirectionsAndQuaternionsOfAnyLengthAreNormalised) {
  const std::vector<Vec3> pts = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, 3)};
  RigidModel model(pts);
  const double eta = model.maxDistanceToLine(Vec3::Zero(), Vec3::UnitZ());
  for (double length : {1e-300, 1e-200, 1e-160, 1e155, 1e200, 1e300}) {
    EXPECT_DOUBLE_EQ(model.maxDistanceToLine(Vec3::Zero(), length * Vec3::UnitZ()), eta) << length;
    const Pose half_turn = makePose(Vec3::Zero(), 0, 0, 0, length);  // π about z
    EXPECT_NEAR((half_turn.linear() - Vec3(-1, -1, 1).asDiagonal().toDenseMatrix()).norm(), 0.0, 4e-15) << length;
    EXPECT_NEAR(model.disp(Pose::Identity(), half_turn).disp, 4.0, 1e-14) << length;  // (0, 2, 0) → (0, −2, 0)
  }
  EXPECT_THROW(makePose(Vec3::Zero(), 0, 0, 0, 0), Error);
  // Even stableNorm overflows for four components of 1e308 (the identity came out) and rounds
  // subnormal ones off the unit sphere ((1e-323, 1e-323, 0, 0) gave a matrix of determinant 5).
  const double tiny = 4.9406564584124654e-324;
  const Mat3 third_turn = makePose(Vec3::Zero(), 1, 1, 1, 1).linear();  // 120° about (1, 1, 1)
  for (double s : {1e308, 1.7e308, 1e-320, tiny}) {
    EXPECT_NEAR((makePose(Vec3::Zero(), s, s, s, s).linear() - third_turn).norm(), 0.0, 1e-15) << s;
    const Mat3 r = makePose(Vec3::Zero(), s, s, 0, 0).linear();
    EXPECT_NEAR((r * r.transpose() - Mat3::Identity()).norm(), 0.0, 1e-15) << s;
    EXPECT_DOUBLE_EQ(model.maxDistanceToLine(Vec3::Zero(), Vec3(0, 0, s)), eta) << s;
  }
}

TEST(DispMethods, BruteForceRefusesNonFinitePoints) {
  // It returned 0 (a NaN drops out of every comparison); RigidModel already refused them.
  const std::vector<Vec3> points = {Vec3(1, 0, 0), Vec3(std::nan(""), 0, 0)};
  Pose q1 = Pose::Identity();
  q1.translation() = Vec3(1, 0, 0);
  EXPECT_THROW(dispBruteForce(points, Pose::Identity(), q1), Error);
}

// Points that tie in single precision: a regular prism around the query line puts every
// vertex at distance 1, except three up to 1 + 4e-9 — differences float cannot see (2^-24 ≈
// 6e-8) but the answer must: the double-precision decision has to look at every close one.
TEST(DispMethods, NearTiesAroundTheAxisEqualBruteForce) {
  std::vector<Vec3> prism;
  for (int k = 0; k < 4000; ++k) {
    const double t = 2 * M_PI * k / 4000.0;
    prism.emplace_back(std::cos(t), std::sin(t), k % 2 ? 1.0 : -1.0);
  }
  for (int special : {0, 1234, 3999}) prism[special].head<2>() *= 1 + 1e-12 * (1 + special);
  // Tilted, so that float rounds every coordinate and every product differently.
  const Mat3 tilt = makePose(Vec3::Zero(), 0.9, 0.3, -0.2, 0.25).linear();
  for (auto& p : prism) p = tilt * p;
  const Vec3 axis = tilt * Vec3::UnitZ();
  RigidModel model(prism);
  const double ref = bruteDistanceToLine(prism, Vec3::Zero(), axis);
  EXPECT_NEAR(ref, 1 + 4e-9, 1e-12);
  std::uint32_t vertex = 0;
  EXPECT_NEAR(model.maxDistanceToLine(Vec3::Zero(), axis, &vertex), ref, 1e-14);
  EXPECT_EQ(vertex, 3999u);
  // A quarter turn about that axis: vertex 3999 moves farthest.
  const Pose q0 = Pose::Identity();
  const Vec3 quarter_turn = std::sin(M_PI / 4) * axis;
  const Pose q1 = makePose(Vec3::Zero(), std::cos(M_PI / 4), quarter_turn.x(), quarter_turn.y(), quarter_turn.z());
  const double disp_ref = dispBruteForce(prism, q0, q1).disp;
  for (auto m : {DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv})
    EXPECT_NEAR(model.disp(q0, q1, m).disp, disp_ref, 1e-12) << toString(m);
}

// Where every vertex is near the screw axis, the squared distances to it (|r|² − (r·w)²) are
// rounded by more than they differ: a needle 5 long and 3e-8 thick turning about its own
// length by π/2 came out 48 % low by `axis` and 24 % low by `walk` (an audit, 2026-12-25).
// Those queries now go to the displacement scan. Far axes (a rotation of 1e-9 with a
// translation) are checked too: there a wrong vertex costs only ε of DISP.
TEST(DispMethods, VerticesNearTheAxisOrAFarAxisEqualBruteForce) {
  const std::vector<Vec3> needle = {
      Vec3(2.7035431956173648,1.7721621407065498e-09,1.1164576367210163e-08),
      Vec3(0.69102017865892029,1.2881024091691309e-08,-1.2716448438459581e-08),
      Vec3(2.2695100171539564,1.2707097402798134e-08,-2.5327920838675496e-08),
      Vec3(-2.2804518832916525,-1.8788504721909675e-08,7.0267763253170907e-09),
      Vec3(0.88931767090536806,3.1005506798411434e-11,6.9106861671567688e-09),
      Vec3(1.6237309868575056,3.0353946297240707e-08,8.820856821937987e-09),
      Vec3(-1.4692661728246377,-1.8847670967258294e-08,-3.4295188760792358e-09),
      Vec3(1.6697790658293543,1.2535215860777465e-08,2.3412453881617994e-08),
      Vec3(2.0662233938088206,6.2727816662732103e-10,2.9504254998276386e-08),
      Vec3(-2.2585995727049983,-2.1179034091187267e-08,-2.0114204562901088e-08),
      Vec3(1.5674090747105724,5.989423875591639e-09,1.5703732390110357e-09),
      Vec3(1.7918457340142202,-2.3083409961717344e-08,3.0500471402747857e-08),
      Vec3(-1.2012238980476149,-9.3761328036857332e-09,1.4766911188471404e-09),
      Vec3(2.7898885575735486,-2.6728781312647858e-09,-7.7249922581249405e-10),
      Vec3(-0.43684320406871574,3.0304336346689119e-09,4.4121938993573268e-09),
      Vec3(2.3314955350671558,9.9865084225621974e-09,1.3154088400434169e-08),
      Vec3(-0.86297577495724576,-1.2567213370272994e-08,4.8887988850382892e-09),
      Vec3(0.77563976860458228,1.2111854668395923e-08,-1.017600436428152e-08),
      Vec3(-1.9614268508863657,2.0834697287808845e-08,-1.7409118820515348e-08),
      Vec3(-0.55434323711412703,-4.7056226266447032e-09,1.1550046178483739e-08)};
  const RigidModel model(needle);
  Pose q0 = Pose::Identity(), q1 = Pose::Identity();
  q0.linear() = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitX()).toRotationMatrix();
  q1.linear() = Eigen::AngleAxisd(3 * M_PI / 4, Vec3::UnitX()).toRotationMatrix();
  const double ref = dispBruteForce(needle, q0, q1).disp;
  for (auto m : {DispMethod::Auto, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv})
    EXPECT_NEAR(model.disp(q0, q1, m).disp, ref, 1e-12 * ref) << toString(m);
  // Boxes and prisms under a rotation of 1e-9 about a random axis plus a translation.
  std::mt19937_64 rng(77);
  std::normal_distribution<double> N;
  std::vector<Vec3> prism;
  for (int k = 0; k < 32; ++k) prism.emplace_back(std::cos(k * M_PI / 16), std::sin(k * M_PI / 16), k % 2 ? 0.5 : -0.5);
  std::vector<Vec3> box;
  for (int k = 0; k < 8; ++k) box.emplace_back(k & 1 ? 0.5 : -0.5, k & 2 ? 1.0 : -1.0, k & 4 ? 1.5 : -1.5);
  for (const auto& points : {box, prism}) {
    const RigidModel shape(points);
    for (int i = 0; i < 200; ++i) {
      const Pose a = randomPose(rng, 1.0);
      const Vec3 axis = Vec3(N(rng), N(rng), N(rng)).normalized();
      Pose step = makePose(Vec3(N(rng), N(rng), N(rng)), std::cos(0.5e-9), std::sin(0.5e-9) * axis.x(),
                           std::sin(0.5e-9) * axis.y(), std::sin(0.5e-9) * axis.z());
      const Pose b = a * step;
      const double expected = dispBruteForce(points, a, b).disp;
      for (auto m : {DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv})
        EXPECT_NEAR(shape.disp(a, b, m).disp, expected, 1e-12 * expected) << toString(m) << " " << i;
    }
  }
}

// Tree shapes at the capacity boundaries: with every point a hull vertex (points on an
// ellipsoid), counts around 8 (a leaf), 64 (a node of leaves) and 512 (two levels).
TEST(DispMethods, TreeSizesAtCapacityBoundariesEqualBruteForce) {
  std::mt19937_64 rng(10);
  std::normal_distribution<double> N;
  for (int n : {1, 2, 7, 8, 9, 63, 64, 65, 511, 512, 513, 4097}) {
    std::vector<Vec3> pts(static_cast<std::size_t>(n));
    for (auto& p : pts) p = Vec3(N(rng), N(rng), N(rng)).normalized().cwiseProduct(Vec3(3, 1, 0.5));
    RigidModel model(pts);
    for (int i = 0; i < 300; ++i) {
      const Pose q0 = randomPose(rng, 2), q1 = randomPose(rng, 2);
      const double ref = dispBruteForce(pts, q0, q1).disp;
      ASSERT_NEAR(model.disp(q0, q1, DispMethod::Ssv).disp, ref, 1e-12 * std::max(1.0, ref)) << n << " points, query " << i;
    }
  }
}

// Units: the single-precision search works on the model divided by its extent, so a model
// in any units within the supported range (coordinates ≤ 1e150, size ≥ 1e-150) gives the
// brute-force value; beyond it the model is refused with a clear error, not answered wrongly.
TEST(DispMethods, ModelsInExtremeUnitsEqualBruteForceOrAreRefused) {
  std::mt19937_64 rng(11);
  const auto unit = randomCloud(300, rng);
  for (double s : {1e-140, 1e-60, 1e-20, 1e20, 1e40, 1e100, 1e140}) {
    std::vector<Vec3> pts(unit.size());
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = unit[i] * s;
    RigidModel model(pts);
    for (int i = 0; i < 200; ++i) {
      Pose q0 = randomPose(rng, 2), q1 = randomPose(rng, 2);
      q0.translation() *= s, q1.translation() *= s;
      const double ref = dispBruteForce(pts, q0, q1).disp;
      for (auto m : {DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv, DispMethod::Auto})
        ASSERT_NEAR(model.disp(q0, q1, m).disp, ref, 1e-12 * ref) << toString(m) << " scale " << s << " query " << i;
    }
  }
  auto scaled = [&](double s) {
    std::vector<Vec3> pts(unit.size());
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = unit[i] * s;
    return pts;
  };
  EXPECT_THROW(RigidModel{scaled(1e200)}, Error);
  EXPECT_THROW(RigidModel{scaled(1e-200)}, Error);
  EXPECT_NO_THROW(RigidModel{std::vector<Vec3>(5, Vec3::Zero())});  // a single point: size 0 is fine
}

TEST(DispMethods, NonFinitePosesAndLinesAreRefused) {
  // A NaN drops out of every comparison: DISP came out 0, as if q0 and q1 were equal.
  std::mt19937_64 rng(41);
  const auto points = randomCloud(200, rng);
  const RigidModel model(points);
  const double kNaN = std::numeric_limits<double>::quiet_NaN(), kInf = std::numeric_limits<double>::infinity();
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int entry = 0; entry < 12; ++entry) {  // every number of the rotation and translation
      Pose q = randomPose(rng, 1.0);
      q.matrix()(entry % 3, entry / 3) = bad;
      for (DispMethod m : {DispMethod::Auto, DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk,
                           DispMethod::Ssv}) {
        EXPECT_THROW(model.disp(q, Pose::Identity(), m), Error);
        EXPECT_THROW(model.disp(Pose::Identity(), q, m), Error);
      }
      DispResult out[2];
      const Pose q1[2] = {Pose::Identity(), q};
      EXPECT_THROW(model.dispBatch(Pose::Identity(), q1, 2, out), Error);
      EXPECT_THROW(dispBruteForce(points, q, Pose::Identity()), Error);
    }
    EXPECT_THROW(model.maxDistanceToLine(Vec3(bad, 0, 0), Vec3::UnitZ()), Error);
    EXPECT_THROW(model.maxDistanceToLine(Vec3::Zero(), Vec3(0, bad, 1)), Error);
    try {  // a point, not a line: the message says so
      model.maxDistanceToPoint(Vec3(0, 0, bad));
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::NonFiniteValue);
      EXPECT_STREQ(e.what(), "the point is not finite");
    }
  }
  // No points: no DISP and no realising vertex (it used to answer 0 at vertex 0).
  try {
    dispBruteForce({}, Pose::Identity(), randomPose(rng, 1.0));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::EmptyModel);
  }
  try {
    Pose q = Pose::Identity();
    q.translation().x() = kNaN;
    model.disp(Pose::Identity(), q);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::NonFiniteValue);
    EXPECT_STREQ(e.what(), "q1 is not finite");
  }
}

TEST(DispMethods, TranslationsWhoseDifferenceOverflowsGiveInfinity) {
  // Finite poses 2e308 apart: every displacement overflows, and DISP is +∞ (what `cdist disp`
  // reports as an overflow). The axis forms multiplied the infinite difference by the
  // rotation's zeros, and the NaN lost every comparison: DISP came out 0.
  std::mt19937_64 rng(47);
  const auto points = randomCloud(200, rng);
  const RigidModel model(points);
  for (int trial = 0; trial < 30; ++trial) {
    // Rotations with zero entries (the identity, a quarter turn) and without.
    Pose q0 = Pose::Identity(), q1 = Pose::Identity();
    if (trial % 3 == 1) q1.linear() = Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitZ()).toRotationMatrix();
    if (trial % 3 == 2) q0 = randomPose(rng, 1.0), q1 = randomPose(rng, 1.0);
    q0.translation()[trial % 3] = 1e308, q1.translation()[trial % 3] = -1e308;
    for (DispMethod m : {DispMethod::Auto, DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk,
                         DispMethod::Ssv}) {
      EXPECT_EQ(model.disp(q0, q1, m).disp, std::numeric_limits<double>::infinity()) << toString(m) << " " << trial;
      EXPECT_EQ(model.disp(q1, q0, m).disp, std::numeric_limits<double>::infinity()) << toString(m) << " " << trial;
    }
    EXPECT_EQ(dispBruteForce(points, q0, q1).disp, std::numeric_limits<double>::infinity()) << trial;
    DispResult out[1];
    model.dispBatch(q0, &q1, 1, out, DispMethod::Ssv);
    EXPECT_EQ(out[0].disp, std::numeric_limits<double>::infinity()) << trial;
  }
}

TEST(DispMethods, SmallPureRotationsMeetTheRelativeContract) {
  // For θ → 0 the screw's 2 sin(θ/2) carries a relative error of ~1e-16/θ: Axis and Walk
  // reported Eq. 3's value and were 3e-10 off at θ = 1e-8. The relative contract (not only
  // the absolute one) must hold for every method.
  std::vector<Vec3> box;
  for (int i = 0; i < 8; ++i) box.emplace_back(i & 1 ? 3.0 : -2.0, i & 2 ? 1.5 : -4.0, i & 4 ? 2.5 : -1.0);
  std::mt19937_64 rng(43);
  const std::vector<Vec3> models[] = {box, randomCloud(300, rng)};
  std::normal_distribution<double> N;
  for (const auto& points : models) {
    const RigidModel model(points);
    for (double theta : {1e-3, 1e-5, 1e-8, 1e-10, 1e-12}) {
      for (int k = 0; k < 20; ++k) {
        const Pose q0 = randomPose(rng, 1.0);
        const Vec3 axis = Vec3(N(rng), N(rng), N(rng)).normalized(), point(N(rng), N(rng), N(rng));
        Pose turn = Pose::Identity();  // a pure rotation about a line through `point`
        turn.linear() = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
        turn.translation() = point - turn.linear() * point;
        const Pose q1 = turn * q0;
        const double brute = dispBruteForce(points, q0, q1).disp;
        for (DispMethod m : {DispMethod::Auto, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv})
          EXPECT_LE(std::abs(model.disp(q0, q1, m).disp - brute), 1e-12 * brute) << toString(m) << " θ " << theta;
      }
    }
  }
}

TEST(DispMethods, TinyMotionsAreNotLostToUnderflow) {
  // The methods compare squared displacements, which vanish below 1e-154: a translation of
  // 1e-165 gave DISP 0 (two distinct poses at distance 0), one of 1e-160 was 6e-6 off. Such
  // queries are answered by a rescaled scan. A translation's DISP is its length; a rotation
  // by θ about a fixed line (from the identity) scales its DISP by θ, so θ = 1e-170 gives
  // 1e-70 of the DISP at θ = 1e-100.
  std::mt19937_64 rng(53);
  const auto points = randomCloud(300, rng);
  const RigidModel model(points);
  const DispMethod methods[] = {DispMethod::Auto, DispMethod::Brute, DispMethod::Hull, DispMethod::Axis,
                                DispMethod::Walk, DispMethod::Ssv};
  std::normal_distribution<double> N;
  // Down to subnormal translations (below 2^-1022 the rescaling factor itself overflowed and
  // DISP came out 0).
  for (double length : {1e-140, 1e-160, 1e-165, 1e-200, 1e-300, 1e-310, 1e-320}) {
    const Vec3 direction = Vec3(N(rng), N(rng), N(rng)).normalized();
    const Pose q0 = Pose::Identity();
    Pose q1 = Pose::Identity();
    q1.translation() = length * direction;
    // The length of the translation as stored (norm() would underflow), scaled exactly.
    const int e = std::ilogb(length);
    const double expected =
        std::ldexp(q1.translation().unaryExpr([e](double x) { return std::ldexp(x, -e); }).norm(), e);
    // Subnormal results are spaced by denorm_min.
    const double tolerance = std::max(1e-14 * expected, 4 * std::numeric_limits<double>::denorm_min());
    for (DispMethod m : methods)
      EXPECT_NEAR(model.disp(q0, q1, m).disp, expected, tolerance) << toString(m) << " " << length;
    EXPECT_NEAR(dispBruteForce(points, q0, q1).disp, expected, tolerance) << length;
  }
  const Vec3 axis = Vec3(N(rng), N(rng), N(rng)).normalized();
  Pose reference = Pose::Identity();
  reference.linear() = Eigen::AngleAxisd(1e-100, axis).toRotationMatrix();
  const double per_radian = 1e100 * dispBruteForce(points, Pose::Identity(), reference).disp;
  for (double theta : {1e-150, 1e-170, 1e-250}) {
    Pose q1 = Pose::Identity();
    q1.linear() = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    for (DispMethod m : methods) {
      const double disp = model.disp(Pose::Identity(), q1, m).disp;
      EXPECT_NEAR(disp / theta, per_radian, 1e-12 * per_radian) << toString(m) << " θ " << theta;
    }
  }
}
