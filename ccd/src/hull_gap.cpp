// Certified convex-hull distance lower bound (hull_gap.hpp).
#include "hull_gap.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace cdist::ccd::detail {

namespace {

constexpr int kMaxIterations = 40;
constexpr double kRelativeGap = 1e-3;  // stop once the bound is within 0.1 % of GJK's distance

// Keeps the vertices `keep[0..k)` of the simplex with the given weights; v = Σ weight w.
void reduceSimplex(Vec3* w, int* ia, int* ib, double* weight, int& n, Vec3& v, const int* keep, const double* kw,
                   int k) {
  Vec3 kw_[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  int ka[4], kb[4];
  for (int j = 0; j < k; ++j) kw_[j] = w[keep[j]], ka[j] = ia[keep[j]], kb[j] = ib[keep[j]];
  v = Vec3::Zero();
  for (int j = 0; j < k; ++j) w[j] = kw_[j], ia[j] = ka[j], ib[j] = kb[j], weight[j] = kw[j], v += kw[j] * kw_[j];
  n = k;
}

// The closest point of a segment or triangle to the origin by its Voronoi regions (Ericson,
// Real-Time Collision Detection, §5.1.2 and §5.1.5). Returns false, leaving everything as
// it was, for a (nearly) degenerate simplex: the exhaustive search below handles those.
bool closestInSmallSimplex(Vec3* w, int* ia, int* ib, double* weight, int& n, Vec3& v) {
  if (n == 1) {
    weight[0] = 1, v = w[0];
    return true;
  }
  const Vec3 a = w[0], b = w[1];
  const Vec3 ab = b - a;
  if (n == 2) {
    const double g = ab.squaredNorm();
    if (!(g > 1e-24 * std::max(a.squaredNorm(), b.squaredNorm()))) return false;
    const double t = -a.dot(ab) / g;
    const int k0[1] = {0}, k1[1] = {1}, k01[2] = {0, 1};
    const double one[1] = {1}, wt[2] = {1 - t, t};
    if (t <= 0) reduceSimplex(w, ia, ib, weight, n, v, k0, one, 1);
    else if (t >= 1) reduceSimplex(w, ia, ib, weight, n, v, k1, one, 1);
    else reduceSimplex(w, ia, ib, weight, n, v, k01, wt, 2);
    return true;
  }
  if (n != 3) return false;
  const Vec3 c = w[2];
  const Vec3 ac = c - a;
  const double scale = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (!(ab.cross(ac).squaredNorm() > 1e-18 * scale * scale)) return false;
  const double d1 = -ab.dot(a), d2 = -ac.dot(a);
  const double d3 = -ab.dot(b), d4 = -ac.dot(b);
  const double d5 = -ab.dot(c), d6 = -ac.dot(c);
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  const double one[1] = {1};
  if (d1 <= 0 && d2 <= 0) {
    const int k[1] = {0};
    reduceSimplex(w, ia, ib, weight, n, v, k, one, 1);
  } else if (d3 >= 0 && d4 <= d3) {
    const int k[1] = {1};
    reduceSimplex(w, ia, ib, weight, n, v, k, one, 1);
  } else if (d6 >= 0 && d5 <= d6) {
    const int k[1] = {2};
    reduceSimplex(w, ia, ib, weight, n, v, k, one, 1);
  } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    const int k[2] = {0, 1};
    const double wt[2] = {1 - t, t};
    reduceSimplex(w, ia, ib, weight, n, v, k, wt, 2);
  } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    const int k[2] = {0, 2};
    const double wt[2] = {1 - t, t};
    reduceSimplex(w, ia, ib, weight, n, v, k, wt, 2);
  } else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    const int k[2] = {1, 2};
    const double wt[2] = {1 - t, t};
    reduceSimplex(w, ia, ib, weight, n, v, k, wt, 2);
  } else {
    const double den = 1.0 / (va + vb + vc);
    const double wb = vb * den, wc = vc * den;
    const int k[3] = {0, 1, 2};
    const double wt[3] = {1 - wb - wc, wb, wc};
    reduceSimplex(w, ia, ib, weight, n, v, k, wt, 3);
  }
  return true;
}

// The closest point of a tetrahedron to the origin (Ericson §5.1.6): the best of the closest
// points of the faces whose plane separates the origin from the opposite vertex. Sets
// `inside` when no face does (the origin is inside). Returns false, leaving everything as it
// was, for a (nearly) flat tetrahedron or face: the exhaustive search handles those.
bool closestInTetrahedron(Vec3* w, int* ia, int* ib, double* weight, int& n, Vec3& v, bool& inside) {
  static constexpr int kFaces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};  // face, opposite
  const double scale = std::max({(w[1] - w[0]).squaredNorm(), (w[2] - w[0]).squaredNorm(), (w[3] - w[0]).squaredNorm()});
  const double volume = (w[1] - w[0]).cross(w[2] - w[0]).dot(w[3] - w[0]);
  if (!(std::abs(volume) > 1e-12 * scale * std::sqrt(scale))) return false;
  double best = 1e300;
  Vec3 bw[4], bv = Vec3::Zero();
  int ba[4], bb[4], bn = 0;
  double bwt[4] = {1, 0, 0, 0};
  inside = true;
  for (const auto& f : kFaces) {
    const Vec3& a = w[f[0]];
    const Vec3 normal = (w[f[1]] - a).cross(w[f[2]] - a);
    const double origin_side = -a.dot(normal), opposite_side = (w[f[3]] - a).dot(normal);
    if (!(origin_side * opposite_side < 0)) continue;  // the origin is not beyond this face
    inside = false;
    Vec3 tw[4] = {w[f[0]], w[f[1]], w[f[2]], Vec3::Zero()};
    int ta[4] = {ia[f[0]], ia[f[1]], ia[f[2]]}, tb[4] = {ib[f[0]], ib[f[1]], ib[f[2]]}, tn = 3;
    double twt[4] = {1, 0, 0, 0};
    Vec3 tv;
    if (!closestInSmallSimplex(tw, ta, tb, twt, tn, tv)) return false;
    if (tv.squaredNorm() < best) {
      best = tv.squaredNorm(), bv = tv, bn = tn;
      for (int j = 0; j < tn; ++j) bw[j] = tw[j], ba[j] = ta[j], bb[j] = tb[j], bwt[j] = twt[j];
    }
  }
  if (inside) return true;
  for (int j = 0; j < bn; ++j) w[j] = bw[j], ia[j] = ba[j], ib[j] = bb[j], weight[j] = bwt[j];
  n = bn;
  v = bv;
  return true;
}

// Johnson's sub-algorithm by exhaustion: the point of the convex hull of w[0..n) (n ≤ 4)
// closest to the origin; keeps in w only the vertices of the sub-simplex realising it.
// Returns false if the origin is inside the tetrahedron (the hulls overlap).
// `with_last`: only sub-simplices that contain the newest vertex w[n − 1] are tried (GJK's
// theory: after a support point that makes progress, the closest sub-simplex contains it).
// Segments, triangles and tetrahedra go to the Voronoi-region solvers first; this search is
// left for the (nearly) flat ones. Any answer is a point of the hull of w — a valid upper
// bound —, so this only changes which iterate GJK takes, never the certified bound.
bool closestInSimplex(Vec3* w, int* ia, int* ib, double* weight, int& n, Vec3& v, bool with_last = false) {
  if (n <= 3 && closestInSmallSimplex(w, ia, ib, weight, n, v)) return true;
  if (n == 4) {
    bool inside = false;
    if (closestInTetrahedron(w, ia, ib, weight, n, v, inside)) return !inside;
  }
  double best = 1e300;
  int best_mask = 0;
  Vec3 best_point = Vec3::Zero();
  double best_weights[4] = {1, 0, 0, 0};
  const int required = with_last ? 1 << (n - 1) : 0;  // ({w[n − 1]} alone always qualifies)
  for (int mask = 1; mask < (1 << n); ++mask) {
    if ((mask & required) != required) continue;
    int idx[4], k = 0;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) idx[k++] = i;
    Vec3 p;
    double weights[4] = {1, 0, 0, 0};
    if (k == 1) {
      p = w[idx[0]];
    } else {
      // Minimise ‖w0 + Σ λ_j (w_j − w0)‖ over the affine hull: normal equations G λ = rhs,
      // solved in closed form (k − 1 ≤ 3 unknowns); skipped when (nearly) degenerate.
      Vec3 e[3];
      for (int j = 1; j < k; ++j) e[j - 1] = w[idx[j]] - w[idx[0]];
      double lam[3] = {0, 0, 0};
      bool solved = false;
      if (k == 2) {
        const double g = e[0].squaredNorm();
        if (g > 0) lam[0] = -e[0].dot(w[idx[0]]) / g, solved = true;
      } else if (k == 3) {
        Eigen::Matrix2d G;
        G << e[0].dot(e[0]), e[0].dot(e[1]), e[1].dot(e[0]), e[1].dot(e[1]);
        const double det = G.determinant();
        if (std::abs(det) > 1e-14 * G(0, 0) * G(1, 1)) {
          const Eigen::Vector2d l = G.inverse() * Eigen::Vector2d(-e[0].dot(w[idx[0]]), -e[1].dot(w[idx[0]]));
          lam[0] = l[0], lam[1] = l[1], solved = true;
        }
      } else {
        Mat3 E;
        E << e[0], e[1], e[2];
        const double det = E.determinant();
        if (std::abs(det) > 1e-14 * e[0].norm() * e[1].norm() * e[2].norm()) {
          // The affine hull is all of space: λ solves E λ = −w0 exactly.
          const Vec3 l = E.inverse() * (-w[idx[0]]);
          lam[0] = l[0], lam[1] = l[1], lam[2] = l[2], solved = true;
        }
      }
      if (!solved) continue;
      double lam0 = 1.0;
      bool inside = true;
      for (int j = 0; j < k - 1; ++j) {
        if (!(lam[j] > 0)) inside = false;
        lam0 -= lam[j];
      }
      if (!inside || !(lam0 > 0)) continue;
      p = w[idx[0]];
      for (int j = 0; j < k - 1; ++j) p += lam[j] * e[j];
      weights[0] = lam0;
      for (int j = 1; j < k; ++j) weights[j] = lam[j - 1];
      if (k == 4) return false;  // the origin is strictly inside the tetrahedron
    }
    const double d = p.squaredNorm();
    if (d < best) {
      best = d, best_mask = mask, best_point = p;
      std::copy(weights, weights + 4, best_weights);
    }
  }
  if (best_mask == 0) return false;  // numerically flat: treat as touching (bound 0)
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (best_mask & (1 << i)) w[m] = w[i], ia[m] = ia[i], ib[m] = ib[i], weight[m] = best_weights[m], ++m;
  n = m;
  v = best_point;
  return true;
}

}  // namespace

SupportPoints::SupportPoints(const ConvexHull& hull) {
  const std::size_t n = hull.vertices.size();
  x.resize(n), y.resize(n), z.resize(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = hull.vertices[i].x(), y[i] = hull.vertices[i].y(), z[i] = hull.vertices[i].z();
  if (hull.dimension == 3 && n >= 48 && hull.neighbor_offsets.size() == n + 1) {
    offsets = hull.neighbor_offsets;
    neighbors = hull.neighbors;
  }
}

std::uint32_t SupportPoints::scan(const Vec3& n) const {
  const double nx = n.x(), ny = n.y(), nz = n.z();
  double best = -1e300;
  std::uint32_t index = 0;
  for (std::size_t i = 0, count = x.size(); i < count; ++i) {
    const double d = nx * x[i] + ny * y[i] + nz * z[i];
    if (d > best) best = d, index = static_cast<std::uint32_t>(i);
  }
  return index;
}

std::uint32_t SupportPoints::support(const Vec3& n, std::uint32_t& hint) const {
  if (offsets.empty()) return hint = scan(n);
  const double nx = n.x(), ny = n.y(), nz = n.z();
  std::uint32_t at = hint < x.size() ? hint : 0;
  double value = nx * x[at] + ny * y[at] + nz * z[at];
  // Steepest ascent along hull edges; each move strictly increases n·p, so it terminates.
  for (bool moved = true; moved;) {
    moved = false;
    std::uint32_t next = at;
    for (std::uint32_t k = offsets[at]; k < offsets[at + 1]; ++k) {
      const std::uint32_t j = neighbors[k];
      const double d = nx * x[j] + ny * y[j] + nz * z[j];
      if (d > value) value = d, next = j, moved = true;
    }
    at = next;
  }
  return hint = at;
}

HullGap hullGap(const SupportPoints& pa, const Pose& qa, const SupportPoints& pb, const Pose& qb, const Vec3& start,
                std::uint32_t& hint_a, std::uint32_t& hint_b, GjkSimplex* warm) {
  HullGap gap;
  const Mat3 Ra_t = qa.linear().transpose(), Rb_t = qb.linear().transpose();
  Vec3 v = start;
  if (!(v.squaredNorm() > 0)) v = Vec3::UnitX();
  Vec3 w[4];
  int ia[4], ib[4], n = 0;
  double weight[4] = {1, 0, 0, 0};
  bool have_simplex = false, overlap = false;
  if (warm && warm->n > 0) {
    // The previous simplex at the new poses: its closest point is the first iterate.
    n = warm->n;
    for (int i = 0; i < n; ++i) {
      ia[i] = int(warm->a[i]), ib[i] = int(warm->b[i]);
      w[i] = qa * pa.point(warm->a[i]) - qb * pb.point(warm->b[i]);
    }
    if (closestInSimplex(w, ia, ib, weight, n, v)) {
      have_simplex = true;
    } else {
      // The origin is inside a tetrahedron of A − B. Witness: the simplex's first vertex pair
      // (weights 1, 0, 0, 0 as initialised; one more "added" point for the count below).
      overlap = have_simplex = true;
      ++n;
    }
  }
  for (int iter = 0; iter < kMaxIterations && !overlap; ++iter) {
    const double len = v.norm();
    if (!(len > 0)) break;
    const Vec3 d = v / len;
    // w = a* − b* minimises d·(a − b) over the hulls.
    const std::uint32_t a = pa.support(Ra_t * (-d), hint_a), b = pb.support(Rb_t * d, hint_b);
    const Vec3 wa = qa * pa.point(a), wb = qb * pb.point(b);
    const Vec3 wn = wa - wb;
    const double bound = d.dot(wn);  // certified: dist ≥ min over A − B of d·x = d·w
    if (bound > gap.lower) gap.lower = bound, gap.direction = d;
    const double pair = wn.norm();
    if (pair < gap.vertex_pair) gap.vertex_pair = pair, gap.point_a = wa, gap.point_b = wb;
    // (Before the first support point v is only a direction, not a point of A − B.)
    if (n > 0 && len - bound <= kRelativeGap * len) break;
    bool duplicate = false;
    for (int i = 0; i < n; ++i)
      if (ia[i] == int(a) && ib[i] == int(b)) duplicate = true;
    if (duplicate) break;  // no progress possible
    w[n] = wn, ia[n] = int(a), ib[n] = int(b), ++n;
    if (!closestInSimplex(w, ia, ib, weight, n, v, true)) {  // overlapping hulls: the bound stays as found
      overlap = true;
      break;
    }
    have_simplex = true;
  }
  // Face contacts (a box resting on a floor, a cylinder lying on one): GJK's iterate v is a
  // short vector combined from vertices as large as the bodies, so its direction is off by
  // about ε · size / distance, and the support gap along it can come out at or below 0 (a
  // floor 200 wide 3e-7 below: the loop could not step along the floor and ended unresolved,
  // or not, by the order of the floor's vertices). The normal of GJK's last triangle, a face
  // of A − B, comes from differences of those vertices: accurate to ε.
  if (!overlap && n == 3 && gap.lower < (1 - kRelativeGap) * v.norm()) {
    Vec3 normal = (w[1] - w[0]).cross(w[2] - w[0]);
    if (normal.dot(v) < 0) normal = -normal;
    if (const double len = normal.norm(); len > 0) {
      const Vec3 d = normal / len;
      const std::uint32_t a = pa.support(Ra_t * (-d), hint_a), b = pb.support(Rb_t * d, hint_b);
      const double bound = d.dot(qa * pa.point(a) - qb * pb.point(b));
      if (bound > gap.lower) gap.lower = bound, gap.direction = d;
    }
  }
  if (warm) {
    warm->n = overlap ? n - 1 : n;
    for (int i = 0; i < warm->n; ++i) warm->a[i] = std::uint32_t(ia[i]), warm->b[i] = std::uint32_t(ib[i]);
  }
  if (have_simplex) {
    // The closest points of the hulls as GJK left them: Σ weight_i a_i and Σ weight_i b_i,
    // with the weights clamped to ≥ 0 and normalised — a true convex combination, so the
    // points are points of the hulls and their distance an upper bound, whatever the
    // sub-simplex solver's rounding.
    // (On overlap the last point was added after the weights: they are those of the others.)
    const int m = overlap ? n - 1 : n;
    double sum = 0;
    for (int i = 0; i < m; ++i) sum += std::max(0.0, weight[i]);
    Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
    if (sum > 0) {
      for (int i = 0; i < m; ++i) {
        const double wi = std::max(0.0, weight[i]) / sum;
        ca += wi * (qa * pa.point(ia[i])), cb += wi * (qb * pb.point(ib[i]));
      }
    } else {
      ca = qa * pa.point(ia[0]), cb = qb * pb.point(ib[0]);
    }
    gap.hull_a = ca, gap.hull_b = cb;
    gap.upper = overlap ? 0.0 : std::min(gap.vertex_pair, (ca - cb).norm());
    // When a pair of support vertices met on the way is closer than GJK's last iterate, that
    // pair is the upper bound, and the closest points reported must be that pair: a contact
    // decided on `upper` then has its witnesses within the tolerance.
    if (!overlap && gap.vertex_pair < (ca - cb).norm()) gap.hull_a = gap.point_a, gap.hull_b = gap.point_b;
  } else {
    gap.hull_a = gap.point_a, gap.hull_b = gap.point_b;
    gap.upper = gap.vertex_pair;
  }
  return gap;
}

}  // namespace cdist::ccd::detail
