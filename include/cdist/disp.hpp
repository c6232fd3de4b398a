#pragma once
/// @file disp.hpp
/// DISP, the distance in configuration space of the C-DIST paper: for a rigid model A and
/// two configurations q0, q1,
///
///     DISP_A(q0, q1) = max over points p of A of ‖q1 p − q0 p‖,
///
/// the longest distance that any point of A travels between the two placements. It is a
/// metric on configurations, attained at a vertex of A's convex hull (Theorem 1), and equal
/// to sqrt(2(1 − cos θ) η² + d²) where (θ, d) is the screw of the relative motion and η the
/// largest distance of A to the screw axis (Eq. 3).
///
/// A RigidModel is built once per model (convex hull, swept-sphere-volume tree, Gauss map)
/// and then answers queries without allocating. (One exception: on hulls of more than about
/// 13,000 vertices the tree search keeps its work lists per thread, 8–20 KB sized by that
/// thread's first query; a batch split over threads sizes them again in each new worker.)
/// It is immutable after construction: every const member may be called from many threads
/// at once, and copies share the preprocessed data.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <cdist/hull.hpp>
#include <cdist/mesh.hpp>
#include <cdist/pose.hpp>
#include <cdist/screw.hpp>

namespace cdist {

/// How a DISP query is answered. All methods return the same value (to ~1e-12 relative).
enum class DispMethod {
  /// The fastest method for this model, timed at preprocessing (the hull scan unless another
  /// method is at least 10 % faster).
  Auto,
  Brute,  ///< every model vertex, displacement-vector form ‖(R1 − R0) x + t1 − t0‖
  Hull,   ///< every convex-hull vertex, displacement-vector form (DISP is attained at a hull vertex)
  Axis,   ///< every hull vertex, distance to the screw axis (Eq. 3)
  Walk,   ///< walking on the Gauss map along the silhouette of the screw axis (§4.3)
  Ssv,    ///< swept-sphere-volume tree with culling (§4.4)
};

/// The method's name as used on the command line ("auto", "brute", ...).
const char* toString(DispMethod method) noexcept;
/// Parses a method name. @throws Error (InvalidArgument) naming the accepted values.
DispMethod parseDispMethod(const std::string& name);

/// The answer of one DISP query.
struct DispResult {
  double disp = 0.0;          ///< DISP_A(q0, q1), ≥ 0
  std::uint32_t vertex = 0;   ///< index (into the model's vertices) of a vertex realising it
};

/// Timings and sizes of the preprocessing.
struct PreprocessStats {
  std::size_t vertices = 0;       ///< model vertices
  std::size_t hull_vertices = 0;  ///< convex-hull vertices
  double hull_seconds = 0.0;      ///< convex hull
  double tree_seconds = 0.0;      ///< SSV tree
  double walk_seconds = 0.0;      ///< Gauss-map adjacency for walking
  double select_seconds = 0.0;    ///< timing the methods to choose the one `Auto` uses
};

/// Options of the preprocessing.
struct RigidModelOptions {
  /// Time the methods on a few random queries and let Auto use the fastest (the hull scan
  /// unless another method is at least 10% faster); when false, Auto uses the SSV tree (or
  /// the hull scan for hulls of fewer than 64 vertices).
  bool select_auto_by_timing = true;
};

/// A preprocessed rigid model answering DISP queries.
class RigidModel {
 public:
  /// Preprocesses a point set (body coordinates). Supported range (DISP is computed from
  /// squared lengths): coordinates up to 1e150 in magnitude and, unless all points coincide,
  /// a model size (largest coordinate extent) of at least 1e-150; any units within it.
  /// @throws Error EmptyModel, NonFiniteValue, or InvalidArgument outside that range.
  explicit RigidModel(std::vector<Vec3> points, const RigidModelOptions& options = {});
  /// Preprocesses a mesh's vertices (triangles are not needed: see Mesh); as above.
  explicit RigidModel(const Mesh& mesh, const RigidModelOptions& options = {});

  /// Preprocesses a convex polytope whose boundary the caller already has (a box, a prism),
  /// without computing its convex hull: for small models the hull computation is most of the
  /// cost (a box: 4.5 µs instead of 34). The result answers every query as the point-set
  /// constructor's model of the same vertices does, and hull() returns exactly these
  /// vertices (in this order) and facets.
  /// @param[in] vertices  the polytope's corners (body coordinates), range as above
  /// @param[in] facets    triangles over the vertices covering the boundary, each
  ///                      counter-clockwise seen from outside (coplanar triangles allowed)
  /// Checked, in O(vertices × facets) (at most 1e8: about 0.1 s; larger ones are refused —
  /// the point-set constructor takes them), with InvalidArgument naming the first failure: at
  /// least 4 vertices, no two equal; every facet of positive area; every edge in exactly two
  /// facets, once in each direction (closed and consistently oriented), V − E + F = 2; every
  /// vertex on the inner side of every facet's plane (within 1e-12 of the model size plus
  /// the rounding of the test: convex, facing out); every vertex in some facet; positive
  /// volume. Vertices inside a face or an edge are allowed. Non-finite coordinates:
  /// NonFiniteValue; an index out of range: InvalidArgument.
  static RigidModel fromConvexPolytope(std::vector<Vec3> vertices,
                                       const std::vector<std::array<std::uint32_t, 3>>& facets,
                                       const RigidModelOptions& options = {});

  /// DISP between two configurations.
  /// @param[in] q0, q1  the two configurations (body to world)
  /// @param[in] method  how to compute it; every method gives the same value
  /// @return DISP and a vertex realising it; DISP is +∞ when it exceeds the double range
  ///         (finite translations beyond about 1e154 apart), which `cdist disp` reports as an
  ///         error. A tiny motion (DISP below 1e-140, down to the smallest doubles) is measured
  ///         by a rescaled hull scan, since the squared lengths the methods compare underflow.
  /// @throws Error (NonFiniteValue) if a pose holds a NaN or infinite number.
  DispResult disp(const Pose& q0, const Pose& q1, DispMethod method = DispMethod::Auto) const;

  /// DISP from one configuration to many (a planner's nearest-neighbour query).
  /// @param[in]  q0    the common start configuration
  /// @param[in]  q1    `count` end configurations
  /// @param[out] out   `count` results, out[i] for q1[i]
  /// @param[in]  max_threads  0: batches of a few thousand queries or more are split over
  ///             the hardware threads; 1: everything on the calling thread (e.g. inside a
  ///             planner's own thread pool); n: at most n threads.
  /// @throws Error (NonFiniteValue) as disp; out[] is then partly written.
  void dispBatch(const Pose& q0, const Pose* q1, std::size_t count, DispResult* out,
                 DispMethod method = DispMethod::Auto, unsigned max_threads = 0) const;

  /// η: the largest distance of the model (body coordinates) to the line through `point`
  /// along `direction` (need not be unit; a zero direction means distance to the point).
  /// @param[out] vertex  if not null, receives the index of a vertex realising it.
  /// A line more than about 1e154 away from the model gives +∞ (squared distances overflow):
  /// an upper bound, never too small.
  /// @throws Error (NonFiniteValue) if the point or the direction is not finite.
  double maxDistanceToLine(const Vec3& point, const Vec3& direction,
                           std::uint32_t* vertex = nullptr) const;

  /// The largest distance of the model to a point (the radius of the smallest ball about
  /// `point` holding the model).
  /// @throws Error (NonFiniteValue) if the point is not finite.
  double maxDistanceToPoint(const Vec3& point) const;

  /// The model's vertices (body coordinates), as given.
  const std::vector<Vec3>& vertices() const;
  /// The convex hull of the vertices.
  const ConvexHull& hull() const;
  /// The method that Auto resolves to.
  DispMethod autoMethod() const;
  /// Preprocessing sizes and times.
  const PreprocessStats& stats() const;

  struct Impl;

 private:
  explicit RigidModel(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

/// DISP by definition over every vertex, without preprocessing (the reference for tests).
/// @throws Error (NonFiniteValue) if a pose or a point holds a NaN or infinite number,
///         (EmptyModel) if there are no points (as RigidModel: a DISP of nothing has no
///         realising vertex).
DispResult dispBruteForce(const std::vector<Vec3>& points, const Pose& q0, const Pose& q1);

}  // namespace cdist
