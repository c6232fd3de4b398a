#pragma once
// A cover of a mesh by convex parts, and the certified distance lower bound it gives.
//
// A non-convex mesh is split into parts (groups of neighbouring triangles); each part is
// replaced by the convex hull of its vertices. The hulls together contain every triangle, so
// the distance between the covers of two bodies never exceeds the bodies' distance:
//   dist(A, B) ≥ min over parts i of A, j of B of dist(conv(A_i), conv(B_j)).
// Where the hulls of the whole bodies overlap — a robot's links, an arm reaching around a
// bunny — the covers are still apart until the surfaces come within about the parts' own
// depth, and each part pair's bound is one small GJK (hull_gap.hpp) instead of an exact
// BVH distance over all triangles. A convex body is a cover of one part: its hull.
#include <cdist/ccd/body.hpp>
#include <cdist/mesh.hpp>
#include <cdist/pose.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "hull_gap.hpp"

namespace cdist::ccd::detail {

/// The cover bound steps alone (without an exact distance) when it is at least this share of a
/// real distance of two points of the bodies. Tuned on bench/ccd and bench/robot (0.1–0.5
/// tried): lower shares take more, shorter steps; higher ones more exact distances.
inline constexpr double kCoverShare = 0.2;

/// A binary tree over the parts: every node has a bounding ball of its parts' vertices (body
/// frame), a leaf has one part's hull.
class ConvexCover {
 public:
  /// The most parts of a cover (the bound's search keeps per-part state on the stack).
  static constexpr int kMaxParts = 64;

  struct Node {
    Vec3 center = Vec3::Zero();
    double radius = 0.0;
    int first_child = -1;  ///< children first_child and first_child + 1; −1 for a leaf
    int part = -1;         ///< index into parts() for a leaf
  };

  ConvexCover() = default;
  /// One part: the hull given (a convex body), inside the ball (center, radius).
  ConvexCover(const SupportPoints& hull, const Vec3& center, double radius);
  /// The cover of a mesh by up to `max_parts` (≤ kMaxParts) parts of at least
  /// `min_triangles` triangles each, split at the median of the triangles' centroids along
  /// the widest axis, recursively.
  ConvexCover(const Mesh& mesh, int max_parts, int min_triangles);

  bool empty() const { return nodes_.empty(); }
  int partCount() const { return static_cast<int>(parts_.size()); }
  const std::vector<Node>& nodes() const { return nodes_; }  ///< nodes()[0] is the root
  const std::vector<SupportPoints>& parts() const { return parts_; }

 private:
  void build(int index, const Mesh& mesh, const std::vector<Vec3>& centroids, std::vector<std::uint32_t>& triangles,
             std::size_t begin, std::size_t end, int parts_left, int min_triangles);
  std::vector<Node> nodes_;
  std::vector<SupportPoints> parts_;
};

/// The number of parts Body::mesh gives a non-convex mesh of `triangles` triangles (1: no
/// cover, the hull serves).
int coverPartsFor(std::size_t triangles);

/// The result of coverGap.
struct CoverGap {
  /// False when the search stopped early because some part pair is closer than the
  /// threshold (the bound would not serve): `lower` is then not a bound.
  bool complete = false;
  double lower = 0.0;        ///< min over part pairs of their certified hull gap (≥ 0)
  double vertex_pair = 1e300;  ///< the closest pair of part vertices met (points of the bodies)
  Vec3 point_a = Vec3::Zero(), point_b = Vec3::Zero();  ///< that pair (world)
  int part_pairs = 0;        ///< part pairs measured with GJK
};

/// The cover bound of A (placed by qa) and B (placed by qb): a branch-and-bound over the two
/// trees that skips node pairs whose balls are further apart than the smallest part-pair gap
/// found so far. Stops (complete = false) as soon as a part pair's gap is below `give_up_below`.
/// Inflation radii and the rounding margin are the caller's to subtract.
CoverGap coverGap(const ConvexCover& a, const Pose& qa, const ConvexCover& b, const Pose& qb, double give_up_below);

}  // namespace cdist::ccd::detail

namespace cdist::ccd::detail {

/// One turn of a loop's cover level (the rigid loop's and the robot loop's).
struct CoverTurn {
  CoverGap gap;           ///< the search's result
  double lower = 0.0;     ///< certified lower bound of the bodies' distance (0 when incomplete)
  bool steps = false;     ///< the bound serves alone: above δ and ≥ kCoverShare of a real distance
};

/// The cover bound of bodies A at qa and B at qb (their covers), less their inflation radii and
/// the rounding margin, and whether it steps alone. `upper`: a real distance already known (the
/// last exact closest points moved with the bodies), +∞ when none — the search then runs to the
/// end, and the closest vertex pair it meets gives a real distance for the share test: the
/// pair's own length when both vertices are points of the bodies; with one cylinder (whose
/// cover is its circumscribed prism, not its points) the other body's vertex measured against
/// the cylinder itself.
CoverTurn coverTurn(const Body::Impl& a, const Pose& qa, const Body::Impl& b, const Pose& qb, double delta,
                    double upper, double margin);

}  // namespace cdist::ccd::detail
