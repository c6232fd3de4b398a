#pragma once
// Does a triangle mesh cover the whole boundary of its convex hull? Then the mesh (a surface,
// FCL's semantics) and the solid hull are at the same distance from every body that lies
// outside the hull: the closest point of the hull to such a body is on the hull's boundary,
// and every boundary point is a point of the mesh. The CCD loop then measures such a mesh
// with the hull–hull distance alone (ccd.cpp).
#include <cdist/hull.hpp>
#include <cdist/mesh.hpp>

namespace cdist::ccd::detail {

/// True if `mesh` provably covers the boundary of `hull` (the hull of its vertices). The test
/// (all conditions, each checked in floating point with a relative tolerance of 1e-9):
///  1. vertices with exactly equal coordinates are one vertex (a triangle soup's copies);
///  2. every vertex a triangle uses is on the hull's boundary: a hull vertex, or a point in
///     the plane of a hull facet (a vertex inside a face or on an edge of the hull);
///  3. the triangles form a closed oriented surface: every directed edge (i, j) occurs exactly
///     once and so does (j, i);
///  4. every triangle lies in the plane of a hull facet, and all face outwards or all inwards
///     (FCL does not care about the winding; a mesh wound inwards covers the boundary too);
///  5. the triangles' total area equals the hull's surface area.
/// Why that suffices: 3 and 4 make the triangles an oriented 2-cycle mapped into the hull's
/// boundary sphere, all preserving (or all reversing) orientation, so its degree is
/// ±(total area) / (boundary area), which 5 makes ±1; a map of non-zero degree is onto.
/// Meshes that fail (T-junctions, nearly equal but unequal copies, flat hulls, or more
/// than 2^25 facet tests for off-hull vertices) are measured as general meshes: always
/// correct, only slower.
/// Within the tolerance a mesh can lie inside its hull's boundary (a face's centre vertex
/// pushed in by 1e-9 of the size): `deviation`, if given, receives how far (the largest
/// distance of a triangle's vertex from its facet's plane, ≥ rounding), so that a mesh point
/// lies within it of every point of the boundary: dist(mesh, X) ≤ dist(hull, X) + deviation
/// for a body X outside the hull. The loops use the hull distance for contact only where the
/// deviation is small against the tolerance (ccd.cpp).
bool coversHullBoundary(const Mesh& mesh, const ConvexHull& hull, double* deviation = nullptr);

}  // namespace cdist::ccd::detail
