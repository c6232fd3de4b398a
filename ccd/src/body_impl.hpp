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

namespace detail {

/// When the cores' hulls decide a pair on their own, as both CCD loops (ccd.cpp and the
/// robot's advance.hpp) use them. Both bodies are their hulls (convex primitives), or cover
/// their hulls' boundaries (closed convex meshes): then the hulls' distance is the bodies'
/// distance whenever the hulls are apart. For primitives it always is (solids). For a closed
/// convex mesh (a surface) it is once the hulls were apart at one turn: the loop only goes on
/// while the bodies stay apart, and two hulls cannot start to overlap without their
/// boundaries — points of the bodies — touching first (at τ = 0 a body may lie inside a
/// closed mesh's hull without touching it). A closed convex mesh lies within its
/// surface_deviation inside its hull's boundary: its distance exceeds the hulls' by up to
/// that, which the contact test adds; where that is not small against δ the pair is measured
/// as general meshes (a dent of 1e-9 of the size gave contacts at 3.6 δ).
struct HullRule {
  bool exact = false;             ///< the hulls can stand for the bodies (see above)
  bool solid = false;             ///< both bodies convex solids: from the first turn on
  double surface_deviation = 0;   ///< both bodies' surface_deviation

  HullRule() = default;
  HullRule(const Body::Impl& a, const Body::Impl& b, double delta)
      : exact((a.convex || a.convex_surface) && (b.convex || b.convex_surface) &&
              a.surface_deviation + b.surface_deviation <= 0.25 * delta),
        solid(a.convex && b.convex),
        surface_deviation(a.surface_deviation + b.surface_deviation) {}

  /// Whether the hulls' distance is the bodies' at this turn (`hulls_apart`: the hulls were
  /// apart at this turn or an earlier one).
  bool isDistance(bool hulls_apart) const { return exact && (solid || hulls_apart); }
  /// Whether GJK's iterate `upper` (of the cores' hulls) less the inflation radii is a pair of
  /// real points of the bodies within δ: contact, where isDistance.
  bool contact(double upper, double inflation, double delta) const {
    return upper - inflation + surface_deviation <= delta;
  }
};

}  // namespace detail

}  // namespace cdist::ccd
