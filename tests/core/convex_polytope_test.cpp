// RigidModel::fromConvexPolytope: a polytope given with its boundary gives the same DISP as
// brute force by every method (and the same model as the point-set constructor), and every
// check of the boundary rejects what it is there to reject.
#include <cdist/disp.hpp>
#include <cdist/error.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

using namespace cdist;

namespace {

using Facets = std::vector<std::array<std::uint32_t, 3>>;

struct Polytope {
  std::vector<Vec3> vertices;
  Facets facets;
};

// Corner i has x = ±hx by bit 0, y by bit 1, z by bit 2; two triangles per face, outward.
Polytope box(const Vec3& half, const Vec3& centre = Vec3::Zero()) {
  Polytope p;
  for (int i = 0; i < 8; ++i)
    p.vertices.push_back(centre + Vec3(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(), i & 4 ? half.z() : -half.z()));
  // Each face as a quad, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    p.facets.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    p.facets.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return p;
}

// An upright prism over a regular n-gon: bottom corner i is 2i, top corner 2i + 1; the caps
// are fans from corner 0.
Polytope prism(int n, double radius, double half_height) {
  Polytope p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + 0.5) / n;
    for (double z : {-half_height, half_height}) p.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
  auto b = [&](int i) { return std::uint32_t(2 * (i % n)); };
  auto t = [&](int i) { return std::uint32_t(2 * (i % n) + 1); };
  for (int i = 0; i < n; ++i) {
    p.facets.push_back({b(i), b(i + 1), t(i + 1)});
    p.facets.push_back({b(i), t(i + 1), t(i)});
  }
  for (int i = 1; i + 1 < n; ++i) {
    p.facets.push_back({b(0), b(i + 1), b(i)});
    p.facets.push_back({t(0), t(i), t(i + 1)});
  }
  return p;
}

// The hull Qhull computes for random points, given back as a polytope.
Polytope hullOf(const std::vector<Vec3>& points) {
  const ConvexHull hull = computeConvexHull(points);
  return {hull.vertices, hull.facets};
}

Pose randomPose(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> N;
  return makePose(Vec3(N(rng), N(rng), N(rng)) * scale, N(rng), N(rng), N(rng), N(rng));
}

// Random pairs, then edge motions: identical, pure translation, tiny angles, near π and π.
std::vector<std::pair<Pose, Pose>> posePairs(std::mt19937_64& rng, double scale, int random_pairs) {
  std::vector<std::pair<Pose, Pose>> pairs;
  for (int i = 0; i < random_pairs; ++i) pairs.push_back({randomPose(rng, scale), randomPose(rng, scale)});
  const Pose base = randomPose(rng, scale);
  pairs.push_back({base, base});
  Pose shifted = base;
  shifted.translation() += Vec3(0.3, -0.2, 0.7) * scale;
  pairs.push_back({base, shifted});
  for (double angle : {1e-12, 1e-8, 1e-3, M_PI - 1e-9, M_PI})
    for (const Vec3& axis : {Vec3(Vec3::UnitZ()), Vec3(Vec3::UnitX()), Vec3(Vec3::Random().normalized())}) {
      Pose q1 = base;
      q1.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * base.linear();
      pairs.push_back({base, q1});
    }
  return pairs;
}

constexpr DispMethod kMethods[] = {DispMethod::Brute, DispMethod::Hull, DispMethod::Axis,
                                   DispMethod::Walk,  DispMethod::Ssv,  DispMethod::Auto};

void expectEveryMethodIsBruteForce(const Polytope& p, const std::string& name, std::mt19937_64& rng) {
  const RigidModel model = RigidModel::fromConvexPolytope(p.vertices, p.facets);
  const RigidModel from_points(p.vertices);
  EXPECT_EQ(model.hull().vertices, p.vertices) << name;
  EXPECT_EQ(model.hull().facets, p.facets) << name;
  EXPECT_EQ(model.hull().dimension, 3) << name;
  EXPECT_GE(model.hull().vertices.size(), from_points.hull().vertices.size()) << name << ": Qhull finds other corners";
  Vec3 lo = p.vertices[0], hi = lo;
  for (const Vec3& v : p.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double size = (hi - lo).maxCoeff(), offset = (0.5 * (lo + hi)).norm();
  const auto pairs = posePairs(rng, std::max(size, 1.0), 2000);
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const auto& [q0, q1] = pairs[c];
    const double ref = dispBruteForce(p.vertices, q0, q1).disp;
    const double tol = 1e-12 * std::max({1.0, ref, size}) + 1e-15 * offset * 8;
    for (auto m : kMethods) {
      const DispResult r = model.disp(q0, q1, m);
      ASSERT_NEAR(r.disp, ref, tol) << name << " " << toString(m) << " pair " << c;
      ASSERT_NEAR(dispBruteForce({p.vertices[r.vertex]}, q0, q1).disp, ref, tol) << name << " " << toString(m);
    }
    ASSERT_NEAR(from_points.disp(q0, q1).disp, ref, tol) << name << " pair " << c;
  }
  // η, the building block of the CCD layer.
  for (int i = 0; i < 200; ++i) {
    const Vec3 a = Vec3::Random() * 3 * std::max(size, 1.0), w = Vec3::Random();
    double ref = 0;
    for (const Vec3& v : p.vertices) {
      const Vec3 r = v - a;
      ref = std::max(ref, (r - w.normalized() * w.normalized().dot(r)).norm());
    }
    ASSERT_NEAR(model.maxDistanceToLine(a, w), ref, 1e-12 * std::max(ref, size)) << name << " line " << i;
  }
}

}  // namespace

TEST(ConvexPolytope, EveryMethodEqualsBruteForce) {
  std::mt19937_64 rng(17);
  expectEveryMethodIsBruteForce(box(Vec3(0.5, 1, 1.5)), "box", rng);
  expectEveryMethodIsBruteForce(box(Vec3(1, 1, 1e-8)), "thin box", rng);
  expectEveryMethodIsBruteForce(box(Vec3(0.1, 0.2, 0.3), Vec3(1e6, -2e6, 3e6)), "box far from the origin", rng);
  expectEveryMethodIsBruteForce(prism(3, 1, 0.5), "triangular prism", rng);
  expectEveryMethodIsBruteForce(prism(64, 0.3, 2), "64-gon prism", rng);
  expectEveryMethodIsBruteForce(prism(1000, 1, 1e-3), "1000-gon disc", rng);
  std::normal_distribution<double> N;
  std::vector<Vec3> sphere(500), cloud(3000);
  for (auto& v : sphere) v = Vec3(N(rng), N(rng), N(rng)).normalized();
  for (auto& v : cloud) v = Vec3(N(rng), 0.5 * N(rng), 2 * N(rng));
  expectEveryMethodIsBruteForce(hullOf(sphere), "hull of points on a sphere", rng);
  expectEveryMethodIsBruteForce(hullOf(cloud), "hull of a cloud", rng);
  // Valid ones an audit found refused by a first version (2026-12-25): thin polytopes whose
  // faces meet at small angles, thin plates turned, models far from the origin, and Qhull's
  // hulls with slivers and vertices inside faces, given back. And a vertex inside a face.
  {
    Polytope pyramid{{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(0, 0, 1e-6)},
                     {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};
    expectEveryMethodIsBruteForce(pyramid, "pyramid 1e-6 high", rng);
    Polytope lens{{Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 4e-7), Vec3(0, 0, -4e-7)},
                  {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}};
    expectEveryMethodIsBruteForce(lens, "octahedron 8e-7 thick", rng);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.61, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
    for (const auto& [sides, offset] : {std::pair{Vec3(1, 1, 1e-6), Vec3::Zero().eval()}, {Vec3(1, 1, 1), Vec3(1e6, -7e5, 3e5)},
                                        {Vec3(1, 1, 1e-6), Vec3(1e3, -7e2, 3e2)}}) {
      Polytope turned = box(0.5 * sides);
      for (Vec3& v : turned.vertices) v = turn * v + offset;
      expectEveryMethodIsBruteForce(turned, "turned box", rng);
    }
    Polytope centre = box(Vec3(1, 1, 1));  // the centre of the top face as a ninth vertex
    centre.vertices.push_back(Vec3(0, 0, 1));
    centre.facets.erase(centre.facets.begin() + 2, centre.facets.begin() + 4);  // the quad 4 5 7 6 (z = +1)
    for (auto [a, b] : {std::pair{4, 5}, {5, 7}, {7, 6}, {6, 4}}) centre.facets.push_back({8, std::uint32_t(a), std::uint32_t(b)});
    expectEveryMethodIsBruteForce(centre, "a vertex inside a face", rng);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    std::vector<Vec3> faces = box(Vec3(0.5, 0.5, 0.5)).vertices;  // and 60 points on its faces
    for (int i = 0; i < 60; ++i) {
      Vec3 p(u(rng), u(rng), u(rng));
      p[i % 3] = i % 2 ? 0.5 : -0.5;
      faces.push_back(p);
    }
    std::vector<Vec3> plate(400);
    for (auto& v : plate) v = Vec3(N(rng), N(rng), 1e-4 * N(rng));
    for (double far : {0.0, 1e4, 1e6}) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(1.0, Vec3(1, 2, 3).normalized()).toRotationMatrix();
      for (const auto* points : {&faces, &plate}) {
        std::vector<Vec3> placed;
        for (const Vec3& v : *points) placed.push_back(r * v + Vec3(far, 0.3 * far, -0.2 * far));
        expectEveryMethodIsBruteForce(hullOf(placed), "Qhull's hull given back, " + std::to_string(far) + " away", rng);
      }
    }
  }
  // Given Qhull's own facets back, the adjacency is Qhull's (the walk climbs along it).
  for (const auto* points : {&sphere, &cloud}) {
    const ConvexHull qhull = computeConvexHull(*points);
    const ConvexHull given = RigidModel::fromConvexPolytope(qhull.vertices, qhull.facets).hull();
    ASSERT_EQ(given.neighbor_offsets, qhull.neighbor_offsets);
    for (std::size_t v = 0; v + 1 < qhull.neighbor_offsets.size(); ++v) {
      std::vector<std::uint32_t> a(given.neighbors.begin() + given.neighbor_offsets[v], given.neighbors.begin() + given.neighbor_offsets[v + 1]);
      std::vector<std::uint32_t> b(qhull.neighbors.begin() + qhull.neighbor_offsets[v], qhull.neighbors.begin() + qhull.neighbor_offsets[v + 1]);
      std::sort(a.begin(), a.end()), std::sort(b.begin(), b.end());
      ASSERT_EQ(a, b) << "neighbours of vertex " << v;
    }
    for (std::size_t f = 0; f < qhull.facets.size(); ++f)
      ASSERT_NEAR((given.facet_normals[f] - qhull.facet_normals[f]).norm(), 0, 1e-9) << "normal of facet " << f;
  }
}

namespace {

void expectRejected(const Polytope& p, const std::string& expected, ErrorCode code = ErrorCode::InvalidArgument) {
  try {
    RigidModel::fromConvexPolytope(p.vertices, p.facets);
    ADD_FAILURE() << "accepted; expected an error containing '" << expected << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(ConvexPolytope, EachCheckRejectsWhatItIsFor) {
  const Polytope cube = box(Vec3(1, 1, 1));
  expectRejected({{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {{0, 1, 2}, {0, 2, 1}}}, "at least 4 vertices, has 3");
  {
    Polytope p = cube;
    p.vertices[6] = p.vertices[3];
    expectRejected(p, "vertices 3 and 6 coincide");
  }
  {
    Polytope p = cube;
    p.facets[4][2] = 8;
    expectRejected(p, "refers to vertex 8 of 8");
  }
  {
    Polytope p = cube;
    p.vertices[0].x() = std::nan("");
    expectRejected(p, "NaN or infinite", ErrorCode::NonFiniteValue);
  }
  {
    Polytope p = cube;
    p.facets[3] = {p.facets[3][0], p.facets[3][1], p.facets[3][1]};
    expectRejected(p, "facet 3 has no area");
  }
  {
    Polytope p = cube;  // a hole
    p.facets.pop_back();
    expectRejected(p, "has no facet with the edge");
  }
  {
    Polytope p = cube;  // one facet turned over
    std::swap(p.facets[5][1], p.facets[5][2]);
    expectRejected(p, "in two facets in the same direction");
  }
  {
    Polytope p = cube;  // every facet turned over: facing in
    for (auto& f : p.facets) std::swap(f[1], f[2]);
    expectRejected(p, "outside the plane of facet");
  }
  {
    Polytope p = cube;  // a corner pushed in: not convex
    p.vertices[7] *= 0.5;
    expectRejected(p, "outside the plane of facet");
  }
  {
    Polytope p = cube;  // two cubes side by side: two surfaces
    const Polytope other = box(Vec3(1, 1, 1), Vec3(5, 0, 0));
    p.vertices.insert(p.vertices.end(), other.vertices.begin(), other.vertices.end());
    for (auto f : other.facets) p.facets.push_back({f[0] + 8, f[1] + 8, f[2] + 8});
    expectRejected(p, "V - E + F = 4, not 2");
  }
  {
    Polytope p = cube;  // a point inside, in no facet
    p.vertices.push_back(Vec3(0.1, 0.2, 0.3));
    expectRejected(p, "vertex 8 is in no facet");
  }
  {
    // A flat "pillow": two triangles back to back enclose nothing (its corners are not
    // corners of a solid either).
    Polytope p{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}, {{0, 1, 3}, {0, 3, 2}, {0, 3, 1}, {0, 2, 3}}};
    EXPECT_THROW(RigidModel::fromConvexPolytope(p.vertices, p.facets), Error);
  }
  {
    // Too large to check in reasonable time (a prism of 10,000 sides: 20,000 vertices and
    // 39,996 facets): refused at once, not checked for minutes.
    const Polytope big = prism(10000, 1, 1);
    expectRejected(big, "20000 vertices and 39996 facets are too many to check");
  }
  // The unchanged cube is accepted.
  EXPECT_NO_THROW(RigidModel::fromConvexPolytope(cube.vertices, cube.facets));
}

// The checks do not depend on the model's scale (its cross products would underflow at
// 1e-140 and overflow at 1e140 in the model's own units).
TEST(ConvexPolytope, TinyAndHugePolytopesAreAccepted) {
  std::mt19937_64 rng(19);
  for (double scale : {1e-140, 1e-20, 1e20, 1e140}) {
    const Polytope p = box(Vec3(1, 2, 3) * scale, Vec3(5, -4, 3) * scale);
    const RigidModel model = RigidModel::fromConvexPolytope(p.vertices, p.facets);
    for (int i = 0; i < 100; ++i) {
      const Pose q0 = randomPose(rng, scale), q1 = randomPose(rng, scale);
      const double ref = dispBruteForce(p.vertices, q0, q1).disp;
      for (auto m : kMethods) ASSERT_NEAR(model.disp(q0, q1, m).disp, ref, 1e-12 * ref) << toString(m) << " scale " << scale;
    }
  }
}
