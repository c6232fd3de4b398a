#pragma once
// Internal: silhouette bands — the Gauss-map walk's fast path, precomputed per direction cell.
//
// The farthest hull vertex from a line along ω projects to a corner of the hull's shadow on
// the plane ⊥ ω (gauss_walk.hpp), and such a vertex v has a supporting plane parallel to ω:
// some u = Σ λ_f n_f (λ ≥ 0, f over v's facets) with u·ω = 0, hence
//     min_f n_f·ω ≤ 0 ≤ max_f n_f·ω                                         (*)
// — on the Gauss map, v's normal cone meets the great circle ⊥ ω. Directions are grouped into
// the cells of a cube map (ω and −ω share a cell: (*) is symmetric). For a cell with centre
// direction c and angular radius ρ, |n·ω − n·c| ≤ ‖ω − c‖ ≤ 2 sin(ρ/2) =: δ for every unit
// n and every ω in the cell, so the vertices with
//     min_f n_f·c ≤ δ  and  max_f n_f·c ≥ −δ
// include every vertex satisfying (*) for any ω of the cell: the cell's band, the union of
// the silhouettes of its directions. A query scans the band of ω's cell: exact, with no sign
// decisions at all (degenerate directions need no perturbation), and a short loop over a
// contiguous index list with no pointer chasing. 16 × 16 cells per face give bands of ≈ 280
// of the dragon's 2,536 hull vertices (0.8 MB, built in ≈ 10 ms; see the walk test).
//
// The argument needs only that each vertex's normal cone is spanned by its facets' normals,
// which holds for the closed convex surface GaussMapWalk checks before building bands.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <cdist/hull.hpp>

#include "candidate.hpp"

namespace cdist::detail {

/// Per cube-map cell of line directions, the hull vertices that can be on the silhouette.
class SilhouetteBands {
 public:
  SilhouetteBands() = default;
  /// Builds the bands with `cells` × `cells` cells per cube face (3 faces: ω ~ −ω).
  /// @param[in] hull a dimension-3 hull with facets (vertices in query coordinates)
  /// @param[in] max_entries give up (valid() false) if the bands would hold more in total
  SilhouetteBands(const ConvexHull& hull, int cells, std::size_t max_entries = SIZE_MAX);

  /// The average band of a sample of 48 cells (4 × 4 per face) of the bands that
  /// SilhouetteBands(hull, cells) would build, at about 6 % of the cost of building them
  /// (with 16 cells); 0 for a hull without facets.
  static double sampledAverage(const ConvexHull& hull, int cells);

  /// True if built (a hull with facets, every vertex on one).
  bool valid() const { return !offset_.empty(); }
  /// Cells per cube-face edge (0 unless valid()).
  int cells() const { return valid() ? cells_ : 0; }
  /// Average number of vertices per band.
  double averageBand() const;
  /// Total entries of all bands (memory: 4 bytes each).
  std::size_t entries() const { return index_.size(); }

  /// Number of vertices in the band of direction w.
  std::size_t bandSize(const Vec3& w) const { const auto c = cellOf(w); return offset_[c + 1] - offset_[c]; }

  /// The largest squared distance of a hull vertex to the line through a along unit w, and
  /// its index into hull.vertices. Exact (equal to a scan). Requires valid().
  Candidate maxDistanceToLineSq(const Vec3& a, const Vec3& w) const;

 private:
  std::size_t cellOf(const Vec3& w) const;

  int cells_ = 0;
  std::vector<double> x_, y_, z_;             // hull vertices, structure of arrays
  std::vector<std::uint32_t> offset_, index_;  // band of cell c: index_[offset_[c] .. offset_[c+1])
};

}  // namespace cdist::detail
