// ccd_bench: the CCD benchmark of issue 4. On generated rotating scenes (fixed seed; real
// models dragon_res3, bunny00, armadillo and the alpha puzzle, plus boxes and capsules) it
// runs, in one run and against the independent ground truth (tests/ccd_truth):
//  - cdist's conservative-advancement loop with the displacement bound λ and with the
//    trajectory-length bound μ (same loop, same distances);
//  - FCL 0.7's continuousCollide — conservative advancement with screw motion on OBBRSS and
//    on RSS models, and naive sampling at 1000 samples — on the scenes it can express
//    (rotation < π per interval);
// and reports by angular speed and class (free far, free near, hit): distance calls, time per
// query (median, p90), share settled in one step, missed collisions, late times of contact,
// and the ratios. Writes one CSV row per scene and method (--csv) and a table to stdout.
// --in-place drops the scenes' slide along the axis (the same scenes otherwise): spins in
// place, whose configuration repeats every turn; --no-periodicity runs the library's default
// method without stopping after the first turn (CcdOptions::periodicity), to compare.
// --offset X places every scene (both bodies, the screw axis) X from the origin, turned: the
// same scenes far away, for the distance margin (docs/ccd.md); FCL's conservative
// advancement is then not run, and the ground truth allows ~1e-9 + 1e-14 X for its own poses.
//
//   ccd_bench [--scale X] [--csv FILE] [--no-fcl-ca] [--no-broadphase] [--seed S] [--pair NAME]
//             [--in-place] [--no-periodicity] [--offset X]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <cdist/ccd/ccd.hpp>
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include "fcl_ccd.hpp"
#include "ground_truth.hpp"
#include "support/mesh_paths.hpp"

namespace {

using cdist::Pose;
using cdist::Vec3;
namespace ccd = cdist::ccd;
namespace truth = cdist::truth;
using cdist::bench::FclMethod;

const double kPi = 3.14159265358979323846;

/// One shape in every library's form.
struct Shape {
  std::string name;
  std::unique_ptr<ccd::Body> body;   // cdist
  truth::TruthBody truth;            // ground truth (own FCL geometry)
  std::shared_ptr<fcl::CollisionGeometryd> fcl_obbrss, fcl_rss;  // for FCL's continuousCollide
  Vec3 center = Vec3::Zero();  // bounding centre (body coordinates)
  double radius = 0.0;
  bool slab = false;  // a thin box: placed with its normal toward the moving body
};

template <typename BV>
std::shared_ptr<fcl::CollisionGeometryd> fclMesh(const cdist::Mesh& m, double scale) {
  auto model = std::make_shared<fcl::BVHModel<BV>>();
  std::vector<fcl::Vector3d> v;
  std::vector<fcl::Triangle> t;
  for (const Vec3& p : m.vertices) v.push_back(scale * p);
  for (const auto& f : m.triangles) t.emplace_back(f[0], f[1], f[2]);
  model->beginModel(static_cast<int>(t.size()), static_cast<int>(v.size()));
  model->addSubModel(v, t);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

/// A real model scaled so that its bounding radius is `radius` (scale = radius / its own, or
/// `fixed_scale` when > 0).
std::unique_ptr<Shape> meshShape(const std::string& name, const std::string& path, double radius, double fixed_scale = 0.0) {
  const cdist::Mesh mesh = cdist::loadMesh(path);
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.vertices) box.extend(p);
  double r0 = 0.0;
  for (const Vec3& p : mesh.vertices) r0 = std::max(r0, (p - box.center()).norm());
  const double scale = fixed_scale > 0 ? fixed_scale : radius / r0;
  auto s = std::make_unique<Shape>();
  s->name = name;
  s->body = std::make_unique<ccd::Body>(ccd::Body::mesh(mesh, scale));
  s->truth = truth::meshBody(path, scale);
  s->fcl_obbrss = fclMesh<fcl::OBBRSSd>(mesh, scale);
  s->fcl_rss = fclMesh<fcl::RSSd>(mesh, scale);
  s->center = scale * box.center();
  s->radius = scale * r0;
  return s;
}

std::unique_ptr<Shape> boxShape(const std::string& name, const Vec3& sides, bool slab) {
  auto s = std::make_unique<Shape>();
  s->name = name;
  s->body = std::make_unique<ccd::Body>(ccd::Body::box(sides));
  s->truth = truth::boxBody(sides);
  s->fcl_obbrss = s->fcl_rss = std::make_shared<fcl::Boxd>(sides);
  s->radius = 0.5 * sides.norm();
  s->slab = slab;
  return s;
}

std::unique_ptr<Shape> capsuleShape(const std::string& name, double r, double l) {
  auto s = std::make_unique<Shape>();
  s->name = name;
  s->body = std::make_unique<ccd::Body>(ccd::Body::capsule(r, l));
  s->truth = truth::capsuleBody(r, l);
  s->fcl_obbrss = s->fcl_rss = std::make_shared<fcl::Capsuled>(r, l);
  s->radius = r + 0.5 * l;
  return s;
}

struct PairSetup {
  std::string name;
  Shape* a;  // moving
  Shape* b;  // static
  std::unique_ptr<ccd::CcdChecker> checker;
  bool ca_all = true;  // FCL's conservative advancement on every scene it can express, or on one per cell
  int per_speed = 20;  // scenes per angular speed (times --scale)
};

/// Results of one method on one scene.
struct Answer {
  bool run = false;
  bool collides = false;
  double toc = 1.0;
  int distance_calls = 0;
  int iterations = 0;
  int reused_steps = 0;
  double seconds = 0.0;
};

// 0, 1: the plain loop with each bound (CcdOptions::swept_sets, reuse_distances,
// relative_motion, periodicity and triangle_slabs off: turns depend on the bound alone);
// 2–4: FCL; 5: the library's default (displacement bound with all of those on); 6: the plain
// loop with the displacement bound and distance reuse (what the bound allows and μ cannot do:
// see CcdOptions::reuse_distances).
const char* kMethods[] = {"displacement", "trajectory", "fcl_ca_obbrss", "fcl_ca_rss", "fcl_naive1000",
                          "displacement_default", "displacement_reuse"};
constexpr int kMethodCount = 7;
constexpr int kDefault = 5;
constexpr int kReuse = 6;
constexpr int kRepeats = 3;
// Scene placements. "mix": the obstacle close (two thirds: the bounding balls overlap by up
// to 43 % of the sum of their radii or are up to 3 % apart) or far (a third: 28–98 % of the
// sum apart). "broadphase": the obstacle's bounding
// ball one to two moving-body radii away from the moving body's — the pairs a swept-volume
// broadphase hands to the narrow phase for a spinning body (its sweep reaches about η + |d|
// from the axis), most of them free. Generated after the mix with their own random stream,
// so the mix is the same with and without them.
const char* kPlacements[] = {"mix", "broadphase"};  // timed runs of the fast methods (cdist, FCL naive); the fastest counts

struct Row {
  std::string pair;
  int speed = 0;  // bucket index
  double theta = 0.0;
  std::string cls;
  int placement = 0;  // 0: the main mix; 1: broadphase near-passes (see kPlacements)
  truth::TruthResult truth;
  double truth_seconds = 0.0;
  Answer m[kMethodCount];
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}
Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

}  // namespace

int main(int argc, char** argv) {
  double scale = 1.0;
  std::string csv_path = "ccd_bench.csv";
  bool fcl_ca = true;
  bool broadphase = true;
  std::string only_pair;
  std::uint64_t seed = 4;
  bool in_place = false;     // spins without a slide along the axis (their configuration repeats)
  bool periodicity = true;   // the default method's CcdOptions::periodicity
  double offset = 0.0;       // every scene placed this far from the origin (--offset)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scale" && i + 1 < argc) scale = std::stod(argv[++i]);
    else if (a == "--csv" && i + 1 < argc) csv_path = argv[++i];
    else if (a == "--seed" && i + 1 < argc) seed = std::stoull(argv[++i]);
    else if (a == "--no-fcl-ca") fcl_ca = false;
    else if (a == "--no-broadphase") broadphase = false;
    else if (a == "--pair" && i + 1 < argc) only_pair = argv[++i];
    else if (a == "--in-place") in_place = true;
    else if (a == "--no-periodicity") periodicity = false;
    else if (a == "--offset" && i + 1 < argc) offset = std::stod(argv[++i]);
    else {
      std::cerr << "usage: ccd_bench [--scale X] [--csv FILE] [--no-fcl-ca] [--no-broadphase] [--seed S] [--pair NAME]\n"
                   "                 [--in-place] [--no-periodicity] [--offset X]\n";
      return a == "--help" ? 0 : 2;
    }
  }
  const std::vector<std::pair<std::string, double>> speeds = {
      {"pi/8", kPi / 8}, {"pi/4", kPi / 4}, {"pi/2", kPi / 2}, {"pi", kPi},
      {"2pi", 2 * kPi},  {"4pi", 4 * kPi},  {"8pi", 8 * kPi},  {"20pi", 20 * kPi}};
  const double tolerance = 1e-4;
  if (offset != 0.0) fcl_ca = false;
  // The frame that places the scenes for --offset: a fixed direction and turn.
  const Pose far_frame = Pose(Eigen::Translation3d(offset * Vec3(0.48, -0.6, 0.64))) *
                         Pose(Eigen::AngleAxisd(0.7, Vec3(0.36, 0.48, 0.8)));
  truth::TruthOptions truth_options;
  if (offset != 0.0) truth_options.distance_error = 1e-9 + 1e-14 * std::abs(offset);

  std::vector<std::unique_ptr<Shape>> shapes;
  std::vector<PairSetup> pairs;
  auto need = [&](const std::string& name) {
    const std::string p = cdist::testing::findRealMesh(name);
    if (p.empty()) std::cerr << "skipping pairs with " << cdist::testing::missingMeshMessage(name) << "\n";
    return p;
  };
  auto add = [&](std::unique_ptr<Shape> s) {
    shapes.push_back(std::move(s));
    return shapes.back().get();
  };
  try {
    const auto t_load = std::chrono::steady_clock::now();
    Shape* slab = add(boxShape("slab", Vec3(3.0, 3.0, 0.05), true));
    Shape* box = add(boxShape("box", Vec3(1.2, 0.7, 0.35), false));
    Shape* capsule = add(capsuleShape("capsule", 0.12, 1.6));
    const std::string dragon = need("dragon_res3.ply"), bunny = need("bunny00.off"), arma = need("armadillo.off");
    const std::string robot = need("alpha/parasol_alpha1.6/geometries/alpharobot.obj");
    const std::string obst = need("alpha/parasol_alpha1.6/geometries/alphaobstacle.obj");
    Shape* sb = bunny.empty() ? nullptr : add(meshShape("bunny00", bunny, 1.0));
    const std::string dragon4 = need("dragon_res4.ply"), bunny_low = need("bunny_lowres.ply");
    Shape* sbl = bunny_low.empty() ? nullptr : add(meshShape("bunny_lowres", bunny_low, 1.0));
    if (!dragon4.empty() && sbl)
      pairs.push_back({"dragon_res4-bunny_lowres", add(meshShape("dragon_res4", dragon4, 1.0)), sbl, nullptr, true, 20});
    if (!dragon.empty() && sb)
      pairs.push_back({"dragon_res3-bunny00", add(meshShape("dragon_res3", dragon, 1.0)), sb, nullptr, false, 8});
    if (!arma.empty()) pairs.push_back({"armadillo-slab", add(meshShape("armadillo", arma, 1.0)), slab, nullptr, false, 20});
    if (!robot.empty() && !obst.empty()) {
      Shape* ra = add(meshShape("alpha_robot", robot, 1.0));
      // the obstacle with the robot's scale factor (radius 1 for the robot)
      const cdist::Mesh rm = cdist::loadMesh(robot);
      Eigen::AlignedBox3d rb;
      for (const Vec3& p : rm.vertices) rb.extend(p);
      double r0 = 0.0;
      for (const Vec3& p : rm.vertices) r0 = std::max(r0, (p - rb.center()).norm());
      pairs.push_back({"alpha_robot-obstacle", ra, add(meshShape("alpha_obstacle", obst, 0.0, 1.0 / r0)), nullptr, true, 30});
    }
    pairs.push_back({"box-slab", box, slab, nullptr, true, 40});
    if (sbl) pairs.push_back({"capsule-bunny_lowres", capsule, sbl, nullptr, true, 20});
    for (PairSetup& p : pairs) p.checker = std::make_unique<ccd::CcdChecker>(*p.a->body, *p.b->body);
    std::fprintf(stderr, "models loaded and preprocessed in %.1f s\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count());
  } catch (const cdist::Error& e) {
    std::cerr << "ccd_bench: " << e.what() << "\n";
    return 2;
  }

  std::mt19937_64 rng_mix(seed), rng_broad(seed + 1000);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Row> rows;
  const auto t_all = std::chrono::steady_clock::now();
  for (int placement = 0; placement < (broadphase ? 2 : 1); ++placement) {
    for (PairSetup& p : pairs) {
      std::mt19937_64& rng = placement ? rng_broad : rng_mix;
      if (!only_pair.empty() && p.name != only_pair) continue;
      const auto t_pair = std::chrono::steady_clock::now();
      for (std::size_t si = 0; si < speeds.size(); ++si) {
        const int count = std::max(1, static_cast<int>(std::lround(scale * p.per_speed)));
        for (int k = 0; k < count; ++k) {
          // --- the scene: A's bounding centre at the origin, B around it, A on a screw -------------
          truth::TruthScene ts;
          ts.tolerance = tolerance;
          ts.a = p.a->truth;
          ts.b = p.b->truth;
          Pose qa, qb;
          truth::TruthMotion ma;
          double theta = 0.0;
          Vec3 axis_point, axis_dir;
          double d = 0.0;
          for (int attempt = 0;; ++attempt) {
            const Eigen::Quaterniond ra = randomRotation(rng), rb = randomRotation(rng);
            qa = Pose::Identity();
            qa.linear() = ra.toRotationMatrix();
            qa.translation() = -(ra * p.a->center);
            const Vec3 u = randomUnit(rng);
            // a third of the scenes far (bounding balls apart by up to their radii), the rest close
            const bool far = U(rng) < 1.0 / 3.0;
            const double gap = far ? 1.5 + 2.0 * U(rng) : -0.5 + 1.3 * U(rng);  // relative to the bounding radii
            // broadphase: the balls' gap is 1 to 2 radii of A
            // (drawn only there: the mix's random stream stays as it was)
            const double broad_gap = placement ? p.a->radius * (1.0 + U(rng)) : 0.0;
            qb = Pose::Identity();
            if (p.b->slab) {  // slab normal toward A
              const Eigen::Quaterniond to_u = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), u);
              qb.linear() = (to_u * Eigen::AngleAxisd(2 * kPi * U(rng), Vec3::UnitZ())).toRotationMatrix();
              qb.translation() = u * (placement ? p.a->radius + broad_gap + 0.5 * p.b->body->parameters().z()
                                                : p.a->radius * (0.7 + 0.6 * gap));
            } else {
              qb.linear() = rb.toRotationMatrix();
              qb.translation() = u * (placement ? p.a->radius + p.b->radius + broad_gap
                                                : (p.a->radius + p.b->radius) * (0.75 + 0.35 * gap)) -
                                 rb * p.b->center;
            }
            theta = speeds[si].second * (1.0 - 0.04 * U(rng)) * (U(rng) < 0.5 ? -1.0 : 1.0);
            axis_dir = randomUnit(rng);
            axis_point = 0.4 * p.a->radius * Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5) * 2.0;
            d = p.a->radius * (1.6 * U(rng) - 0.8);
            if (in_place) d = 0.0;  // (drawn all the same: the scenes stay those of the mix otherwise)
            ts.a.pose = qa;
            ts.b.pose = qb;
            ts.a.motion = truth::screwMotion(axis_point, axis_dir, theta, d);
            ts.b.motion = truth::staticMotion();
            bool contact = false;
            truth::separationAt(ts, 0.0, &contact);
            if (!contact || attempt > 50) break;  // not in contact at τ = 0
          }
          if (offset != 0.0) {  // the same scene, placed far from the origin
            qa = far_frame * qa, qb = far_frame * qb;
            axis_point = far_frame * axis_point, axis_dir = far_frame.linear() * axis_dir;
            ts.a.pose = qa, ts.b.pose = qb;
            ts.a.motion = truth::screwMotion(axis_point, axis_dir, theta, d);
          }
          Row row;
          row.pair = p.name;
          row.speed = static_cast<int>(si);
          row.theta = theta;
          row.placement = placement;
          const auto t0 = std::chrono::steady_clock::now();
          row.truth = truth::groundTruth(ts, truth_options);
          row.truth_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          row.cls = row.truth.collides ? "hit" : (row.truth.min_distance <= 0.1 * p.a->radius ? "free near" : "free far");

          // --- cdist, both bounds ---------------------------------------------------------------------
          const ccd::Motion cm_a = ccd::Motion::screw(qa, axis_point, axis_dir, theta, d);
          const ccd::Motion cm_b = ccd::Motion::stationary(qb);
          for (int m : {0, 1, kDefault, kReuse}) {
            ccd::CcdOptions o;
            o.bound = m == 1 ? ccd::BoundKind::Trajectory : ccd::BoundKind::Displacement;
            o.swept_sets = m == kDefault;
            o.reuse_distances = m == kDefault || m == kReuse;
            o.relative_motion = m == kDefault;  // (B is static here: it would never step longer)
            o.periodicity = m == kDefault && periodicity;
            o.triangle_slabs = m == kDefault;
            o.tolerance = tolerance;
            o.max_iterations = 100000;
            ccd::CcdResult r;
            Answer& a = row.m[m];
            a.seconds = 1e300;
            for (int rep = 0; rep < kRepeats; ++rep) {  // the fastest of a few runs: the machine is shared
              const auto q0 = std::chrono::steady_clock::now();
              r = p.checker->query(cm_a, cm_b, o);
              a.seconds = std::min(a.seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - q0).count());
            }
            a.run = true;
            a.collides = r.collides;
            a.toc = r.collides ? r.toc : 1.0;
            a.distance_calls = r.distance_calls;
            a.iterations = r.iterations;
            a.reused_steps = r.reused_steps;
          }
          // --- FCL, where it can express the motion (|θ| < π) -----------------------------------------
          if (std::abs(theta) < kPi) {
            const Pose qa1 = ts.a.motion.worldMotion(1.0) * qa;
            for (int m = 2; m <= 4; ++m) {
              if (m < 4 && (!fcl_ca || placement > 0 || (!p.ca_all && k > 0))) continue;
              const auto* ga = (m == 3 ? p.a->fcl_rss : p.a->fcl_obbrss).get();
              const auto* gb = (m == 3 ? p.b->fcl_rss : p.b->fcl_obbrss).get();
              // FCL 0.7's conservative advancement of a primitive against a mesh crashes (a null
              // BV in ShapeMeshConservativeAdvancementTraversalNode); mesh-first order works.
              const bool swap = p.a->body->kind() != ccd::ShapeKind::Mesh && p.b->body->kind() == ccd::ShapeKind::Mesh;
              const FclMethod fm = m == 4 ? FclMethod::NaiveScrew : FclMethod::CaScrew;
              const int budget = m == 4 ? 1000 : 10000;
              cdist::bench::FclCcdAnswer f;
              f.seconds = 1e300;
              for (int rep = 0; rep < (m == 4 ? kRepeats : 1); ++rep) {
                const auto g = swap ? cdist::bench::fclContinuous(gb, qb, qb, ga, qa, qa1, fm, budget, tolerance)
                                    : cdist::bench::fclContinuous(ga, qa, qa1, gb, qb, qb, fm, budget, tolerance);
                const double best = std::min(f.seconds, g.seconds);
                f = g;
                f.seconds = best;
              }
              Answer& a = row.m[m];
              a.run = true;
              a.collides = f.collides;
              a.toc = f.toc;
              a.seconds = f.seconds;
            }
          }
          rows.push_back(std::move(row));
        }
      }
      std::fprintf(stderr, "%-22s %4zu scenes so far, %.1f s for this pair\n", p.name.c_str(), rows.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t_pair).count());
    }
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();

  // --- CSV: one row per scene and method -------------------------------------------------------------
  {
    std::ofstream csv(csv_path);
    csv << "pair,placement,speed,theta,class,truth_collides,truth_toc_lo,truth_toc_hi,truth_min_distance,truth_grazing,"
           "truth_samples,truth_seconds,method,collides,toc,distance_calls,iterations,seconds,missed,late,reused_steps\n";
    for (const Row& r : rows)
      for (int m = 0; m < kMethodCount; ++m) {
        const Answer& a = r.m[m];
        if (!a.run) continue;
        const bool missed = r.truth.collides && !a.collides;
        const bool late = r.truth.collides && a.collides && a.toc > r.truth.toc_hi;
        char buf[512];
        std::snprintf(buf, sizeof buf, "%s,%s,%s,%.17g,%s,%d,%.17g,%.17g,%.17g,%d,%lld,%.6g,%s,%d,%.17g,%d,%d,%.6g,%d,%d,%d\n",
                      r.pair.c_str(), kPlacements[r.placement], speeds[r.speed].first.c_str(), r.theta, r.cls.c_str(), r.truth.collides,
                      r.truth.toc_lo, r.truth.toc_hi, r.truth.min_distance, r.truth.grazing,
                      static_cast<long long>(r.truth.samples), r.truth_seconds, kMethods[m], a.collides, a.toc,
                      a.distance_calls, a.iterations, a.seconds, missed, late, a.reused_steps);
        csv << buf;
      }
  }

  // --- tables ------------------------------------------------------------------------------------------
  std::printf("# CCD benchmark: %zu scenes (seed %llu, scale %g), tolerance %g, %g from the origin; %.1f s\n",
              rows.size(), static_cast<unsigned long long>(seed), scale, tolerance, offset, total_s);
  std::printf("# evals: distance evaluations of the loop (one per step: bounding-ball bound or full distance);\n"
              "# full: full distance calls (BVH / GJK); ms: time per query; med / p90; 1-step: settled with one\n"
              "# evaluation; missed: truth hits reported free; late: toc > true first contact (> toc_hi);\n"
              "# ratio: trajectory / displacement medians. FCL columns: scenes with |rotation| < pi only.\n\n");
  const char* classes[] = {"free far", "free near", "hit", "all"};
  // Calls emit(speed label, class, rows of the group) for every speed × class group of one
  // placement, then once for all speeds together (class "all" only); empty groups are skipped.
  const auto forEachGroup = [&](int placement, const auto& emit) {
    for (std::size_t si = 0; si <= speeds.size(); ++si)
      for (const char* cls : classes) {
        const bool all_speeds = si == speeds.size();
        if (all_speeds && std::string(cls) != "all") continue;
        std::vector<const Row*> group;
        for (const Row& r : rows)
          if (r.placement == placement && (all_speeds || r.speed == static_cast<int>(si)) &&
              (std::string(cls) == "all" || r.cls == cls))
            group.push_back(&r);
        if (!group.empty()) emit(all_speeds ? std::string("all") : speeds[si].first, cls, group);
      }
  };
  for (int placement = 0; placement < (broadphase ? 2 : 1); ++placement) {
    std::printf("\n### Placement: %s\n\n", kPlacements[placement]);
    std::printf("| speed | class | n | disp evals | traj evals | evals ratio | disp full | traj full | full ratio | disp ms | traj ms | "
                "disp 1-step | traj 1-step | disp missed/late | traj missed/late | FCL n | CA-OBBRSS ms | CA-OBBRSS missed/late | "
                "CA-RSS missed/late | naive ms | naive missed/late |\n");
    std::printf("|---|---|---:|---|---|---:|---|---|---:|---|---|---:|---:|---|---|---:|---:|---|---|---:|---|\n");
    forEachGroup(placement, [&](const std::string& sp, const char* cls, const std::vector<const Row*>& group) {
        std::vector<double> calls[2], evals[2], ms[2], fms[3];
        const int n = static_cast<int>(group.size());
        int one[2] = {0, 0}, miss[kMethodCount] = {0}, late[kMethodCount] = {0}, fn = 0;
        for (const Row* row : group) {
          const Row& r = *row;
          for (int m = 0; m < kMethodCount; ++m) {
            const Answer& a = r.m[m];
            if (!a.run) continue;
            if (m < 2) {
              calls[m].push_back(a.distance_calls);
              evals[m].push_back(a.iterations);
              ms[m].push_back(1e3 * a.seconds);
              one[m] += a.iterations <= 1;
            } else if (m <= 4) {
              fms[m - 2].push_back(1e3 * a.seconds);
            }
            miss[m] += r.truth.collides && !a.collides;
            late[m] += r.truth.collides && a.collides && a.toc > r.truth.toc_hi;
          }
          fn += r.m[4].run;
        }
        auto ratio = [](double t, double d) { return d > 0 ? t / d : (t > 0 ? INFINITY : 1.0); };
        std::printf("| %s | %s | %d | %.0f / %.0f | %.0f / %.0f | %.2f | %.0f / %.0f | %.0f / %.0f | %.2f | %.3f / %.3f | %.3f / %.3f | %.0f%% | %.0f%% | %d / %d | %d / %d | %d | ",
                    sp.c_str(), cls, n, quantile(evals[0], 0.5), quantile(evals[0], 0.9), quantile(evals[1], 0.5),
                    quantile(evals[1], 0.9), ratio(quantile(evals[1], 0.5), quantile(evals[0], 0.5)),
                    quantile(calls[0], 0.5), quantile(calls[0], 0.9), quantile(calls[1], 0.5),
                    quantile(calls[1], 0.9), ratio(quantile(calls[1], 0.5), quantile(calls[0], 0.5)),
                    quantile(ms[0], 0.5), quantile(ms[0], 0.9), quantile(ms[1], 0.5), quantile(ms[1], 0.9),
                    100.0 * one[0] / n, 100.0 * one[1] / n, miss[0], late[0], miss[1], late[1], fn);
        if (fn > 0)
          std::printf("%.3g | %d / %d | %d / %d | %.3f | %d / %d |\n", quantile(fms[0], 0.5), miss[2], late[2], miss[3], late[3],
                      quantile(fms[2], 0.5), miss[4], late[4]);
        else
          std::printf("– | – | – | – | – |\n");
      });
  }

  // --- targets --------------------------------------------------------------------------------------------
  int placement_now = 0;
  auto callsOf = [&](int m, auto pred, bool full) {
    std::vector<double> v;
    for (const Row& r : rows)
      if (r.placement == placement_now && pred(r)) v.push_back(full ? r.m[m].distance_calls : r.m[m].iterations);
    return v;
  };
  auto medianCalls = [&](int m, auto pred, bool full) { return quantile(callsOf(m, pred, full), 0.5); };
  auto meanCalls = [&](int m, auto pred, bool full) {
    const std::vector<double> v = callsOf(m, pred, full);
    double sum = 0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / v.size();
  };
  auto ratioText = [](double t, double d) {
    char b[64];
    if (d == 0 && t == 0) std::snprintf(b, sizeof b, "– (both 0)");
    else std::snprintf(b, sizeof b, "%.2f", t / std::max(1.0, d));
    return std::string(b);
  };
  int missed_ours = 0, late_ours = 0;
  for (const Row& r : rows)
    for (int m : {0, 1, kDefault, kReuse}) {
      missed_ours += r.truth.collides && !r.m[m].collides;
      late_ours += r.truth.collides && r.m[m].collides && r.m[m].toc > r.truth.toc_hi;
    }
  auto rot_ge_pi = [&](const Row& r) { return speeds[r.speed].second >= kPi; };
  auto free_ge_4pi = [&](const Row& r) { return speeds[r.speed].second >= 4 * kPi && !r.truth.collides; };
  std::printf("\n## Targets\n");
  std::printf("- missed collisions / late tocs, both bounds (plain loop), the displacement bound with distance reuse, "
              "and the library default, all %zu scenes: %d / %d (target 0 / 0)\n",
              rows.size(), missed_ours, late_ours);
  for (int m : {0, 1, kReuse}) {
    // How early the reported tocs are: the truth's lower bracket minus the toc, on hits.
    std::vector<double> early;
    for (const Row& r : rows)
      if (r.truth.collides && r.m[m].collides) early.push_back(r.truth.toc_lo - r.m[m].toc);
    std::printf("- %s tocs on the %zu hits: earlier than the truth's lower bracket by median %.2g, at most %.2g\n",
                kMethods[m], early.size(), quantile(early, 0.5), early.empty() ? 0.0 : *std::max_element(early.begin(), early.end()));
  }
  for (placement_now = 0; placement_now < (broadphase ? 2 : 1); ++placement_now) {
    for (int full = 0; full < 2; ++full) {
      const char* what = full ? "full distance calls" : "distance evaluations";
      const double c_pi_d = medianCalls(0, rot_ge_pi, full), c_pi_t = medianCalls(1, rot_ge_pi, full);
      const double c_4_d = medianCalls(0, free_ge_4pi, full), c_4_t = medianCalls(1, free_ge_4pi, full);
      std::printf("- [%s] median %s, rotation >= pi: displacement %.0f, trajectory %.0f: ratio %s (target >= 2); "
                  "means %.2f / %.2f\n",
                  kPlacements[placement_now], what, c_pi_d, c_pi_t, ratioText(c_pi_t, c_pi_d).c_str(),
                  meanCalls(0, rot_ge_pi, full), meanCalls(1, rot_ge_pi, full));
      std::printf("- [%s] median %s, free and rotation >= 4pi: displacement %.0f, trajectory %.0f: ratio %s (target >= 5); "
                  "means %.2f / %.2f\n",
                  kPlacements[placement_now], what, c_4_d, c_4_t, ratioText(c_4_t, c_4_d).c_str(),
                  meanCalls(0, free_ge_4pi, full), meanCalls(1, free_ge_4pi, full));
    }
    // The same targets with distance reuse (CcdOptions::reuse_distances), which only the
    // displacement bound allows: evaluations only (a reused step evaluates no distance).
    const double r_pi = medianCalls(kReuse, rot_ge_pi, false), r_4 = medianCalls(kReuse, free_ge_4pi, false);
    const double t_pi = medianCalls(1, rot_ge_pi, false), t_4 = medianCalls(1, free_ge_4pi, false);
    std::printf("- [%s] with distance reuse, median distance evaluations, rotation >= pi: displacement %.0f, trajectory "
                "%.0f: ratio %s (target >= 2); means %.2f / %.2f\n",
                kPlacements[placement_now], r_pi, t_pi, ratioText(t_pi, r_pi).c_str(), meanCalls(kReuse, rot_ge_pi, false),
                meanCalls(1, rot_ge_pi, false));
    std::printf("- [%s] with distance reuse, median distance evaluations, free and rotation >= 4pi: displacement %.0f, "
                "trajectory %.0f: ratio %s (target >= 5); means %.2f / %.2f\n",
                kPlacements[placement_now], r_4, t_4, ratioText(t_4, r_4).c_str(), meanCalls(kReuse, free_ge_4pi, false),
                meanCalls(1, free_ge_4pi, false));
  }
  // Distance reuse against the plain loop, both with the displacement bound, and against μ.
  for (placement_now = 0; placement_now < (broadphase ? 2 : 1); ++placement_now) {
    std::printf("\n### Distance reuse (plain loop + reuse_distances) vs the plain loop, placement %s\n\n",
                kPlacements[placement_now]);
    std::printf("| speed | class | n | reuse evals | plain disp evals | plain traj evals | traj / reuse evals | reused steps | "
                "reuse ms | plain disp ms | reuse full | plain disp full | missed/late (reuse) |\n");
    std::printf("|---|---|---:|---|---|---|---:|---|---|---|---|---|---|\n");
    forEachGroup(placement_now, [&](const std::string& sp, const char* cls, const std::vector<const Row*>& group) {
        std::vector<double> ev[3], reused, ms2[2], full2[2];
        const int n = static_cast<int>(group.size());
        int miss = 0, late = 0;
        for (const Row* row : group) {
          const Row& r = *row;
          const Answer& u = r.m[kReuse];
          ev[0].push_back(u.iterations), ev[1].push_back(r.m[0].iterations), ev[2].push_back(r.m[1].iterations);
          reused.push_back(u.reused_steps);
          ms2[0].push_back(1e3 * u.seconds), ms2[1].push_back(1e3 * r.m[0].seconds);
          full2[0].push_back(u.distance_calls), full2[1].push_back(r.m[0].distance_calls);
          miss += r.truth.collides && !u.collides;
          late += r.truth.collides && u.collides && u.toc > r.truth.toc_hi;
        }
        std::printf("| %s | %s | %d | %.0f / %.0f | %.0f / %.0f | %.0f / %.0f | %.2f | %.0f / %.0f | %.3f / %.3f | %.3f / %.3f | "
                    "%.0f / %.0f | %.0f / %.0f | %d / %d |\n",
                    sp.c_str(), cls, n, quantile(ev[0], 0.5), quantile(ev[0], 0.9),
                    quantile(ev[1], 0.5), quantile(ev[1], 0.9), quantile(ev[2], 0.5), quantile(ev[2], 0.9),
                    quantile(ev[2], 0.5) / std::max(1.0, quantile(ev[0], 0.5)), quantile(reused, 0.5), quantile(reused, 0.9),
                    quantile(ms2[0], 0.5), quantile(ms2[0], 0.9), quantile(ms2[1], 0.5), quantile(ms2[1], 0.9),
                    quantile(full2[0], 0.5), quantile(full2[0], 0.9), quantile(full2[1], 0.5), quantile(full2[1], 0.9), miss,
                    late);
      });
  }
  // The library's default (displacement bound and the swept-set certificate) against the plain
  // loop with either bound: the same scenes.
  for (placement_now = 0; placement_now < (broadphase ? 2 : 1); ++placement_now) {
    std::printf("\n### Library default (swept sets on) vs the plain loop, placement %s\n\n", kPlacements[placement_now]);
    std::printf("| speed | class | n | default evals | plain disp evals | plain traj evals | default ms | plain disp ms | "
                "default 1-step | traj / default evals | missed/late (default) |\n");
    std::printf("|---|---|---:|---|---|---|---|---|---:|---:|---|\n");
    forEachGroup(placement_now, [&](const std::string& sp, const char* cls, const std::vector<const Row*>& group) {
        std::vector<double> ev[3], ms3[2];
        const int n = static_cast<int>(group.size());
        int one = 0, miss = 0, late = 0;
        for (const Row* row : group) {
          const Row& r = *row;
          const Answer& d = r.m[kDefault];
          ev[0].push_back(d.iterations), ev[1].push_back(r.m[0].iterations), ev[2].push_back(r.m[1].iterations);
          ms3[0].push_back(1e3 * d.seconds), ms3[1].push_back(1e3 * r.m[0].seconds);
          one += d.iterations <= 1;
          miss += r.truth.collides && !d.collides;
          late += r.truth.collides && d.collides && d.toc > r.truth.toc_hi;
        }
        std::printf("| %s | %s | %d | %.0f / %.0f | %.0f / %.0f | %.0f / %.0f | %.3f / %.3f | %.3f / %.3f | %.0f%% | %.2f | %d / %d |\n",
                    sp.c_str(), cls, n, quantile(ev[0], 0.5), quantile(ev[0], 0.9),
                    quantile(ev[1], 0.5), quantile(ev[1], 0.9), quantile(ev[2], 0.5), quantile(ev[2], 0.9),
                    quantile(ms3[0], 0.5), quantile(ms3[0], 0.9), quantile(ms3[1], 0.5), quantile(ms3[1], 0.9),
                    100.0 * one / n, quantile(ev[2], 0.5) / std::max(1.0, quantile(ev[0], 0.5)), miss, late);
      });
  }
  std::printf("\n| pair | FCL scenes | disp ms med | naive1000 ms med | naive/disp | CA-OBBRSS ms med | CA/disp | 1 BVH distance ms (truth avg) | disp med / distance call |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const PairSetup& p : pairs) {
    std::vector<double> dms, dms_all, nms, cms, per_call;
    for (const Row& r : rows) {
      if (r.pair != p.name || r.placement != 0) continue;
      dms_all.push_back(1e3 * r.m[0].seconds);
      if (r.truth.samples > 0) per_call.push_back(1e3 * r.truth_seconds / r.truth.samples);
      if (!r.m[4].run) continue;
      dms.push_back(1e3 * r.m[0].seconds);
      nms.push_back(1e3 * r.m[4].seconds);
      if (r.m[2].run) cms.push_back(1e3 * r.m[2].seconds);
    }
    const double call = quantile(per_call, 0.5);
    std::printf("| %s | %zu | %.3f | %.3f | %.1f | %.3g | %.0f | %.3f | %.2f |\n", p.name.c_str(), nms.size(), quantile(dms, 0.5),
                quantile(nms, 0.5), quantile(nms, 0.5) / quantile(dms, 0.5), quantile(cms, 0.5),
                quantile(cms, 0.5) / quantile(dms, 0.5), call, quantile(dms_all, 0.5) / call);
  }
  std::printf("\nCSV: %s\n", csv_path.c_str());
  return 0;
}
