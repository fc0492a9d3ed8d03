#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wheelchair_sim/no_odometry_noise.h"
#include "wheelchair_sim/probabilistic_odometry_noise.h"
#include "wheelchair_sim/thesis_odometry_noise.h"

using namespace wheelchair_sim;
using wheelchair_hw::Pose2D;

namespace {
struct Stats {
  double mean = 0.0, stddev = 0.0;
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.stddev += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(s.stddev / (v.size() - 1));
  return s;
}

constexpr int kSamples = 200000;
}  // namespace

TEST(ThesisOdometryNoise, ScaleAndSigmasMatchEquations46) {
  const ThesisOdometryNoise noise;
  Random random(123);
  // Several increments, including sideways and rotation-only ones.
  const Pose2D increments[] = {{0.004, 0.0, 0.0}, {0.004, 0.001, 0.003}, {0.0, 0.0, 0.003}, {-0.002, 0.0005, -0.001}};
  for (const Pose2D& d : increments) {
    std::vector<double> xs, ys, ts;
    for (int i = 0; i < kSamples; ++i) {
      const Pose2D n = noise.apply(d, random);
      xs.push_back(n.x);
      ys.push_back(n.y);
      ts.push_back(n.theta);
    }
    const double ax = std::fabs(d.x), ay = std::fabs(d.y), at = std::fabs(d.theta);
    const double sx = 0.2 * ax + 0.06 * ay + 0.2 * at;
    const double sy = 0.2 * ay + 0.06 * ax + 0.2 * at;
    const double st = 0.2 * at + 0.2 * std::sqrt(d.x * d.x + d.y * d.y);
    const Stats x = stats(xs), y = stats(ys), t = stats(ts);
    // Mean is 0.75 of the motion: allow 4 standard errors.
    EXPECT_NEAR(x.mean, 0.75 * d.x, 4 * sx / std::sqrt(kSamples) + 1e-15);
    EXPECT_NEAR(y.mean, 0.75 * d.y, 4 * sy / std::sqrt(kSamples) + 1e-15);
    EXPECT_NEAR(t.mean, 0.75 * d.theta, 4 * st / std::sqrt(kSamples) + 1e-15);
    // Standard deviations within 1% (the standard error of a std over 2e5 samples is 0.16%).
    EXPECT_NEAR(x.stddev, sx, 0.01 * sx + 1e-15);
    EXPECT_NEAR(y.stddev, sy, 0.01 * sy + 1e-15);
    EXPECT_NEAR(t.stddev, st, 0.01 * st + 1e-15);
  }
}

TEST(ThesisOdometryNoise, NoMotionGivesNoNoise) {
  const ThesisOdometryNoise noise;
  Random random(5);
  const Pose2D n = noise.apply({0.0, 0.0, 0.0}, random);
  EXPECT_EQ(n.x, 0.0);
  EXPECT_EQ(n.y, 0.0);
  EXPECT_EQ(n.theta, 0.0);
}

TEST(ProbabilisticOdometryNoise, UnbiasedWithModelVariance) {
  ProbabilisticOdometryNoise::Options o;
  o.alpha1 = 0.1;
  o.alpha2 = 0.05;
  o.alpha3 = 0.2;
  o.alpha4 = 0.01;
  const ProbabilisticOdometryNoise noise(o);
  Random random(9);
  const Pose2D d{0.004, 0.0, 0.0};  // straight ahead: rot1 = rot2 = 0
  std::vector<double> xs, ts;
  for (int i = 0; i < kSamples; ++i) {
    const Pose2D n = noise.apply(d, random);
    xs.push_back(n.x);
    ts.push_back(n.theta);
  }
  const Stats x = stats(xs), t = stats(ts);
  EXPECT_NEAR(x.mean, 0.004, 1e-5);
  EXPECT_NEAR(x.stddev, std::sqrt(0.2) * 0.004, 0.01 * std::sqrt(0.2) * 0.004);
  // theta = rot1 + rot2, each with variance alpha2 * trans^2.
  EXPECT_NEAR(t.stddev, std::sqrt(2 * 0.05) * 0.004, 0.01 * std::sqrt(2 * 0.05) * 0.004);
}

TEST(ProbabilisticOdometryNoise, BackwardMotionStaysBackward) {
  const ProbabilisticOdometryNoise noise;
  Random random(3);
  double mean_x = 0.0, mean_t = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Pose2D n = noise.apply({-0.004, 0.0, 0.0}, random);
    mean_x += n.x;
    mean_t += n.theta;
  }
  EXPECT_NEAR(mean_x / 20000, -0.004, 1e-4);
  EXPECT_NEAR(mean_t / 20000, 0.0, 1e-4);  // no spurious half turns
}

TEST(OdometryNoise, FactoryKnowsTheThreeModels) {
  EXPECT_EQ(OdometryNoise::create("thesis")->name(), "thesis");
  EXPECT_EQ(OdometryNoise::create("probabilistic")->name(), "probabilistic");
  EXPECT_EQ(OdometryNoise::create("none")->name(), "none");
  EXPECT_THROW(OdometryNoise::create("gaussian"), std::invalid_argument);
  Random random(1);
  const Pose2D d{0.1, 0.2, 0.3};
  const Pose2D n = NoOdometryNoise().apply(d, random);
  EXPECT_EQ(n.x, d.x);
  EXPECT_EQ(n.theta, d.theta);
}

TEST(Random, StreamsAreReproducibleAndDistinct) {
  Random a(42, 0), b(42, 0), c(42, 1), d(43, 0);
  for (int i = 0; i < 100; ++i) {
    const uint64_t va = a.next();
    EXPECT_EQ(va, b.next());
    EXPECT_NE(va, c.next());
    EXPECT_NE(va, d.next());
  }
  // Fixed values: the stream is the project's own, not the standard library's,
  // so a change to it (which would change every recorded result) is caught.
  Random e(1, 0);
  EXPECT_EQ(e.next(), 13022637563981439720ull);
  EXPECT_EQ(e.normal(), -0.7658233431735556);
  double sum = 0.0, sq = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = e.normal();
    sum += x;
    sq += x * x;
  }
  EXPECT_NEAR(sum / 100000, 0.0, 0.015);
  EXPECT_NEAR(sq / 100000, 1.0, 0.015);
}

TEST(Random, NormalHasGaussianTails) {
  // Checks the ziggurat's layers, wedges and tail against the normal CDF.
  Random r(77);
  const int n = 2000000;
  int beyond1 = 0, beyond2 = 0, beyond3 = 0, beyond4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = std::fabs(r.normal());
    beyond1 += x > 1.0;
    beyond2 += x > 2.0;
    beyond3 += x > 3.0;
    beyond4 += x > 3.6;  // beyond the ziggurat's base strip: the tail algorithm
  }
  auto expect = [n](int count, double p) {
    const double se = std::sqrt(p * (1 - p) / n);
    EXPECT_NEAR(static_cast<double>(count) / n, p, 5 * se) << "p = " << p;
  };
  expect(beyond1, std::erfc(1.0 / std::sqrt(2.0)));
  expect(beyond2, std::erfc(2.0 / std::sqrt(2.0)));
  expect(beyond3, std::erfc(3.0 / std::sqrt(2.0)));
  expect(beyond4, std::erfc(3.6 / std::sqrt(2.0)));
}
