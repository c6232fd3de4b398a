// ccd_suite_generate: writes the rotating CCD regression suite (scene files + expected results
// from the independent ground truth, tests/ccd_truth) into a folder, deterministically (fixed
// seed; the same files on every run).
//
//   ccd_suite_generate <source>/tests/ccd_suite
//
// writes scenes/NAME.json and expected.json. Scenes that use a real model (../shared/meshes)
// are written only when it is found; their expectation is then computed from it.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include "ground_truth.hpp"

using nlohmann::ordered_json;
using cdist::Vec3;

namespace {

const double kPi = 3.14159265358979323846;

ordered_json v3(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }
ordered_json pose(const Vec3& t, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return ordered_json::array({t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()});
}
Eigen::Quaterniond aa(double angle, const Vec3& axis) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())); }
ordered_json screw(const Vec3& p, const Vec3& d, double angle, double translation = 0.0) {
  return {{"type", "screw"}, {"axis_point", v3(p)}, {"axis_direction", v3(d)}, {"angle", angle}, {"translation", translation}};
}
ordered_json linAng(const Vec3& c, const Vec3& v, const Vec3& w) {
  return {{"type", "linear_angular"}, {"center", v3(c)}, {"velocity", v3(v)}, {"angular_velocity", v3(w)}};
}
ordered_json screwTo(const ordered_json& end) { return {{"type", "screw_to"}, {"pose", end}}; }
ordered_json box(const Vec3& s) { return {{"box", v3(s)}}; }
ordered_json sphere(double r) { return {{"sphere", r}}; }
ordered_json capsule(double r, double l) { return {{"capsule", {r, l}}}; }
ordered_json cylinder(double r, double l) { return {{"cylinder", {r, l}}}; }
ordered_json mesh(const std::string& rel, double scale = 1.0) {
  ordered_json j = {{"mesh", rel}};
  if (scale != 1.0) j["scale"] = scale;
  return j;
}
ordered_json placed(ordered_json shape, const ordered_json& p, const ordered_json& motion = nullptr) {
  shape["pose"] = p;
  if (!motion.is_null()) shape["motion"] = motion;
  return shape;
}

struct Suite {
  std::string dir;
  ordered_json expected = ordered_json::array();
  int written = 0;

  /// Writes one scene, runs the ground truth on it and records the expectation.
  void add(const std::string& name, const std::string& what, const ordered_json& a, const ordered_json& b,
           const std::string& real_model = "", double tolerance = 1e-4) {
    ordered_json scene = {{"a", a}, {"b", b}, {"tolerance", tolerance}, {"max_iterations", 100000}};
    const std::string file = "scenes/" + name + ".json";
    {
      std::ofstream out(dir + "/" + file);
      out << scene.dump(2) << "\n";
    }
    const cdist::truth::TruthScene ts = cdist::truth::loadTruthScene(dir + "/" + file);
    const cdist::truth::TruthResult r = cdist::truth::groundTruth(ts);
    ordered_json e = {{"scene", file},       {"what", what},
                      {"collides", r.collides}, {"toc_lo", r.toc_lo},
                      {"toc_hi", r.toc_hi},  {"grazing", r.grazing},
                      {"exhausted", r.exhausted}, {"min_distance", r.min_distance},
                      {"min_distance_lower", r.min_distance_lower}, {"truth_samples", r.samples}};
    if (!real_model.empty()) e["real_model"] = real_model;
    expected.push_back(e);
    ++written;
    std::printf("%-34s collides=%d toc=[%.12f, %.12f] grazing=%d min_d=%.3g samples=%lld\n", name.c_str(),
                r.collides, r.toc_lo, r.toc_hi, r.grazing, r.min_distance, static_cast<long long>(r.samples));
  }
};

/// The separation of two bodies at τ = 0 (scene written to a scratch file beside the scenes).
double startGap(const std::string& dir, const ordered_json& a, const ordered_json& b) {
  const std::string tmp = dir + "/scenes/.start_gap.json";
  std::ofstream(tmp) << ordered_json{{"a", a}, {"b", b}}.dump();
  const double d = cdist::truth::separationAt(cdist::truth::loadTruthScene(tmp), 0.0, nullptr);
  std::remove(tmp.c_str());
  return d;
}

/// The angle about z (in the xy plane) of a mesh's vertex farthest from the z axis.
double farthestAngleAboutZ(const std::string& path) {
  double best = -1.0, angle = 0.0;
  for (const Vec3& p : cdist::loadMesh(path).vertices)
    if (std::hypot(p.x(), p.y()) > best) best = std::hypot(p.x(), p.y()), angle = std::atan2(p.y(), p.x());
  return angle;
}

/// η of a mesh about the z axis through the origin (its largest distance to that line).
double etaAboutZ(const std::string& path, double scale = 1.0) {
  double eta = 0.0;
  for (const Vec3& p : cdist::loadMesh(path).vertices) eta = std::max(eta, scale * std::hypot(p.x(), p.y()));
  return eta;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: ccd_suite_generate <source>/tests/ccd_suite\n";
    return 2;
  }
  Suite s;
  s.dir = argv[1];
  const std::string src = s.dir + "/../..";
  const std::string knot = "../../../meshes/torus_knot.ply", tet = "../../../meshes/tetrahedron.obj",
                    cube = "../../../meshes/cube.off";
  const std::string alpha_rel = "alpha/parasol_alpha1.6/geometries/";
  const std::string real = "../../../../shared/meshes/";
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto unit = [&] {
    Vec3 v;
    do v = Vec3(U(rng), U(rng), U(rng));
    while (v.norm() < 0.1 || v.norm() > 1.0);
    return Vec3(v.normalized());
  };
  try {
    // --- primitives: a sphere on a circle of radius 3 meets a sphere at angle alpha ------------
    for (const auto& [name, theta, alpha] : std::vector<std::tuple<std::string, double, double>>{
             {"sphere_circle_slow_pi8", kPi / 8, 0.37}, {"sphere_circle_pi", kPi, 2.5},
             {"sphere_circle_4pi", 4 * kPi, 1.5 * kPi}, {"sphere_circle_20pi", 20 * kPi, 1.7 * kPi},
             {"sphere_circle_neg_2pi", -2 * kPi, 0.5 * kPi}, {"sphere_circle_slow_miss", kPi / 8, 1.0}})
      s.add(name, "sphere on a circle (screw about z) toward a sphere on that circle",
            placed(sphere(0.5), pose(Vec3(3, 0, 0)), screw(Vec3::Zero(), Vec3::UnitZ(), theta)),
            placed(sphere(0.5), pose(Vec3(3 * std::cos(alpha), 3 * std::sin(alpha), 0))));

    // --- thin obstacles: a spinning rod's tip crosses a thin plate; start and end poses clear --
    for (const auto& [name, theta] : std::vector<std::pair<std::string, double>>{
             {"rod_thin_plate_2pi", 2 * kPi}, {"rod_thin_plate_20pi", 20 * kPi}, {"rod_thin_plate_pi", kPi}})
      s.add(name, "capsule rod spinning about x; its tip sweeps through a 1 cm plate (both end poses clear)",
            placed(capsule(0.05, 4.0), pose(Vec3::Zero()), screw(Vec3::Zero(), Vec3::UnitX(), theta)),
            placed(box(Vec3(1, 0.01, 1)), pose(Vec3(0, -1.5, 0.4), aa(kPi / 2, Vec3::UnitZ()) * aa(0.2, Vec3::UnitX()))));
    s.add("fast_box_through_slab", "box translating 100 units and spinning 6π through a 1 cm slab",
          placed(box(Vec3(0.2, 0.3, 0.1)), pose(Vec3(0.3, 0, 50)), linAng(Vec3(0.3, 0, 50), Vec3(0, 0.5, -100), Vec3(0, 6 * kPi, 0))),
          placed(box(Vec3(4, 4, 0.01)), pose(Vec3::Zero())));
    s.add("fast_cylinder_through_slab", "cylinder tumbling 20π while crossing a thin slab",
          placed(cylinder(0.1, 0.5), pose(Vec3(0, 0, 3)), linAng(Vec3(0, 0, 3), Vec3(0.1, 0, -6), Vec3(20 * kPi, 0, 0))),
          placed(box(Vec3(4, 4, 0.005)), pose(Vec3::Zero())));

    // --- grazing: a spinning body passes a wall at a known gap ----------------------------------
    // A body turning ≥ 2π about z comes within exactly (wall − η) of the wall plane x = wall.
    {
      const double eta = etaAboutZ(src + "/meshes/torus_knot.ply");
      // start with the farthest vertex pointing away from the wall (clear at τ = 0)
      const Eigen::Quaterniond away = aa(kPi - farthestAngleAboutZ(src + "/meshes/torus_knot.ply"), Vec3::UnitZ());
      for (const auto& [name, gap, theta] : std::vector<std::tuple<std::string, double, double>>{
               {"knot_wall_gap_1e-3_2pi", 1e-3, 2 * kPi}, {"knot_wall_gap_2e-4_2pi", 2e-4, 2 * kPi},
               {"knot_wall_gap_5e-5_2pi", 5e-5, 2 * kPi}, {"knot_wall_gap_2e-4_20pi", 2e-4, 20 * kPi},
               {"knot_wall_overlap_1e-4_2pi", -1e-4, 2 * kPi}, {"knot_wall_overlap_1e-3_20pi", -1e-3, 20 * kPi}})
        s.add(name, "torus knot spinning about z past a wall at a known gap (grazing)",
              placed(mesh(knot), pose(Vec3::Zero(), away), screw(Vec3::Zero(), Vec3::UnitZ(), theta)),
              placed(box(Vec3(1, 40, 40)), pose(Vec3(eta + gap + 0.5, 0, 0))));
      const double re = std::sqrt(2.0) * 0.5;  // corner of a unit box about its centre axis z
      for (const auto& [name, gap] : std::vector<std::pair<std::string, double>>{
               {"box_corner_wall_gap_3e-4", 3e-4}, {"box_corner_wall_gap_5e-5", 5e-5}, {"box_corner_wall_overlap_2e-4", -2e-4}})
        s.add(name, "unit box spinning 2π about z; corner circle of radius √2/2 passes a wall",
              placed(box(Vec3(1, 1, 1)), pose(Vec3::Zero()), screw(Vec3::Zero(), Vec3::UnitZ(), 2 * kPi)),
              placed(box(Vec3(1, 40, 40)), pose(Vec3(re + gap + 0.5, 0, 0))));
      s.add("sphere_near_miss_2e-4", "sphere passing another at 2e-4 on a straight line while spinning",
            placed(sphere(1.0), pose(Vec3(-5, 2.0002, 0)), linAng(Vec3(-5, 2.0002, 0), Vec3(10, 0, 0), Vec3(0, 0, 9))),
            placed(sphere(1.0), pose(Vec3::Zero())));
    }

    // --- touching / overlapping at t = 0 --------------------------------------------------------
    s.add("initial_overlap_boxes", "overlapping boxes at t = 0, one spinning",
          placed(box(Vec3(1, 1, 1)), pose(Vec3(0.5, 0, 0)), screw(Vec3(0.5, 0, 0), Vec3::UnitZ(), 3 * kPi)),
          placed(box(Vec3(1, 1, 1)), pose(Vec3::Zero())));
    s.add("initial_touch_sphere_box", "sphere resting on a box face (gap 0) at t = 0, moving away",
          placed(sphere(0.5), pose(Vec3(0, 0, 1.0)), linAng(Vec3(0, 0, 1.0), Vec3(0, 0, 1), Vec3(2, 0, 0))),
          placed(box(Vec3(1, 1, 1)), pose(Vec3::Zero())));
    s.add("initial_overlap_knot_capsule", "capsule through the torus knot's tube at t = 0",
          placed(mesh(knot), pose(Vec3::Zero()), screw(Vec3::Zero(), Vec3::UnitY(), kPi / 3)),
          placed(capsule(0.3, 8.0), pose(Vec3::Zero(), aa(kPi / 2, Vec3::UnitX()))));

    // --- both bodies moving -----------------------------------------------------------------------
    s.add("both_capsules_spinning", "two capsules each spinning 4π about their own axes, drifting together",
          placed(capsule(0.1, 2.0), pose(Vec3(-2, 0, 0)), linAng(Vec3(-2, 0, 0), Vec3(1.2, 0, 0), Vec3(0, 4 * kPi, 0))),
          placed(capsule(0.1, 2.0), pose(Vec3(2, 0, 0.5)), linAng(Vec3(2, 0, 0.5), Vec3(-1.2, 0, 0), Vec3(4 * kPi, 0, 0))));
    s.add("spinner_20pi_approached", "box spinning 20π in place while a sphere drifts into its swept disk",
          placed(box(Vec3(2, 0.1, 0.1)), pose(Vec3::Zero()), screw(Vec3::Zero(), Vec3::UnitZ(), 20 * kPi)),
          placed(sphere(0.2), pose(Vec3(0, 3, 0)), linAng(Vec3(0, 3, 0), Vec3(0, -2.5, 0), Vec3::Zero())));
    s.add("knots_both_screw", "two torus knots on screws about parallel axes",
          placed(mesh(knot), pose(Vec3(-3, 0, 0)), screw(Vec3(-3, 0, 0), Vec3(0.2, 0.1, 1), 3 * kPi, 1.0)),
          placed(mesh(knot), pose(Vec3(4, 0.3, 0), aa(0.7, Vec3::UnitX())), screw(Vec3(4.5, 0, 0), Vec3(0, 0.1, 1), -2 * kPi, 0.5)));
    s.add("knots_both_miss", "two torus knots spinning 20π far apart",
          placed(mesh(knot), pose(Vec3(-5, 0, 0)), screw(Vec3(-5, 0, 0), Vec3::UnitZ(), 20 * kPi)),
          placed(mesh(knot), pose(Vec3(6, 0, 0)), screw(Vec3(6, 0, 0), Vec3::UnitX(), 20 * kPi)));

    // --- meshes vs primitives, screw_to and linear_angular ----------------------------------------
    s.add("tet_spin_40pi_sphere_far", "tetrahedron spinning 40π far from a sphere",
          placed(mesh(tet), pose(Vec3::Zero()), screw(Vec3(0.25, 0.25, 0.25), Vec3(1, 2, 3), 40 * kPi)),
          placed(sphere(0.5), pose(Vec3(3, 0, 0))));
    s.add("cube_mesh_tumbling_slab", "cube mesh tumbling 8π through a thin slab",
          placed(mesh(cube, 0.3), pose(Vec3(0, 0, 4)), linAng(Vec3(0, 0, 4), Vec3(0, 0, -8), Vec3(8 * kPi, 3, 0))),
          placed(box(Vec3(3, 3, 0.01)), pose(Vec3::Zero())));
    s.add("knot_screw_to_box_hit", "torus knot screw_to (0.9π) onto a box",
          placed(mesh(knot), pose(Vec3(-4, 0, 0)), screwTo(pose(Vec3(1, 0.5, 0), aa(0.9 * kPi, Vec3(1, 1, 0))))),
          placed(box(Vec3(1, 3, 3)), pose(Vec3(2.5, 0, 0))));
    s.add("knot_screw_to_box_miss", "torus knot screw_to (0.6π) past a box",
          placed(mesh(knot), pose(Vec3(-4, 0, 0)), screwTo(pose(Vec3(-3, 3, 0), aa(0.6 * kPi, Vec3(0, 0, 1))))),
          placed(box(Vec3(1, 3, 3)), pose(Vec3(4, 0, 0))));
    s.add("knot_vs_cylinder_spin", "torus knot spinning 4π about a tilted axis near a cylinder",
          placed(mesh(knot), pose(Vec3::Zero()), screw(Vec3(0.3, 0, 0), Vec3(0.3, 1, 0.2), 4 * kPi)),
          placed(cylinder(0.3, 3.0), pose(Vec3(4.2, 0, 0))));
    s.add("knot_vs_sphere_linear_angular", "torus knot translating and spinning 2π toward a sphere",
          placed(mesh(knot), pose(Vec3(-6, 0, 0)), linAng(Vec3(-6, 0, 0), Vec3(7, 0.5, 0), Vec3(0, 0, 2 * kPi))),
          placed(sphere(0.4), pose(Vec3(2, 0, 0))));

    // --- spins in place past a fixture inside the swept cylinder (the configuration repeats) -----
    // A capsule tilted by 45° spinning 2000 rad (318 turns) about z: at height z its axis is |z|
    // from the spin axis. A small box at (0.7, 0, 0.5) is passed at ≈ 0.021 on every turn; one
    // at (0, 0.56, 0.5) is hit in the first turn.
    for (const auto& [name, where, what] : std::vector<std::tuple<std::string, Vec3, std::string>>{
             {"capsule_spin_318_turns_past_fixture", Vec3(0.7, 0, 0.5), "passes a small box at ≈ 0.021 on every turn"},
             {"capsule_spin_318_turns_hits_fixture", Vec3(0, 0.56, 0.5), "hits a small box in its first turn"}})
      s.add(name, "tilted capsule spinning 318 turns in place; " + what,
            placed(capsule(0.05, 2.0), pose(Vec3::Zero(), aa(kPi / 4, Vec3::UnitY())), screw(Vec3::Zero(), Vec3::UnitZ(), 2000.0)),
            placed(box(Vec3(0.1, 0.1, 0.1)), pose(where)));

    // --- randomised primitive pairs (fixed seed) --------------------------------------------------
    const std::vector<std::function<ordered_json()>> shapes = {
        [&] { return box(Vec3(0.4 + 0.6 * std::abs(U(rng)), 0.2 + std::abs(U(rng)), 0.1 + 0.5 * std::abs(U(rng)))); },
        [&] { return sphere(0.2 + 0.4 * std::abs(U(rng))); },
        [&] { return capsule(0.05 + 0.2 * std::abs(U(rng)), 0.5 + 1.5 * std::abs(U(rng))); },
        [&] { return cylinder(0.1 + 0.3 * std::abs(U(rng)), 0.3 + std::abs(U(rng))); }};
    const double turns[] = {kPi / 8, kPi / 2, kPi, 2 * kPi, 4 * kPi, 20 * kPi};
    for (int i = 0; i < 24; ++i) {
      const ordered_json sa = shapes[i % 4](), sb = shapes[(i / 4) % 4]();
      const Vec3 ca = 1.5 * unit(), cb = 1.5 * unit();
      const double theta = turns[i % 6] * (i % 2 ? -1 : 1);
      const ordered_json ma = i % 3 == 0 ? screw(ca + 0.3 * unit(), unit(), theta, 0.5 * U(rng))
                                         : linAng(ca, 1.5 * U(rng) * unit(), theta * unit());
      const ordered_json mb = i % 4 == 0 ? linAng(cb, 1.0 * unit(), 0.5 * theta * unit()) : ordered_json(nullptr);
      s.add("random_primitives_" + std::to_string(i), "random primitive pair, fixed seed",
            placed(sa, pose(ca, aa(3 * U(rng), unit())), ma), placed(sb, pose(cb, aa(3 * U(rng), unit())), mb));
    }

    // --- the alpha puzzle (real model: written only when found) -----------------------------------
    const std::string robot = real + alpha_rel + "alpharobot.obj", obstacle = real + alpha_rel + "alphaobstacle.obj";
    if (std::ifstream(s.dir + "/scenes/" + robot).good()) {
      const Vec3 obst_at(11.0899, 9.00906, 4.8664);
      for (int i = 0; i < 10; ++i) {
        const double theta = turns[i % 6] * (i % 2 ? -1 : 1);
        ordered_json a, b = placed(mesh(obstacle), pose(obst_at));
        do {  // a start pose clear of the obstacle, turning about a point near the robot
          const Vec3 c = obst_at + Vec3(6 * U(rng), 6 * U(rng), 6 * U(rng));
          a = placed(mesh(robot), pose(c, aa(3 * U(rng), unit())),
                     linAng(c + Vec3(0.5 * U(rng), 0.5 * U(rng), 0), 3 * U(rng) * unit(), theta * unit()));
        } while (startGap(s.dir, a, b) < 0.05);
        s.add("alpha_robot_" + std::to_string(i), "alpha puzzle robot turning near the obstacle", a, b,
              alpha_rel + "alpharobot.obj");
      }
      // grazing against a wall: exactly like the knot wall above
      const double eta = etaAboutZ(s.dir + "/scenes/" + robot);
      const Eigen::Quaterniond away = aa(kPi - farthestAngleAboutZ(s.dir + "/scenes/" + robot), Vec3::UnitZ());
      for (const auto& [name, gap] : std::vector<std::pair<std::string, double>>{
               {"alpha_robot_wall_gap_3e-4", 3e-4}, {"alpha_robot_wall_overlap_1e-4", -1e-4}})
        s.add(name, "alpha robot spinning 2π about z past a wall at a known gap",
              placed(mesh(robot), pose(Vec3::Zero(), away), screw(Vec3::Zero(), Vec3::UnitZ(), 2 * kPi)),
              placed(box(Vec3(1, 400, 400)), pose(Vec3(eta + gap + 0.5, 0, 0))), alpha_rel + "alpharobot.obj");
    } else {
      std::cerr << "alpha puzzle not found: its scenes are not written\n";
    }
    std::ofstream out(s.dir + "/expected.json");
    out << ordered_json{{"generated_by", "ccd_suite_generate tests/ccd_suite (see tests/ccd_suite/README.md)"},
                        {"scenes", s.expected}}
               .dump(1)
        << "\n";
  } catch (const cdist::Error& e) {
    std::cerr << "ccd_suite_generate: " << e.what() << "\n";
    return 2;
  }
  std::printf("%d scenes\n", s.written);
  return 0;
}
