// The pieces of the particle_filter backend: random streams, the worker
// pool and the shared path tree.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "slam_plugins/particle_path.h"
#include "slam_plugins/random_stream.h"
#include "slam_plugins/worker_pool.h"

using namespace slam_plugins;
using wheelchair_hw::Pose2D;

TEST(RandomStream, IsKeyedAndRepeatable) {
  RandomStream a(1, 2, 3), b(1, 2, 3), c(1, 2, 4), d(2, 2, 3);
  bool differs_c = false, differs_d = false;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    differs_c = differs_c || x != c.next();
    differs_d = differs_d || x != d.next();
  }
  EXPECT_TRUE(differs_c);
  EXPECT_TRUE(differs_d);
}

TEST(RandomStream, UniformAndNormalHaveTheRightMoments) {
  RandomStream r(42);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    su2 += u * u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
  EXPECT_NEAR(sn4 / n, 3.0, 0.06);  // Gaussian kurtosis
  RandomStream s(7);
  double s2 = 0;
  for (int i = 0; i < n; ++i) s2 += std::pow(s.normal(0.3), 2);
  EXPECT_NEAR(std::sqrt(s2 / n), 0.3, 0.003);
}

TEST(WorkerPool, RunsEveryIterationOnceWithAnyThreadCount) {
  for (int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (std::size_t n : {0u, 1u, 3u, 100u, 1000u}) {
      std::vector<std::atomic<int>> hits(n);
      for (auto& h : hits) h = 0;
      pool.run(n, [&](std::size_t i) { ++hits[i]; });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << threads << " threads, n " << n;
    }
  }
}

TEST(WorkerPool, RethrowsAnIterationsExceptionAndStaysUsable) {
  WorkerPool pool(3);
  EXPECT_THROW(pool.run(50, [](std::size_t i) {
    if (i == 17) throw std::runtime_error("iteration 17");
  }), std::runtime_error);
  std::atomic<int> count{0};
  pool.run(64, [&](std::size_t) { ++count; });
  EXPECT_EQ(count.load(), 64);
}

TEST(ParticlePath, SharesHistoryBetweenCopies) {
  ParticlePath a;
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.size(), 0u);
  for (int i = 0; i < 5; ++i) a.push(Pose2D(i, 0, 0));
  ParticlePath b = a;  // a resampled copy
  EXPECT_TRUE(a.sameHead(b));
  EXPECT_EQ(ParticlePath::countNodes({&a, &b}), 5u);
  a.push(Pose2D(10, 1, 0));
  b.push(Pose2D(20, 2, 0));
  b.push(Pose2D(21, 2, 0));
  EXPECT_FALSE(a.sameHead(b));
  EXPECT_EQ(a.size(), 6u);
  EXPECT_EQ(b.size(), 7u);
  EXPECT_EQ(a.commonLength(b), 5u);
  EXPECT_EQ(b.commonLength(a), 5u);
  EXPECT_EQ(ParticlePath::countNodes({&a, &b}), 8u);  // 5 shared + 1 + 2
  const std::vector<Pose2D> pa = a.poses(), pb = b.poses();
  ASSERT_EQ(pa.size(), 6u);
  ASSERT_EQ(pb.size(), 7u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(pa[i].x, i);
    EXPECT_EQ(pb[i].x, i);
  }
  EXPECT_EQ(pa[5].x, 10);
  EXPECT_EQ(pb[5].x, 20);
  EXPECT_EQ(pb[6].x, 21);
  EXPECT_EQ(a.back().x, 10);
  // Dropping a branch frees it; the other keeps the shared part.
  a = ParticlePath();
  EXPECT_EQ(ParticlePath::countNodes({&a, &b}), 7u);
  EXPECT_EQ(b.poses()[2].x, 2);
}

TEST(ParticlePath, FreesAVeryLongPathWithoutDeepRecursion) {
  ParticlePath p;
  for (int i = 0; i < 2000000; ++i) p.push(Pose2D(i, 0, 0));
  ParticlePath q = p;
  q.push(Pose2D(-1, 0, 0));
  EXPECT_EQ(q.size(), 2000001u);
  p = ParticlePath();  // q still holds everything
  EXPECT_EQ(q.poses()[1999999].x, 1999999);
  q = ParticlePath();  // two million nodes go: would overflow the stack if freed recursively
  EXPECT_TRUE(q.empty());
}
