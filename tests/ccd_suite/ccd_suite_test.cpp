// The rotating CCD regression suite: every scene of expected.json (written by
// ccd_suite_generate from the independent ground truth, tests/ccd_truth) is run through the
// conservative-advancement loop with both bounds, and each answer is checked:
//  - a collision the ground truth finds is never reported free (no false negative);
//  - the reported time of contact (or last safe time) is never later than the true first
//    contact (≤ the truth's upper bracket toc_hi);
//  - the distance at the reported time of contact is ≤ the tolerance (measured with FCL at
//    the pose computed by the ground truth's own motion code);
//  - "free" only when the ground truth says free; "unresolved" never (the budget is ample).
// Scenes with a real model (the alpha puzzle) skip when the model is absent.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <cdist/ccd/ccd.hpp>
#include <cdist/ccd/scene.hpp>

#include "ground_truth.hpp"
#include "support/mesh_paths.hpp"

namespace {

using nlohmann::json;

struct Case {
  json expected;
  cdist::ccd::BoundKind bound;
};

std::string suiteDir() { return std::string(CDIST_SOURCE_DIR) + "/tests/ccd_suite/"; }

std::vector<Case> cases() {
  std::ifstream in(suiteDir() + "expected.json");
  std::vector<Case> out;
  if (!in) return out;
  const json all = json::parse(in);
  for (const json& e : all.at("scenes"))
    for (auto bound : {cdist::ccd::BoundKind::Displacement, cdist::ccd::BoundKind::Trajectory})
      out.push_back({e, bound});
  return out;
}

/// The scene file a case loads; a temporary copy is deleted when the case ends.
class ResolvedScene {
 public:
  ResolvedScene(std::string path, bool temporary) : path_(std::move(path)), temporary_(temporary) {}
  ResolvedScene(const ResolvedScene&) = delete;
  ResolvedScene& operator=(const ResolvedScene&) = delete;
  ~ResolvedScene() {
    if (temporary_) std::remove(path_.c_str());
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool temporary_;
};

/// The scene file to load: the committed one, or (for a real model found elsewhere, e.g. in
/// $CDIST_MESH_DIR) a copy whose mesh paths point at the model found. "" when absent.
ResolvedScene resolveScene(const json& e) {
  const std::string path = suiteDir() + e.at("scene").get<std::string>();
  if (!e.contains("real_model")) return ResolvedScene(path, false);
  std::ifstream in(path);
  json scene = json::parse(in);
  bool ok = true;
  for (const char* body : {"a", "b"}) {
    if (!scene[body].contains("mesh")) continue;
    const std::string rel = scene[body]["mesh"].get<std::string>();
    if (cdist::testing::fileExists(suiteDir() + "scenes/" + rel)) {  // the copy lives elsewhere: absolute paths
      scene[body]["mesh"] = suiteDir() + "scenes/" + rel;
      continue;
    }
    const std::size_t at = rel.find("alpha/");
    const std::string found = at == std::string::npos ? "" : cdist::testing::findRealMesh(rel.substr(at));
    if (found.empty()) ok = false;
    scene[body]["mesh"] = found;
  }
  if (!ok) return ResolvedScene("", false);
  // One copy per process: ctest runs the displacement and trajectory cases of a scene in
  // parallel processes, and a shared name let one truncate the file while the other read it.
  const std::string copy = ::testing::TempDir() + "ccd_suite_" + std::to_string(std::hash<std::string>{}(path)) + "_" +
                           std::to_string(::getpid()) + ".json";
  std::ofstream(copy) << scene.dump();
  return ResolvedScene(copy, true);
}

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.expected.at("scene").get<std::string>() << " (" << cdist::ccd::toString(c.bound) << ")";
}

class CcdSuite : public ::testing::TestWithParam<Case> {};

TEST_P(CcdSuite, AgreesWithGroundTruth) {
  const json& e = GetParam().expected;
  const ResolvedScene resolved = resolveScene(e);
  const std::string& path = resolved.path();
  if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage(e.value("real_model", std::string("?")));
  const cdist::ccd::Scene scene = cdist::ccd::loadScene(path);
  const cdist::truth::TruthScene truth = cdist::truth::loadTruthScene(path);
  cdist::ccd::CcdOptions options;
  options.bound = GetParam().bound;
  options.tolerance = scene.tolerance;
  options.max_iterations = scene.max_iterations;
  const cdist::ccd::CcdChecker checker(scene.a.body, scene.b.body);
  const cdist::ccd::CcdResult r = checker.query(scene.a.motion, scene.b.motion, options);

  const bool truth_collides = e.at("collides").get<bool>();
  const double toc_hi = e.at("toc_hi").get<double>();
  std::printf("  %-34s %-12s truth %s [%.9f, %.9f]  loop %s toc %.9f  iterations %d  distance calls %d\n",
              e.at("scene").get<std::string>().c_str(), cdist::ccd::toString(options.bound),
              truth_collides ? "hit " : "free", e.at("toc_lo").get<double>(), toc_hi, cdist::ccd::toString(r.status),
              r.collides ? r.toc : 1.0, r.iterations, r.distance_calls);

  if (truth_collides) {
    EXPECT_TRUE(r.collides) << "FALSE NEGATIVE: the ground truth finds contact in [" << e.at("toc_lo") << ", "
                            << toc_hi << "] and the loop reports " << cdist::ccd::toString(r.status);
    if (r.collides) {
      EXPECT_LE(r.toc, toc_hi + 1e-12) << "LATE time of contact: true first contact ≤ " << toc_hi;
    }
  }
  EXPECT_NE(r.status, cdist::ccd::CcdStatus::Unresolved) << "iteration budget spent at " << r.toc;
  if (r.status == cdist::ccd::CcdStatus::Contact || r.status == cdist::ccd::CcdStatus::InitialContact) {
    const double d = cdist::truth::separationAt(truth, r.toc, nullptr);
    EXPECT_LE(d, options.tolerance * (1 + 1e-9) + 1e-9) << "distance at the reported toc " << r.toc << " exceeds the tolerance";
    if (r.status == cdist::ccd::CcdStatus::InitialContact) {
      EXPECT_EQ(r.toc, 0.0);
    }
  }
  if (r.status == cdist::ccd::CcdStatus::Free) {
    EXPECT_FALSE(truth_collides);
  }
  if (!truth_collides && e.at("min_distance_lower").get<double>() > options.tolerance * (1 + 1e-6) &&
      !e.at("grazing").get<bool>()) {
    EXPECT_EQ(r.status, cdist::ccd::CcdStatus::Free) << "the ground truth proves distance ≥ " << e.at("min_distance_lower");
  }
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.expected.at("scene").get<std::string>();
  s = s.substr(s.find('/') + 1);
  s = s.substr(0, s.rfind('.'));
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s + "_" + cdist::ccd::toString(info.param.bound);
}

INSTANTIATE_TEST_SUITE_P(Scenes, CcdSuite, ::testing::ValuesIn(cases()), caseName);

TEST(CcdSuiteFiles, ExpectationsArePresentAndCertified) {
  const std::vector<Case> all = cases();
  ASSERT_GE(all.size(), 2u * 40u) << "tests/ccd_suite/expected.json missing or short: run ccd_suite_generate";
  for (const Case& c : all) {
    EXPECT_FALSE(c.expected.at("exhausted").get<bool>()) << c.expected.at("scene");
  }
}

}  // namespace
