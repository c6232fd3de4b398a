// Point sets of URDF collision elements: box corners, circumscribing polytopes of cylinders
// and spheres, and mesh vertices read with cdist::loadMesh.
#include "link_geometry.hpp"

#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include <array>
#include <cmath>
#include <map>

namespace cdist::robot::detail {

ElementPoints boxPoints(const Vec3& size) {
  ElementPoints out;
  const Vec3 h = 0.5 * size.cwiseAbs();
  for (int i = 0; i < 8; ++i)
    out.points.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  out.triangles = 12;
  return out;
}

ElementPoints cylinderPoints(double radius, double length) {
  // The polygon's edges are tangent to the circle: its corners lie at r / cos(π/N).
  ElementPoints out;
  const double pi = std::acos(-1.0);
  const double rc = std::abs(radius) / std::cos(pi / kCylinderSides);
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < kCylinderSides; ++i) {
      const double a = 2 * pi * i / kCylinderSides;
      out.points.emplace_back(rc * std::cos(a), rc * std::sin(a), (side ? 0.5 : -0.5) * std::abs(length));
    }
  out.triangles = 4 * kCylinderSides - 4;
  return out;
}

namespace {

// A unit geodesic sphere: the icosahedron with each triangle split in four, twice
// (162 vertices, 320 faces), and the distance of its nearest face plane to the centre.
struct Geodesic {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
  double inradius = 1.0;
};

const Geodesic& unitGeodesic() {
  static const Geodesic g = [] {
    Geodesic s;
    const double p = (1 + std::sqrt(5.0)) / 2;
    const double raw[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                               {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
    for (auto& v : raw) s.vertices.push_back(Vec3(v[0], v[1], v[2]).normalized());
    s.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int level = 0; level < 2; ++level) {
      std::map<std::pair<int, int>, int> midpoint;
      auto mid = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        auto it = midpoint.find(key);
        if (it != midpoint.end()) return it->second;
        s.vertices.push_back((s.vertices[a] + s.vertices[b]).normalized());
        return midpoint[key] = int(s.vertices.size() - 1);
      };
      std::vector<std::array<int, 3>> finer;
      for (const auto& f : s.faces) {
        const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
        finer.push_back({f[0], ab, ca});
        finer.push_back({f[1], bc, ab});
        finer.push_back({f[2], ca, bc});
        finer.push_back({ab, bc, ca});
      }
      s.faces = std::move(finer);
    }
    for (const auto& f : s.faces) {
      const Vec3 n = (s.vertices[f[1]] - s.vertices[f[0]]).cross(s.vertices[f[2]] - s.vertices[f[0]]).normalized();
      s.inradius = std::min(s.inradius, std::abs(n.dot(s.vertices[f[0]])));
    }
    return s;
  }();
  return g;
}

}  // namespace

ElementPoints spherePoints(double radius) {
  // Scaling the inscribed geodesic by r / inradius puts every face outside the sphere.
  const Geodesic& g = unitGeodesic();
  ElementPoints out;
  const double scale = std::abs(radius) / g.inradius;
  for (const auto& v : g.vertices) out.points.push_back(scale * v);
  out.triangles = g.faces.size();
  return out;
}

double sphereModelExcess() { return 1.0 / unitGeodesic().inradius; }

ElementPoints loadMeshPoints(const std::string& path, const Vec3& scale) {
  // cdist's own reader (PLY and OFF in double precision, strict about truncation; other
  // formats through assimp), without the scene root's transform, as ROS reads URDF meshes.
  MeshLoadOptions options;
  options.root_transform = false;
  const Mesh mesh = loadMesh(path, options);
  ElementPoints out;
  out.points.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) out.points.push_back(p.cwiseProduct(scale));
  out.triangles = mesh.triangles.size();
  out.faces = mesh.triangles;
  return out;
}

}  // namespace cdist::robot::detail
