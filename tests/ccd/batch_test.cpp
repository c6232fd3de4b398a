// The batch calls (ccdBatch) and the loop they share (ccd/src/parallel_for.hpp): every query
// runs exactly once whatever the batch size and thread count, slow batches still use several
// threads, exceptions reach the caller from either phase, a failing query is named while the
// others are answered, and the warm-started form equals one-by-one warm queries.
#include <cdist/ccd/ccd.hpp>
#include <cdist/error.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "parallel_for.hpp"
#include "support/box_drops.hpp"
#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::at;

constexpr double kPi = 3.14159265358979323846;

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  for (std::size_t count : {0u, 1u, 2u, 3u, 17u, 1000u, 20000u})
    for (unsigned threads : {0u, 1u, 2u, 4u, 64u}) {
      std::vector<std::atomic<int>> runs(count);
      for (auto& r : runs) r = 0;
      detail::parallelFor(count, threads, [&](std::size_t i) {
        // Enough work per index that large counts reach the threaded phase.
        volatile double x = 0;
        for (int k = 0; k < 200; ++k) x = x + std::sqrt(double(i + k));
        ++runs[i];
      });
      for (std::size_t i = 0; i < count; ++i)
        ASSERT_EQ(runs[i], 1) << "count " << count << ", threads " << threads << ", index " << i;
    }
}

// Work that is worth sharing (2 ms per index) is shared: more than one thread runs it.
TEST(ParallelFor, SlowWorkUsesSeveralThreads) {
  std::mutex m;
  std::set<std::thread::id> ids;
  detail::parallelFor(8, 2, [&](std::size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::lock_guard<std::mutex> lock(m);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(ids.size(), 2u);
}

// An exception from the first index (still on the calling thread alone) and from the last
// index of slow work (other threads running) both reach the caller.
TEST(ParallelFor, ExceptionsReachTheCaller) {
  EXPECT_THROW(detail::parallelFor(100, 2, [](std::size_t i) {
    if (i == 0) throw std::runtime_error("first");
  }), std::runtime_error);
  std::atomic<int> ran{0};
  EXPECT_THROW(detail::parallelFor(20, 2, [&](std::size_t i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++ran;
    if (i == 19) throw std::runtime_error("last");
  }), std::runtime_error);
  EXPECT_GE(ran, 1);
}

void expectSame(const CcdResult& got, const CcdResult& want, const std::string& what) {
  EXPECT_EQ(got.status, want.status) << what;
  EXPECT_EQ(got.iterations, want.iterations) << what;
  EXPECT_EQ(got.distance_calls, want.distance_calls) << what;
  if (want.collides) {
    EXPECT_EQ(got.toc, want.toc) << what;
    EXPECT_EQ(got.point_a, want.point_a) << what;
    EXPECT_EQ(got.normal, want.normal) << what;
  }
}

// Batches of every size from 1 (one pair, the cheap case that stays on the calling thread)
// to 3,000 (shared), both forms, equal to one-by-one queries.
TEST(CcdBatch, EqualsOneByOneAtEverySize) {
  std::mt19937_64 rng(7);
  const CcdChecker checker(Body::box(Vec3(0.4, 0.3, 0.2)), Body::box(Vec3(3, 3, 0.1)));
  const std::vector<CcdQuery> queries = testing::boxDrops(rng, 3000);
  std::vector<CcdResult> one(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) one[i] = checker.query(queries[i].a, queries[i].b);
  int collided = 0;
  for (const auto& r : one) collided += r.collides;
  EXPECT_GT(collided, 100);
  EXPECT_LT(collided, 2900);
  const std::vector<const CcdChecker*> checkers(queries.size(), &checker);
  for (std::size_t n : {1u, 2u, 5u, 64u, 3000u}) {
    std::vector<CcdResult> batch(n), multi(n);
    ccdBatch(checker, queries.data(), n, batch.data());
    ccdBatch(checkers.data(), queries.data(), n, multi.data(), CcdOptions{}, 2);
    for (std::size_t i = 0; i < n; ++i) {
      expectSame(batch[i], one[i], "batch of " + std::to_string(n) + ", query " + std::to_string(i));
      expectSame(multi[i], one[i], "pairs batch of " + std::to_string(n) + ", query " + std::to_string(i));
    }
  }
}

// A dynamics engine's loop: several pairs (box, mesh, capsule against a slab) stepped
// together, each with its warm start, equal to stepping each pair alone with its own.
TEST(CcdBatch, WarmStartedStepsEqualOneByOne) {
  std::mt19937_64 rng(11);
  const Body slab = Body::box(Vec3(3, 3, 0.1));
  std::vector<CcdChecker> pairs;
  for (int k = 0; k < 12; ++k) {
    Body mover = k % 3 == 0   ? Body::box(Vec3(0.4, 0.3, 0.2))
                 : k % 3 == 1 ? Body::mesh(testing::jaggedOctahedron(rng, 0.3))
                              : Body::capsule(0.1, 0.4);
    pairs.emplace_back(std::move(mover), slab);
  }
  std::vector<const CcdChecker*> checkers;
  for (const auto& c : pairs) checkers.push_back(&c);
  std::vector<CcdWarmStart> batch_warm(pairs.size()), alone_warm(pairs.size());
  std::vector<Pose> poses(pairs.size());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& q : poses) q = at(0.5 * u(rng), 0.5 * u(rng), 0.8 + 0.2 * u(rng));
  int contacts = 0;
  for (int step = 0; step < 30; ++step) {
    std::vector<CcdQuery> queries;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      queries.push_back({Motion::linearAngular(poses[k], poses[k].translation(), Vec3(0.01 * u(rng), 0, -0.05),
                                               Vec3(0.5 * u(rng), 0.5 * u(rng), 2.0 * u(rng))),
                         Motion::stationary(at(0, 0, 0))});
    std::vector<CcdResult> out(pairs.size());
    ccdBatch(checkers.data(), queries.data(), queries.size(), out.data(), batch_warm.data());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const CcdResult alone = pairs[k].query(queries[k].a, queries[k].b, CcdOptions{}, alone_warm[k]);
      const std::string what = "step " + std::to_string(step) + ", pair " + std::to_string(k);
      expectSame(out[k], alone, what);
      EXPECT_EQ(batch_warm[k].support_a, alone_warm[k].support_a) << what;
      EXPECT_EQ(batch_warm[k].triangle_a, alone_warm[k].triangle_a) << what;
      contacts += out[k].collides;
      // The engine moves the body to its end pose (or, after a contact, leaves it resting).
      if (!out[k].collides) poses[k] = queries[k].a.poseAt(1.0);
    }
  }
  EXPECT_GT(contacts, 0);
}

// One pair of 64 placed 1e5 from the origin, where the default tolerance is below the rounding
// margin once it nears contact: the batch throws an error naming that query, and every other
// pair still gets its answer (the batch used to stop, leaving most results unwritten).
TEST(CcdBatch, OneFailingQueryIsNamedAndTheOthersAreAnswered) {
  Mesh dumbbell = testing::boxMesh(Vec3(0.1, 0.1, 0.1), Vec3(-0.15, 0, 0));
  const Mesh other = testing::boxMesh(Vec3(0.1, 0.1, 0.1), Vec3(0.15, 0, 0));
  for (const auto& t : other.triangles) dumbbell.triangles.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
  dumbbell.vertices.insert(dumbbell.vertices.end(), other.vertices.begin(), other.vertices.end());
  const CcdChecker checker(Body::mesh(dumbbell), Body::box(Vec3(10, 10, 1)));
  std::vector<CcdQuery> queries;
  for (int i = 0; i < 64; ++i) {
    const Vec3 offset = i == 7 ? Vec3(1e10, 1e10, 1e10) : Vec3(0.01 * i, 0, 0);
    const Pose start = at(offset.x(), offset.y(), offset.z() + 0.1);
    queries.push_back({Motion::linearAngular(start, start.translation(), Vec3(0, 0, -0.2), Vec3(0.5, 0.3, 0.1 * i)),
                       Motion::stationary(at(offset.x(), offset.y(), offset.z() - 0.5))});
  }
  EXPECT_THROW(checker.query(queries[7].a, queries[7].b), Error);
  for (unsigned threads : {1u, 2u}) {
    std::vector<CcdResult> out(queries.size());
    for (auto& r : out) r.iterations = -1;  // not written
    try {
      ccdBatch(checker, queries.data(), queries.size(), out.data(), CcdOptions{}, threads);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("query 7: CCD tolerance", 0), 0u) << e.what();
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    }
    int contacts = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      if (i == 7) continue;
      expectSame(out[i], checker.query(queries[i].a, queries[i].b), "query " + std::to_string(i));
      contacts += out[i].status == CcdStatus::Contact;
    }
    EXPECT_EQ(contacts, 63) << threads;
  }
}

TEST(CcdBatch, BadOptionsThrowFromTheBatch) {
  const CcdChecker checker(Body::sphere(0.5), Body::sphere(0.5));
  const std::vector<CcdQuery> queries(10, CcdQuery{Motion::stationary(at(0, 0, 0)), Motion::stationary(at(2, 0, 0))});
  std::vector<CcdResult> out(queries.size());
  CcdOptions bad;
  bad.tolerance = -1;
  EXPECT_THROW(ccdBatch(checker, queries.data(), queries.size(), out.data(), bad), Error);
}

// A null entry among the checkers is that query's error, not a crash.
TEST(CcdBatch, ANullCheckerIsThatQuerysError) {
  const CcdChecker checker(Body::sphere(0.5), Body::sphere(0.5));
  const CcdChecker* checkers[3] = {&checker, nullptr, &checker};
  const std::vector<CcdQuery> queries(3, CcdQuery{Motion::stationary(at(0, 0, 0)), Motion::stationary(at(2, 0, 0))});
  CcdResult out[3];
  try {
    ccdBatch(checkers, queries.data(), 3, out);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("query 1: the checker is null"), std::string::npos) << e.what();
  }
  EXPECT_EQ(out[2].status, CcdStatus::Free);  // the others are answered
}

}  // namespace
}  // namespace cdist::ccd
