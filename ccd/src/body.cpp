// Bodies: FCL geometry + DISP model (body.hpp).
#include <cdist/ccd/body.hpp>
#include <cdist/error.hpp>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "body_impl.hpp"
#include "convex_surface.hpp"

namespace cdist::ccd {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kCylinderSides = 64;
// Boxes and cylinders thinner than this (smallest size over largest) take the general hull
// path, as flat ones do.
constexpr double kThin = 1e-6;

// Whether a shape of these smallest and largest sizes is solid enough for its known hull.
bool solidEnough(double smallest, double largest) { return smallest > 0 && smallest >= kThin * largest; }

void requirePositive(double value, const char* what) {
  if (!std::isfinite(value)) throw Error(ErrorCode::NonFiniteValue, std::string(what) + " is not finite");
  if (!(value > 0)) throw Error(ErrorCode::InvalidArgument, std::string(what) + " must be positive");
}

// Sizes of primitives may be zero: a sphere of radius 0 is a point, a box with a zero side
// is a rectangle, a segment or a point, a cylinder of length 0 a disc (FCL's GJK and the
// convex paths take them as they are; tests/ccd/convex_test.cpp checks them against the
// ground truth). Above 1e150 squared distances overflow, as for mesh coordinates (RigidModel
// refuses those; a sphere's radius never reaches it, and two spheres of radius 1e300 2e300
// apart were in contact).
void requireNonNegative(double value, const char* what) {
  if (!std::isfinite(value)) throw Error(ErrorCode::NonFiniteValue, std::string(what) + " is not finite");
  if (!(value >= 0)) throw Error(ErrorCode::InvalidArgument, std::string(what) + " must not be negative");
  if (value > 1e150)
    throw Error(ErrorCode::InvalidArgument, std::string(what) + " is beyond 1e150 (squared distances would overflow)");
}

std::shared_ptr<BvhModel> buildBvh(const std::vector<Vec3>& vertices,
                                   const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  auto bvh = std::make_shared<BvhModel>();
  std::vector<fcl::Vector3d> points(vertices.begin(), vertices.end());
  std::vector<fcl::Triangle> tris;
  tris.reserve(triangles.size());
  for (const auto& t : triangles) tris.emplace_back(t[0], t[1], t[2]);
  constexpr auto kMaxCount = static_cast<std::size_t>(std::numeric_limits<int>::max());
  if (tris.size() > kMaxCount || points.size() > kMaxCount)
    throw Error(ErrorCode::InvalidArgument,
                "body mesh: more than 2^31 - 1 triangles or vertices (FCL counts them in int)");
  // FCL reports a failure (out of memory for the tree, most often) by its return codes only,
  // and a half-built tree answered queries: a mesh of 1e7 triangles under a memory limit
  // crashed `cdist ccd`, or came out free.
  auto check = [](int code, const char* step) {
    if (code == fcl::BVH_OK) return;
    if (code == fcl::BVH_ERR_MODEL_OUT_OF_MEMORY) throw std::bad_alloc();
    throw Error(ErrorCode::InvalidModel, std::string("body mesh: FCL could not build its bounding-volume tree (") + step +
                                             " returned " + std::to_string(code) + ")");
  };
  check(bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(points.size())), "beginModel");
  check(bvh->addSubModel(points, tris), "addSubModel");
  check(bvh->endModel(), "endModel");
  bvh->computeLocalAABB();
  return bvh;
}

using Facets = std::vector<std::array<std::uint32_t, 3>>;

RigidModelOptions modelOptions(std::size_t points) {
  RigidModelOptions options;
  options.select_auto_by_timing = points > 256;
  return options;
}

// The DISP model of a point set P: its convex hull computed (Qhull).
RigidModel pointModel(std::vector<Vec3> points) {
  const RigidModelOptions options = modelOptions(points.size());
  return RigidModel(std::move(points), options);
}

// The DISP model of a solid whose boundary is known: the hull checked instead of computed,
// which for a box or a prism is most of the build (docs/ccd_benchmarks.md, "Building bodies").
RigidModel polytopeModel(std::vector<Vec3> corners, const Facets& facets) {
  const RigidModelOptions options = modelOptions(corners.size());
  return RigidModel::fromConvexPolytope(std::move(corners), facets, options);
}

// The 12 triangles of a box whose corner i has its x, y, z at the upper side by bits 0, 1, 2.
Facets boxFacets() {
  const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  Facets facets;
  for (const auto& f : faces) facets.push_back({f[0], f[1], f[2]}), facets.push_back({f[0], f[2], f[3]});
  return facets;
}

// The 4n − 4 triangles of a prism over a convex n-gon (counter-clockwise about +z), bottom
// corner i at 2i and top corner i at 2i + 1: two per side, the caps as fans from corner 0.
Facets prismFacets(std::uint32_t n) {
  auto bottom = [n](std::uint32_t i) { return 2 * (i % n); };
  auto top = [n](std::uint32_t i) { return 2 * (i % n) + 1; };
  Facets facets;
  for (std::uint32_t i = 0; i < n; ++i)
    facets.push_back({bottom(i), bottom(i + 1), top(i + 1)}), facets.push_back({bottom(i), top(i + 1), top(i)});
  for (std::uint32_t i = 1; i + 1 < n; ++i)
    facets.push_back({bottom(0), bottom(i + 1), bottom(i)}), facets.push_back({top(0), top(i), top(i + 1)});
  return facets;
}

// Fills the DISP model and the bounding ball from the model of the point set P and the
// inflation.
void finish(Body::Impl& impl, RigidModel model) {
  const std::vector<Vec3>& points = model.vertices();
  Vec3 lo = points[0], hi = lo;
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  impl.model.emplace(std::move(model));
  impl.hull_points = detail::SupportPoints(impl.model->hull());
  impl.bounding_center = 0.5 * (lo + hi);
  const double core_radius = impl.model->maxDistanceToPoint(impl.bounding_center);
  impl.bounding_radius = core_radius + impl.inflation;
  impl.cover = detail::ConvexCover(impl.hull_points, impl.bounding_center, core_radius * (1 + 1e-12));
}

}  // namespace

const char* toString(ShapeKind kind) noexcept {
  switch (kind) {
    case ShapeKind::Mesh: return "mesh";
    case ShapeKind::Box: return "box";
    case ShapeKind::Sphere: return "sphere";
    case ShapeKind::Capsule: return "capsule";
    case ShapeKind::Cylinder: return "cylinder";
  }
  return "unknown";
}

Body Body::mesh(const Mesh& mesh, double scale) {
  requirePositive(scale, "mesh scale");
  validateMesh(mesh, "body mesh");
  auto impl = std::make_shared<Impl>();
  impl->kind = ShapeKind::Mesh;
  impl->parameters = Vec3(scale, 0, 0);
  impl->mesh = mesh;
  // A point set (vertices, no faces: a scan, a PLY of points): each point becomes a triangle of
  // three equal corners, which FCL's tree holds and every distance of this layer measures
  // exactly (closest_points.hpp, triangle_box.hpp and GJK take it as the point it is).
  if (impl->mesh.triangles.empty())
    for (std::uint32_t i = 0; i < impl->mesh.vertices.size(); ++i) impl->mesh.triangles.push_back({i, i, i});
  if (scale != 1.0)
    for (auto& v : impl->mesh.vertices) v *= scale;
  // The DISP model first: it rejects coordinates out of range (e.g. after scaling) with a
  // clear error before FCL's BVH builder, which only prints warnings about them.
  finish(*impl, pointModel(impl->mesh.vertices));
  impl->triangles = buildBvh(impl->mesh.vertices, impl->mesh.triangles);
  impl->geometry = impl->triangles;
  std::vector<bool> used(impl->mesh.vertices.size(), false);
  for (const auto& t : impl->mesh.triangles)
    for (int k = 0; k < 3; ++k) used[t[k]] = true;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (!used[i]) impl->loose_vertices.push_back(impl->mesh.vertices[i]);
  impl->convex_surface = detail::coversHullBoundary(impl->mesh, impl->model->hull(), &impl->surface_deviation);
  // Parts of at least 16 triangles: smaller ones would be culled by their balls anyway.
  if (const int parts = detail::coverPartsFor(impl->mesh.triangles.size()); !impl->convex_surface && parts > 1)
    impl->cover = detail::ConvexCover(impl->mesh, parts, 16);
  return Body(std::move(impl));
}

Body Body::box(const Vec3& sides) {
  requireNonNegative(sides.x(), "box side x");
  requireNonNegative(sides.y(), "box side y");
  requireNonNegative(sides.z(), "box side z");
  auto impl = std::make_shared<Impl>();
  impl->kind = ShapeKind::Box;
  impl->convex = true;
  impl->parameters = sides;
  impl->half_extents = 0.5 * sides;
  auto shape = std::make_shared<fcl::Box<double>>(sides.x(), sides.y(), sides.z());
  shape->computeLocalAABB();
  impl->geometry = shape;
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back((i & 1 ? 1 : -1) * impl->half_extents.x(), (i & 2 ? 1 : -1) * impl->half_extents.y(),
                         (i & 4 ? 1 : -1) * impl->half_extents.z());
  // A box with a zero side is flat (or a segment, or a point), and a very thin one nearly
  // so: their hulls are computed (Qhull's path stretches thin models for accuracy).
  finish(*impl, solidEnough(sides.minCoeff(), sides.maxCoeff()) ? polytopeModel(std::move(corners), boxFacets()) : pointModel(std::move(corners)));
  return Body(std::move(impl));
}

Body Body::sphere(double radius) {
  requireNonNegative(radius, "sphere radius");
  auto impl = std::make_shared<Impl>();
  impl->kind = ShapeKind::Sphere;
  impl->convex = true;
  impl->parameters = Vec3(radius, 0, 0);
  impl->radius = radius;
  impl->inflation = radius;
  auto shape = std::make_shared<fcl::Sphere<double>>(radius);
  shape->computeLocalAABB();
  impl->geometry = shape;
  finish(*impl, pointModel({Vec3::Zero()}));
  return Body(std::move(impl));
}

Body Body::capsule(double radius, double length) {
  requireNonNegative(radius, "capsule radius");
  requireNonNegative(length, "capsule length");
  auto impl = std::make_shared<Impl>();
  impl->kind = ShapeKind::Capsule;
  impl->convex = true;
  impl->parameters = Vec3(radius, length, 0);
  impl->radius = radius;
  impl->half_length = 0.5 * length;
  impl->inflation = radius;
  auto shape = std::make_shared<fcl::Capsule<double>>(radius, length);
  shape->computeLocalAABB();
  impl->geometry = shape;
  finish(*impl, pointModel({Vec3(0, 0, -impl->half_length), Vec3(0, 0, impl->half_length)}));
  return Body(std::move(impl));
}

Body Body::cylinder(double radius, double length) {
  requireNonNegative(radius, "cylinder radius");
  requireNonNegative(length, "cylinder length");
  auto impl = std::make_shared<Impl>();
  impl->kind = ShapeKind::Cylinder;
  impl->parameters = Vec3(radius, length, 0);
  impl->radius = radius;
  impl->half_length = 0.5 * length;
  auto shape = std::make_shared<fcl::Cylinder<double>>(radius, length);
  shape->computeLocalAABB();
  impl->geometry = shape;
  // The prism circumscribed about the cylinder: it contains the cylinder, so its DISP and
  // distances to lines are upper bounds of the cylinder's.
  const double corner = radius / std::cos(kPi / kCylinderSides);
  std::vector<Vec3> points;
  for (int i = 0; i < kCylinderSides; ++i) {
    const double a = 2.0 * kPi * (i + 0.5) / kCylinderSides;
    for (double z : {-impl->half_length, impl->half_length})
      points.emplace_back(corner * std::cos(a), corner * std::sin(a), z);
  }
  // A disc or a segment (length or radius 0), or nearly one: its hull is computed.
  finish(*impl, solidEnough(std::min(radius, length), std::max(radius, length)) ? polytopeModel(std::move(points), prismFacets(std::uint32_t(kCylinderSides)))
                      : pointModel(std::move(points)));
  return Body(std::move(impl));
}

ShapeKind Body::kind() const { return impl_->kind; }
const Vec3& Body::parameters() const { return impl_->parameters; }
const Mesh& Body::triangleMesh() const { return impl_->mesh; }
bool Body::isClosedConvexMesh() const { return impl_->kind == ShapeKind::Mesh && impl_->convex_surface; }
const RigidModel& Body::dispModel() const { return *impl_->model; }
double Body::inflation() const { return impl_->inflation; }
double Body::maxDistanceToLine(const Vec3& point, const Vec3& direction) const {
  return impl_->model->maxDistanceToLine(point, direction) + impl_->inflation;
}
const Vec3& Body::boundingCenter() const { return impl_->bounding_center; }
double Body::boundingRadius() const { return impl_->bounding_radius; }
const std::shared_ptr<fcl::CollisionGeometry<double>>& Body::fclGeometry() const { return impl_->geometry; }

}  // namespace cdist::ccd
