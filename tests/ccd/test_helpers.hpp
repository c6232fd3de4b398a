#pragma once
// Shared helpers of the CCD tests: random poses and motions, small generated meshes.
#include <cdist/ccd/body.hpp>
#include <cdist/ccd/motion.hpp>
#include <cdist/mesh.hpp>

#include <fcl/narrowphase/distance.h>

#include "closest_points.hpp"  // ccd/src: exact segment–triangle distance

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace cdist::ccd::testing {

constexpr double kPi = 3.14159265358979323846;

/// Reference distance: FCL with its own GJK solver (libccd's is wrong on boxes) and a tight
/// tolerance, on the bodies' FCL geometries.
inline double fclReferenceDistance(const Body& a, const Pose& qa, const Body& b, const Pose& qb) {
  fcl::DistanceRequest<double> request(false);
  request.gjk_solver_type = fcl::GST_INDEP;
  request.distance_tolerance = 1e-12;
  fcl::DistanceResult<double> result;
  fcl::distance(a.fclGeometry().get(), qa, b.fclGeometry().get(), qb, request, result);
  return std::max(0.0, result.min_distance);
}

/// Reference: the distance of a sphere or capsule to every triangle of a mesh (both placed),
/// with exact closest points — no BVH, no GJK.
inline double bruteMeshRound(const Body& mesh, const Pose& qm, const Body& round, const Pose& qr) {
  const Mesh& m = mesh.triangleMesh();
  const double h = round.kind() == ShapeKind::Capsule ? 0.5 * round.parameters().y() : 0.0;
  const Vec3 p = qr * Vec3(0, 0, -h), q = qr * Vec3(0, 0, h);
  double best = 1e300;
  for (const auto& t : m.triangles) {
    Vec3 u, v;
    best = std::min(best, detail::segmentTriangle(p, q, qm * m.vertices[t[0]], qm * m.vertices[t[1]],
                                                  qm * m.vertices[t[2]], u, v));
  }
  return std::max(0.0, std::sqrt(best) - round.parameters().x());
}

/// The pose translated by (x, y, z), not rotated.
inline Pose at(double x, double y, double z) { return Pose(Eigen::Translation3d(x, y, z)); }

inline Vec3 randomVec(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)) * scale;
}

inline Pose randomPose(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n;
  return makePose(randomVec(rng, scale), n(rng), n(rng), n(rng), n(rng));
}

/// A random motion of one of the three kinds, rotating by up to `max_angle` in total.
inline Motion randomMotion(std::mt19937_64& rng, double max_angle, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Pose start = randomPose(rng);
  const double angle = max_angle * u(rng);
  switch (kind % 3) {
    case 0: return Motion::screw(start, randomVec(rng), randomVec(rng), angle, u(rng));
    case 1: return Motion::linearAngular(start, randomVec(rng), randomVec(rng), randomVec(rng).normalized() * angle);
    default: return Motion::screwTo(start, randomPose(rng));
  }
}

/// An irregular closed triangle mesh: an octahedron with jittered vertices, scaled.
inline Mesh jaggedOctahedron(std::mt19937_64& rng, double size) {
  std::uniform_real_distribution<double> u(0.6, 1.4);
  Mesh m;
  const Vec3 dirs[6] = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
  for (const Vec3& d : dirs) m.vertices.push_back(d * size * u(rng));
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

/// A closed box-shaped mesh of side lengths s centred at `c`, split into 12 triangles.
inline Mesh boxMesh(const Vec3& s, const Vec3& c = Vec3::Zero()) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(c + 0.5 * Vec3((i & 1 ? 1 : -1) * s.x(), (i & 2 ? 1 : -1) * s.y(), (i & 4 ? 1 : -1) * s.z()));
  m.triangles = {{0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}, {0, 4, 5}, {0, 5, 1},
                 {2, 3, 7}, {2, 7, 6}, {0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}};
  return m;
}

/// The same mesh with its vertices in another order (a shuffle by `seed`; seed 0: as given).
/// Which of several tied vertices a support query or GJK picks follows the order, and no
/// answer may depend on it.
inline Mesh withShuffledVertices(const Mesh& mesh, std::uint64_t seed) {
  std::vector<std::uint32_t> order(mesh.vertices.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  if (seed != 0) {
    std::mt19937_64 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
  }
  Mesh out;
  std::vector<std::uint32_t> where(order.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) out.vertices.push_back(mesh.vertices[order[k]]), where[order[k]] = k;
  for (const auto& t : mesh.triangles) out.triangles.push_back({where[t[0]], where[t[1]], where[t[2]]});
  return out;
}

/// Points of the body's surface (meshes: vertices; primitives: a dense sample), body frame.
inline std::vector<Vec3> surfaceSample(const Body& body, std::mt19937_64& rng, int count = 400) {
  std::vector<Vec3> pts;
  const Vec3 p = body.parameters();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < count; ++i) {
    Vec3 d = randomVec(rng).normalized();
    switch (body.kind()) {
      case ShapeKind::Mesh: return body.triangleMesh().vertices;
      case ShapeKind::Box: {
        Vec3 x(u(rng), u(rng), u(rng));
        x[i % 3] = i % 2 ? 1 : -1;
        pts.push_back(x.cwiseProduct(0.5 * p));
        break;
      }
      case ShapeKind::Sphere: pts.push_back(d * p.x()); break;
      case ShapeKind::Capsule: pts.push_back(d * p.x() + Vec3(0, 0, 0.5 * p.y() * (d.z() > 0 ? 1 : -1))); break;
      case ShapeKind::Cylinder: {
        const double a = kPi * u(rng);
        pts.emplace_back(p.x() * std::cos(a), p.x() * std::sin(a), 0.5 * p.y() * (i % 2 ? 1 : -1));
        break;
      }
    }
  }
  return pts;
}

/// A height field over [−size/2, size/2]² of n × n cells (two triangles each), bumps of
/// amplitude `amp`: ground that no convex piece of it fits closely.
inline Mesh bumpyGround(int n, double size, double amp) {
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = size * (double(i) / n - 0.5), y = size * (double(j) / n - 0.5);
      m.vertices.emplace_back(x, y, amp * std::sin(3.1 * x) * std::cos(2.3 * y));
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (n + 1) + j), b = a + 1, c = a + static_cast<std::uint32_t>(n) + 1,
                 d = c + 1;
      m.triangles.push_back({a, c, b});
      m.triangles.push_back({b, c, d});
    }
  return m;
}

/// `start` moved along z (x, y kept) to where `body` is `gap` above `ground` (placed at the
/// identity): a bisection on the reference distance between z = 0, where the body must cut
/// the ground (a height field about z = 0 whose bumps are lower than the body), and z = 2.
/// (From further down, a body could end up below a ground that is only a surface.)
inline Pose placedAbove(const Body& body, const Body& ground, Pose start, double gap) {
  double lo = 0.0, hi = 2.0;
  for (int k = 0; k < 70; ++k) {
    start.translation().z() = 0.5 * (lo + hi);
    const double d = fclReferenceDistance(body, start, ground, Pose::Identity());
    (d > gap ? hi : lo) = start.translation().z();
  }
  start.translation().z() = hi;
  return start;
}

}  // namespace cdist::ccd::testing
