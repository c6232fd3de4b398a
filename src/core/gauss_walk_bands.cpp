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

}  // namespace

SilhouetteBands::SilhouetteBands(const ConvexHull& hull, int cells, std::size_t max_entries) : cells_(cells) {
  const std::size_t nv = hull.vertices.size();
  if (hull.dimension != 3 || hull.facets.empty() || hull.facet_normals.size() != hull.facets.size() || cells < 1)
    return;
  // The facet normals around each vertex (the generators of its normal cone), in CSR form.
  std::vector<std::uint32_t> count(nv + 1, 0);
  for (const auto& t : hull.facets)
    for (auto v : t) {
      if (v >= nv) return;
      ++count[v + 1];
    }
  for (std::size_t v = 0; v < nv; ++v) count[v + 1] += count[v];
  std::vector<Vec3> cone(count[nv]);
  std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
  for (std::size_t f = 0; f < hull.facets.size(); ++f)
    for (auto v : hull.facets[f]) cone[fill[v]++] = hull.facet_normals[f];
  // A bounding cap of each cone (mean direction m, chord radius R) for a quick rejection:
  // n·c ∈ [m·c − R, m·c + R] for each generator n.
  std::vector<Vec3> mean(nv, Vec3::Zero());
  std::vector<double> radius(nv, 4.0);  // a vertex on no facet is in every band
  for (std::size_t v = 0; v < nv; ++v) {
    if (count[v] == count[v + 1]) continue;
    for (std::uint32_t k = count[v]; k < count[v + 1]; ++k) mean[v] += cone[k];
    mean[v] = mean[v].norm() > 1e-12 ? Vec3(mean[v].normalized()) : Vec3(cone[count[v]]);
    radius[v] = 0;
    for (std::uint32_t k = count[v]; k < count[v + 1]; ++k) radius[v] = std::max(radius[v], (cone[k] - mean[v]).norm());
  }

  offset_.assign(3 * cells * cells + 1, 0);
  const double step = 2.0 / cells;
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells; ++j) {
        const double s0 = -1 + i * step, t0 = -1 + j * step;
        const Vec3 c = faceDirection(axis, s0 + 0.5 * step, t0 + 0.5 * step);
        // ‖ω − c‖ is largest at a corner of the cell.
        double chord = 0;
        for (double s : {s0, s0 + step})
          for (double t : {t0, t0 + step}) chord = std::max(chord, (faceDirection(axis, s, t) - c).norm());
        const double delta = chord * (1 + 1e-9) + 1e-9;  // slack for rounding in normals and cells
        for (std::size_t v = 0; v < nv; ++v) {
          const double mc = mean[v].dot(c);
          if (std::abs(mc) > radius[v] + delta) continue;
          double lo = 1e300, hi = -1e300;
          for (std::uint32_t k = count[v]; k < count[v + 1]; ++k) {
            const double d = cone[k].dot(c);
            lo = std::min(lo, d), hi = std::max(hi, d);
          }
          if (count[v] == count[v + 1] || (lo <= delta && hi >= -delta)) index_.push_back(static_cast<std::uint32_t>(v));
        }
        if (index_.size() > max_entries) {
          *this = SilhouetteBands();
          return;
        }
        offset_[(axis * cells + i) * cells + j + 1] = static_cast<std::uint32_t>(index_.size());
      }
  x_.resize(nv), y_.resize(nv), z_.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) x_[v] = hull.vertices[v].x(), y_[v] = hull.vertices[v].y(), z_[v] = hull.vertices[v].z();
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
