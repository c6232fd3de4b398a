// Silhouette bands: building the per-cell vertex lists, and the query (gauss_walk_bands.hpp).
#include "gauss_walk_bands.hpp"

#include <algorithm>
#include <cmath>

namespace cdist::detail {
namespace {

// The direction of cube-face `axis` (positive side) at face coordinates (s, t) ∈ [−1, 1]².
Vec3 faceDirection(int axis, double s, double t) {
  Vec3 d;
  d[axis] = 1.0, d[(axis + 1) % 3] = s, d[(axis + 2) % 3] = t;
  return d.normalized();
}

// A cell of the cube map: its centre direction c and the chord δ ≥ ‖ω − c‖ for every ω in it.
struct Cell {
  Vec3 centre;
  double delta;
};

Cell cellAt(int axis, int i, int j, int cells) {
  const double step = 2.0 / cells;
  const double s0 = -1 + i * step, t0 = -1 + j * step;
  const Vec3 c = faceDirection(axis, s0 + 0.5 * step, t0 + 0.5 * step);
  // ‖ω − c‖ is largest at a corner of the cell.
  double chord = 0;
  for (double s : {s0, s0 + step})
    for (double t : {t0, t0 + step}) chord = std::max(chord, (faceDirection(axis, s, t) - c).norm());
  return Cell{c, chord * (1 + 1e-9) + 1e-9};  // slack for rounding in normals and cells
}

// The normal cones of the hull's vertices, spanned by their facets' normals, and a bounding
// cap of each (mean direction m, chord radius R: n·c ∈ [m·c − R, m·c + R] for each generator
// n) for a quick rejection.
class NormalCones {
 public:
  // Empty (valid() false) unless the hull has dimension 3 and consistent facets.
  explicit NormalCones(const ConvexHull& hull) {
    const std::size_t nv = hull.vertices.size();
    if (hull.dimension != 3 || hull.facets.empty() || hull.facet_normals.size() != hull.facets.size()) return;
    // The facet normals around each vertex, in CSR form.
    std::vector<std::uint32_t> count(nv + 1, 0);
    for (const auto& t : hull.facets)
      for (auto v : t) {
        if (v >= nv) return;
        ++count[v + 1];
      }
    for (std::size_t v = 0; v < nv; ++v) count[v + 1] += count[v];
    cone_.resize(count[nv]);
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (std::size_t f = 0; f < hull.facets.size(); ++f)
      for (auto v : hull.facets[f]) cone_[fill[v]++] = hull.facet_normals[f];
    mean_.assign(nv, Vec3::Zero());
    radius_.assign(nv, 4.0);  // a vertex on no facet is in every band
    for (std::size_t v = 0; v < nv; ++v) {
      if (count[v] == count[v + 1]) continue;
      for (std::uint32_t k = count[v]; k < count[v + 1]; ++k) mean_[v] += cone_[k];
      mean_[v] = mean_[v].norm() > 1e-12 ? Vec3(mean_[v].normalized()) : Vec3(cone_[count[v]]);
      radius_[v] = 0;
      for (std::uint32_t k = count[v]; k < count[v + 1]; ++k) radius_[v] = std::max(radius_[v], (cone_[k] - mean_[v]).norm());
    }
    offset_ = std::move(count);
  }
  bool valid() const { return !offset_.empty(); }
  std::size_t vertices() const { return mean_.size(); }

  // Whether vertex v can be on the silhouette of some direction of the cell (header, (*)).
  bool inBand(std::size_t v, const Cell& cell) const {
    if (std::abs(mean_[v].dot(cell.centre)) > radius_[v] + cell.delta) return false;
    if (offset_[v] == offset_[v + 1]) return true;
    double lo = 1e300, hi = -1e300;
    for (std::uint32_t k = offset_[v]; k < offset_[v + 1]; ++k) {
      const double d = cone_[k].dot(cell.centre);
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    return lo <= cell.delta && hi >= -cell.delta;
  }

 private:
  std::vector<std::uint32_t> offset_;  // generators of vertex v: cone_[offset_[v] .. offset_[v+1])
  std::vector<Vec3> cone_, mean_;
  std::vector<double> radius_;
};

}  // namespace

SilhouetteBands::SilhouetteBands(const ConvexHull& hull, int cells, std::size_t max_entries) : cells_(cells) {
  const NormalCones cones(hull);
  if (!cones.valid() || cells < 1) return;
  const std::size_t nv = cones.vertices();
  offset_.assign(3 * cells * cells + 1, 0);
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells; ++j) {
        const Cell cell = cellAt(axis, i, j, cells);
        for (std::size_t v = 0; v < nv; ++v)
          if (cones.inBand(v, cell)) index_.push_back(static_cast<std::uint32_t>(v));
        if (index_.size() > max_entries) {
          *this = SilhouetteBands();
          return;
        }
        offset_[(axis * cells + i) * cells + j + 1] = static_cast<std::uint32_t>(index_.size());
      }
  x_.resize(nv), y_.resize(nv), z_.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) x_[v] = hull.vertices[v].x(), y_[v] = hull.vertices[v].y(), z_[v] = hull.vertices[v].z();
}

double SilhouetteBands::sampledAverage(const ConvexHull& hull, int cells) {
  const NormalCones cones(hull);
  if (!cones.valid() || cells < 1) return 0.0;
  // 4 × 4 cells per face, spread evenly over it (all of them for cells ≤ 4).
  std::size_t members = 0, sampled = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const Cell cell = cellAt(axis, (2 * a + 1) * cells / 8, (2 * b + 1) * cells / 8, cells);
        for (std::size_t v = 0; v < cones.vertices(); ++v) members += cones.inBand(v, cell);
        ++sampled;
      }
  return double(members) / double(sampled);
}

double SilhouetteBands::averageBand() const {
  return offset_.empty() ? 0.0 : double(index_.size()) / double(offset_.size() - 1);
}

std::size_t SilhouetteBands::cellOf(const Vec3& w) const {
  const Vec3 m = w.cwiseAbs();
  const int axis = m.x() >= m.y() ? (m.x() >= m.z() ? 0 : 2) : (m.y() >= m.z() ? 1 : 2);
  const double major = w[axis];  // ω and −ω share the cell: divide by the signed major
  auto cell = [&](double c) {
    const double x = (c / major + 1.0) * (0.5 * cells_);
    return x >= 1.0 ? (x < cells_ ? static_cast<int>(x) : cells_ - 1) : 0;  // NaN → 0
  };
  return static_cast<std::size_t>((axis * cells_ + cell(w[(axis + 1) % 3])) * cells_ + cell(w[(axis + 2) % 3]));
}

Candidate SilhouetteBands::maxDistanceToLineSq(const Vec3& a, const Vec3& w) const {
  const std::size_t c = cellOf(w);
  const double ax = a.x(), ay = a.y(), az = a.z(), wx = w.x(), wy = w.y(), wz = w.z();
  const double* x = x_.data();
  const double* y = y_.data();
  const double* z = z_.data();
  Candidate best;
  for (std::uint32_t k = offset_[c], end = offset_[c + 1]; k < end; ++k) {
    const std::uint32_t i = index_[k];
    const double rx = x[i] - ax, ry = y[i] - ay, rz = z[i] - az;
    const double along = rx * wx + ry * wy + rz * wz;
    const double d = rx * rx + ry * ry + rz * rz - along * along;
    if (d > best.value) best.value = d, best.index = i;
  }
  return best;
}

}  // namespace cdist::detail
