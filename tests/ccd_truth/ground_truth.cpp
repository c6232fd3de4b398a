#include "ground_truth.hpp"

#include <fcl/geometry/bvh/BVH_model.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdist::truth {

bool usesGjk(const TruthScene& scene) {
  const std::string& ka = scene.a.kind;
  const std::string& kb = scene.b.kind;
  auto triangles = [](const std::string& k) { return k == "mesh" || k == "box"; };  // boxes are triangles here
  return !((triangles(ka) && triangles(kb)) || ka == "sphere" || kb == "sphere" || (ka == "capsule" && kb == "capsule"));
}

double distanceError(const TruthScene& scene, const TruthOptions& options) {
  if (options.distance_error >= 0.0) return options.distance_error;
  const double size = std::max({1.0, scene.a.radius, scene.b.radius});
  return (usesGjk(scene) ? 1e-9 : 1e-11) * size;
}

double separationAt(const TruthScene& scene, double tau, bool* in_contact) {
  const fcl::Transform3d ta = scene.a.poseAt(tau), tb = scene.b.poseAt(tau);
  // Where FCL falls back to GJK (capsules and cylinders against boxes, meshes, cylinders),
  // both of its GJK solvers are asked and the smaller distance kept: each returns the distance
  // of two points of the shapes (≥ the true distance), and either may stop early.
  fcl::DistanceRequestd dreq;
  dreq.distance_tolerance = 1e-13;  // GJK's stopping tolerance, well inside ε
  dreq.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd dres;
  fcl::distance(scene.a.geometry.get(), ta, scene.b.geometry.get(), tb, dreq, dres);
  double d = dres.min_distance;
  // A solver's "in contact" (distance ≤ 0; libccd answers −1) that the other solver
  // contradicts with a positive distance: libccd's GJK does this for some pairs that are well
  // apart (a capsule 0.014 from a bunny mesh, confirmed by the exact segment–triangle
  // distance). The discrete collision test, asked with both solvers, decides.
  bool disputed = false;
  if (usesGjk(scene)) {
    dreq.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd d2;
    fcl::distance(scene.a.geometry.get(), ta, scene.b.geometry.get(), tb, dreq, d2);
    disputed = (d > 0.0) != (d2.min_distance > 0.0);
    d = disputed ? std::max(d, d2.min_distance) : std::min(d, d2.min_distance);
  }
  bool contact = !(d > 0.0);
  if (!contact && (d < 1e-3 || disputed)) {  // close, or disputed: ask the discrete collision test
    for (auto solver : {fcl::GST_LIBCCD, fcl::GST_INDEP}) {
      fcl::CollisionRequestd creq;
      creq.gjk_solver_type = solver;
      fcl::CollisionResultd cres;
      contact = contact || fcl::collide(scene.a.geometry.get(), ta, scene.b.geometry.get(), tb, creq, cres) > 0;
      if (!disputed) break;  // (as before: the default solver alone)
    }
  }
  if (in_contact) *in_contact = contact;
  return contact ? 0.0 : d;
}

// Whether `other` lies inside the solid `box` at τ = 0. The ground truth's boxes are their 12
// surface triangles while cdist's are solids: from a separated start the two touch at the same
// time, but a body that starts inside a box without touching its faces is seen only here (one
// of its points inside: the body, or that part of a triangle soup, is inside then).
bool startsInsideBox(const TruthBody& box, const TruthBody& other) {
  if (box.kind != "box") return false;
  const auto* faces = static_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(box.geometry.get());
  Vec3 half = Vec3::Zero();
  for (int i = 0; i < faces->num_vertices; ++i) half = half.cwiseMax(faces->vertices[i].cwiseAbs());
  const Pose to_box = box.pose.inverse(Eigen::Isometry) * other.pose;
  auto inside = [&](const Vec3& p) { return ((to_box * p).cwiseAbs() - half).maxCoeff() <= 0.0; };
  if (other.kind != "mesh" && other.kind != "box") return inside(Vec3::Zero());  // a primitive's centre
  const auto* mesh = static_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(other.geometry.get());
  for (int i = 0; i < mesh->num_vertices; ++i)
    if (inside(mesh->vertices[i])) return true;
  return false;
}

TruthResult groundTruth(const TruthScene& scene, const TruthOptions& opt) {
  TruthResult r;
  const double S = scene.a.speedBound() + scene.b.speedBound();
  const double eps = distanceError(scene, opt);
  r.speed_bound = S;
  r.min_distance = std::numeric_limits<double>::infinity();
  r.min_distance_lower = std::numeric_limits<double>::infinity();

  auto sample = [&](double tau, bool* contact) {
    ++r.samples;
    const double d = separationAt(scene, tau, contact);
    if (!*contact) r.min_distance = std::min(r.min_distance, d);
    return d;
  };

  bool contact = false;
  double a = 0.0;           // [0, a] walked (certified, or grazing-accepted)
  double certified = 0.0;   // [0, certified] certified free
  double da = sample(0.0, &contact);
  if (!contact) contact = startsInsideBox(scene.a, scene.b) || startsInsideBox(scene.b, scene.a);
  if (contact) {
    r.collides = true;
    r.toc_lo = r.toc_hi = 0.0;
    r.min_distance = r.min_distance_lower = 0.0;
    return r;
  }
  if (S <= 0.0) {  // nothing moves
    r.toc_lo = r.toc_hi = 1.0;
    r.min_distance_lower = std::max(0.0, da - eps);
    return r;
  }
  double hit = std::numeric_limits<double>::infinity();  // earliest sample known in collision
  double h = std::max((da - eps) / S, 1e-6);
  bool pending_grazing = false;  // stepped over an undecidable interval since the last certified one
  while (true) {
    if (hit - a <= opt.toc_tolerance) break;
    if (a >= 1.0) break;
    if (r.samples >= opt.max_samples) {
      r.exhausted = true;
      break;
    }
    const double end = std::min(1.0, hit);
    double x = std::min(a + h, end);
    if (x >= hit) {  // the hit sample itself cannot certify: look half way
      x = a + 0.5 * (hit - a);
    }
    bool cx = false;
    const double dx = sample(x, &cx);
    const double w = x - a;
    if (cx) {
      hit = x;
      h = 0.5 * w;
      continue;
    }
    if (da + dx - 2.0 * eps > w * S) {
      r.min_distance_lower = std::min(r.min_distance_lower, 0.5 * (da + dx - w * S) - eps);
      if (certified == a) certified = x;
      if (pending_grazing) r.grazing = true;  // walked through a region closer than ε and out again
      pending_grazing = false;
      a = x;
      da = dx;
      h = std::max(2.0 * w, (da - eps) / S);
      continue;
    }
    if (w * S <= eps) {  // too short to decide: a contact here would be at most ε deep
      pending_grazing = true;
      r.min_distance_lower = 0.0;
      a = x;
      da = dx;
      h = std::max(2.0 * w, (da - eps) / S);
      continue;
    }
    h = 0.5 * w;
  }
  if (hit <= 1.0) {
    r.collides = true;
    r.toc_lo = certified;
    r.toc_hi = hit;
  } else {
    r.toc_lo = certified;
    r.toc_hi = 1.0;
    if (pending_grazing) r.grazing = true;
  }
  if (!std::isfinite(r.min_distance_lower)) r.min_distance_lower = 0.0;
  if (!std::isfinite(r.min_distance)) r.min_distance = 0.0;
  return r;
}

}  // namespace cdist::truth
