#pragma once
// Internal data of a Body (ccd/include/cdist/ccd/body.hpp).
#include <cdist/ccd/body.hpp>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>
#include <optional>

#include "convex_cover.hpp"
#include "hull_gap.hpp"

namespace cdist::ccd {

using BvhModel = fcl::BVHModel<fcl::OBBRSS<double>>;

struct Body::Impl {
  ShapeKind kind = ShapeKind::Mesh;
  Vec3 parameters = Vec3::Zero();
  Mesh mesh;                          // scaled mesh (Mesh bodies only)
  std::optional<RigidModel> model;    // DISP model of P
  detail::SupportPoints hull_points;  // hull vertices of P, for the hull lower bound
  // Convex parts covering P, for the cover lower bound: several for a non-convex mesh (the
  // cover's tree), otherwise one part, the hull (convex_cover.hpp).
  detail::ConvexCover cover;
  bool convex = false;                // the body IS conv(P) ⊕ ball(r) (box, sphere, capsule)
  // A mesh whose triangles cover the whole boundary of conv(P) (a closed convex mesh, e.g. a
  // convex hull): once the hulls of the two bodies are apart, the mesh's (surface) distance
  // to any body outside conv(P) equals conv(P)'s. See detail::coversHullBoundary.
  bool convex_surface = false;
  // For a convex_surface: how far inside its hull's boundary the mesh can be (detail::
  // coversHullBoundary): the mesh's distance to a body outside is at most the hull's + this.
  double surface_deviation = 0.0;
  double inflation = 0.0;             // r: body ⊂ P ⊕ ball(r)
  Vec3 bounding_center = Vec3::Zero();
  double bounding_radius = 0.0;
  std::shared_ptr<fcl::CollisionGeometry<double>> geometry;  // what FCL measures
  // The mesh's triangles as a BVH (Mesh bodies only; null for primitives).
  std::shared_ptr<BvhModel> triangles;
  // Mesh vertices that no triangle uses (scaled; usually none). A vertex of a triangle inside
  // a solid box already makes that triangle's distance to the box 0, so these are the only
  // vertices the mesh-inside-a-box test has to look at.
  std::vector<Vec3> loose_vertices;
  Vec3 half_extents = Vec3::Zero();   // box
  double radius = 0.0;                // sphere, capsule, cylinder
  double half_length = 0.0;           // capsule, cylinder (along z)
};

}  // namespace cdist::ccd
