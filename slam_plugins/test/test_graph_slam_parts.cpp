// The graph backend's parts: pose-graph optimiser, branch-and-bound and
// correlative matchers, submaps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "slam_plugins/branch_and_bound_matcher.h"
#include "slam_plugins/correlative_scan_matcher.h"
#include "slam_plugins/likelihood_field_map.h"
#include "slam_plugins/pose_graph.h"
#include "slam_plugins/pose_graph_optimizer.h"
#include "slam_plugins/scan_matcher.h"
#include "slam_plugins/submap.h"

using namespace slam_plugins;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {

// ---- a synthetic room and a ray caster -------------------------------------

struct Segment {
  Point2D a, b;
};

// A 12 x 8 m room with an inner wall, two boxes and a pillar: no symmetry.
std::vector<Segment> room() {
  std::vector<Segment> s;
  auto box = [&](double x0, double y0, double x1, double y1) {
    s.push_back({{x0, y0}, {x1, y0}});
    s.push_back({{x1, y0}, {x1, y1}});
    s.push_back({{x1, y1}, {x0, y1}});
    s.push_back({{x0, y1}, {x0, y0}});
  };
  // (Off the 5 cm lattice, so that no wall lies on a cell border.)
  box(-6.013, -4.021, 5.988, 3.982);
  s.push_back({{1.517, 3.982}, {1.517, 1.011}});
  box(-4.012, -3.019, -3.013, -2.218);
  box(3.012, -2.514, 4.516, -1.809);
  box(-1.214, 2.011, -0.913, 2.312);
  return s;
}

// A 360-beam scan from `pose` (base_link = sensor), returns in base_link.
PointCloud scan(const std::vector<Segment>& walls, const Pose2D& pose, double max_range = 15.0) {
  PointCloud cloud;
  PointCloud::Group g;
  const int beams = 360;
  for (int i = 0; i < beams; ++i) {
    const double a = -M_PI + 2.0 * M_PI * i / beams;
    const double dx = std::cos(pose.theta + a), dy = std::sin(pose.theta + a);
    double best = max_range;
    for (const Segment& w : walls) {
      // pose + t d = a + u (b - a)
      const double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
      const double den = dx * ey - dy * ex;
      if (std::fabs(den) < 1e-12) continue;
      const double qx = w.a.x - pose.x, qy = w.a.y - pose.y;
      const double t = (qx * ey - qy * ex) / den, u = (qx * dy - qy * dx) / den;
      if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    const Point2D p{best * std::cos(a), best * std::sin(a)};
    (best < max_range ? g.hits : g.misses).push_back(p);
  }
  cloud.groups.push_back(g);
  return cloud;
}

LikelihoodFieldMap roomMap(const std::vector<Pose2D>& poses) {
  LikelihoodFieldMap::Options o;
  o.max_distance = 0.5;
  LikelihoodFieldMap map(o);
  const auto walls = room();
  for (const Pose2D& p : poses) map.insert(scan(walls, p), p);
  return map;
}

std::vector<Point2D> hits(const PointCloud& cloud) {
  std::vector<Point2D> out;
  ScanMatcher::collectPoints(cloud, 0.0, 0, out);
  return out;
}

// ---- pose graph --------------------------------------------------------------

// A square loop, 10 poses per 4 m side, turning left at each corner.
std::vector<Pose2D> squareLoop() {
  std::vector<Pose2D> truth;
  Pose2D p;
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 10; ++k) {
      truth.push_back(p);
      const bool corner = k == 9;
      p = p * Pose2D(0.4, 0.0, corner ? M_PI / 2 : 0.0);
    }
  }
  return truth;
}

struct LoopResult {
  double max_error = 0.0;
  double initial_max_error = 0.0;
  PoseGraphOptimizer::Summary summary;
};

LoopResult solveLoop(const std::string& loss, bool outlier) {
  const std::vector<Pose2D> truth = squareLoop();
  const std::size_t n = truth.size();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  PoseGraph g;
  // Odometry with noise and a rotational bias: the dead-reckoned loop does not close.
  std::vector<Pose2D> measured;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Pose2D z = truth[i].between(truth[i + 1]);
    measured.push_back(Pose2D(z.x + 0.01 * noise(rng), z.y + 0.01 * noise(rng), z.theta + 0.01 + 0.005 * noise(rng)));
  }
  Pose2D dead = truth[0];
  g.addNode(dead, true);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    dead = dead * measured[i];
    g.addNode(dead);
    PoseGraph::Constraint c;
    c.from = i;
    c.to = i + 1;
    c.relative = measured[i];
    c.sigma_xy = 0.01;
    c.sigma_theta = 0.01;
    c.kind = PoseGraph::Kind::kSequential;
    g.addConstraint(c);
  }
  // Loop closures from the last side to the first, exact.
  for (std::size_t k = 0; k < 5; ++k) {
    PoseGraph::Constraint c;
    c.from = k;
    c.to = n - 5 + k;
    c.relative = truth[c.from].between(truth[c.to]);
    c.sigma_xy = 0.01;
    c.sigma_theta = 0.005;
    c.robust = true;
    c.kind = PoseGraph::Kind::kLoop;
    g.addConstraint(c);
  }
  if (outlier) {
    // A false loop closure: node 20 (the far corner) "seen" 1 m from the start.
    PoseGraph::Constraint c;
    c.from = 0;
    c.to = 20;
    c.relative = Pose2D(1.0, 0.5, 0.3);
    c.sigma_xy = 0.01;
    c.sigma_theta = 0.005;
    c.robust = true;
    c.kind = PoseGraph::Kind::kLoop;
    g.addConstraint(c);
  }
  LoopResult r;
  for (std::size_t i = 0; i < n; ++i) {
    r.initial_max_error =
        std::max(r.initial_max_error, std::hypot(g.pose(i).x - truth[i].x, g.pose(i).y - truth[i].y));
  }
  PoseGraphOptimizer::Options o;
  o.loss = loss;
  o.loss_scale = 3.0;
  o.max_iterations = 100;
  r.summary = PoseGraphOptimizer(o).optimize(g);
  for (std::size_t i = 0; i < n; ++i) {
    r.max_error = std::max(r.max_error, std::hypot(g.pose(i).x - truth[i].x, g.pose(i).y - truth[i].y));
  }
  return r;
}

}  // namespace

TEST(PoseGraphOptimizer, ClosesALoopThatDeadReckoningLeavesOpen) {
  const LoopResult r = solveLoop("huber", false);
  EXPECT_TRUE(r.summary.solved);
  EXPECT_GT(r.initial_max_error, 1.0);
  // The odometry is biased, so the optimum is near the truth but not on it.
  EXPECT_LT(r.max_error, 0.12);
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost);
}

TEST(PoseGraphOptimizer, RobustLossShrugsOffAFalseLoopClosure) {
  const LoopResult robust = solveLoop("huber", true);
  const LoopResult cauchy = solveLoop("cauchy", true);
  const LoopResult squared = solveLoop("squared", true);
  std::cout << "max error with the outlier: huber " << robust.max_error << " m, cauchy " << cauchy.max_error
            << " m, squared " << squared.max_error << " m (dead reckoning " << robust.initial_max_error << " m)\n";
  const LoopResult clean = solveLoop("cauchy", false);
  EXPECT_TRUE(cauchy.summary.solved);
  // Cauchy all but ignores it; Huber's bounded pull still bends the loop a little.
  EXPECT_LT(cauchy.max_error, clean.max_error + 0.01);
  EXPECT_LT(robust.max_error, squared.max_error / 4.0);
  // Without a robust loss the false constraint bends the whole loop.
  EXPECT_GT(squared.max_error, 2.0);
}

TEST(PoseGraphOptimizer, LeavesFixedAndUnconstrainedNodesAlone) {
  PoseGraph g;
  g.addNode(Pose2D(1.0, 2.0, 0.5), true);
  g.addNode(Pose2D(0.0, 0.0, 0.0));
  g.addNode(Pose2D(7.0, 8.0, 0.9));  // no constraint
  PoseGraph::Constraint c;
  c.from = 0;
  c.to = 1;
  c.relative = Pose2D(1.0, 0.0, M_PI / 2);
  g.addConstraint(c);
  const auto s = PoseGraphOptimizer().optimize(g);
  EXPECT_TRUE(s.solved);
  EXPECT_DOUBLE_EQ(g.pose(0).x, 1.0);
  EXPECT_DOUBLE_EQ(g.pose(2).x, 7.0);
  const Pose2D expected = Pose2D(1.0, 2.0, 0.5) * c.relative;
  EXPECT_NEAR(g.pose(1).x, expected.x, 1e-6);
  EXPECT_NEAR(g.pose(1).y, expected.y, 1e-6);
  EXPECT_NEAR(wheelchair_hw::normalizeAngle(g.pose(1).theta - expected.theta), 0.0, 1e-6);
  const Pose2D e = g.error(c);
  EXPECT_NEAR(std::hypot(e.x, e.y), 0.0, 1e-6);
  EXPECT_THROW(PoseGraphOptimizer(PoseGraphOptimizer::Options{10, "l1", 1.0, 1e-6, 1}), std::invalid_argument);
}

TEST(BranchAndBoundMatcher, PyramidLevelsHoldBlockMaxima) {
  const LikelihoodFieldMap map = roomMap({Pose2D(0.0, 0.0, 0.0)});
  const BranchAndBoundMatcher::Grid grid(map, 0.05, 4);
  ASSERT_EQ(grid.levels(), 4);
  ASSERT_GT(grid.width(), 100);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> x(-20, grid.width() + 5), y(-20, grid.height() + 5);
  for (int h = 1; h <= 4; ++h) {
    for (int k = 0; k < 300; ++k) {
      const int cx = x(rng), cy = y(rng);
      uint8_t m = 0;
      for (int j = 0; j < (1 << h); ++j) {
        for (int i = 0; i < (1 << h); ++i) m = std::max(m, grid.at(0, cx + i, cy + j));
      }
      ASSERT_EQ(grid.at(h, cx, cy), m) << "level " << h << " at " << cx << ", " << cy;
    }
  }
}

TEST(BranchAndBoundMatcher, FindsAKnownOffsetAndAgreesWithBruteForce) {
  const LikelihoodFieldMap map = roomMap({Pose2D(0.0, 0.0, 0.0), Pose2D(-3.0, 1.0, 1.0), Pose2D(3.0, 1.5, -2.0)});
  const BranchAndBoundMatcher::Grid grid(map, 0.05, 6);
  const Pose2D truth(0.83, -0.47, 0.21);
  const std::vector<Point2D> points = hits(scan(room(), truth));
  const Pose2D guess(0.0, 0.0, 0.0);

  BranchAndBoundMatcher::Options o;
  o.linear_window = 1.2;
  o.angular_window = 0.35;
  o.min_score = 0.5;
  const BranchAndBoundMatcher matcher(o);
  const BranchAndBoundMatcher::Result r = matcher.match(grid, points, guess);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.pose.x, truth.x, 0.06);
  EXPECT_NEAR(r.pose.y, truth.y, 0.06);
  EXPECT_NEAR(r.pose.theta, truth.theta, 0.02);
  EXPECT_GT(r.score, 0.7);
  EXPECT_NEAR(r.score, BranchAndBoundMatcher::score(grid, points, r.pose), 0.01);

  // Refined by the scan matcher: well inside a cell (the map's walls sit at
  // cell centres, so a few millimetres of bias remain).
  const ScanMatcher::Result refined = ScanMatcher().match(map.field(), points, r.pose);
  EXPECT_NEAR(refined.pose.x, truth.x, 0.02);
  EXPECT_NEAR(refined.pose.y, truth.y, 0.02);
  EXPECT_NEAR(refined.pose.theta, truth.theta, 0.005);

  // Exact on its lattice: no pose of a small window beats it.
  BranchAndBoundMatcher::Options small = o;
  small.linear_window = 0.4;
  small.angular_window = 0.08;
  small.angular_step = 0.02;
  const Pose2D near_guess(0.6, -0.3, 0.17);
  const BranchAndBoundMatcher::Result s = BranchAndBoundMatcher(small).match(grid, points, near_guess);
  ASSERT_TRUE(s.found);
  double best = 0.0;
  const int w = static_cast<int>(std::ceil(small.linear_window / grid.resolution()));
  for (int k = -4; k <= 4; ++k) {
    for (int iy = -w; iy <= w; ++iy) {
      for (int ix = -w; ix <= w; ++ix) {
        const Pose2D p(near_guess.x + ix * grid.resolution(), near_guess.y + iy * grid.resolution(),
                       near_guess.theta + k * small.angular_step);
        best = std::max(best, BranchAndBoundMatcher::score(grid, points, p));
      }
    }
  }
  EXPECT_NEAR(s.score, best, 2.0 / points.size());  // a point's worth for cell-border rounding
  // Far fewer candidates than the brute force's.
  EXPECT_LT(s.evaluated, static_cast<uint64_t>(9 * (2 * w + 1) * (2 * w + 1)) / 3);
}

TEST(BranchAndBoundMatcher, ReportsNothingBelowTheMinimumScore) {
  const LikelihoodFieldMap map = roomMap({Pose2D(0.0, 0.0, 0.0)});
  const BranchAndBoundMatcher::Grid grid(map, 0.05, 6);
  // A scan of a different room: a plain 5 m square.
  std::vector<Segment> other = {{{-2.5, -2.5}, {2.5, -2.5}}, {{2.5, -2.5}, {2.5, 2.5}},
                                {{2.5, 2.5}, {-2.5, 2.5}}, {{-2.5, 2.5}, {-2.5, -2.5}}};
  const std::vector<Point2D> points = hits(scan(other, Pose2D()));
  BranchAndBoundMatcher::Options o;
  o.linear_window = 1.0;
  o.angular_window = 0.3;
  o.min_score = 0.8;
  const BranchAndBoundMatcher::Result r = BranchAndBoundMatcher(o).match(grid, points, Pose2D());
  EXPECT_FALSE(r.found);
  // An empty grid or scan finds nothing either.
  EXPECT_FALSE(BranchAndBoundMatcher(o).match(grid, {}, Pose2D()).found);
  const LikelihoodFieldMap empty;
  EXPECT_FALSE(BranchAndBoundMatcher(o).match(BranchAndBoundMatcher::Grid(empty, 0.05, 3), points, Pose2D()).found);
}

TEST(CorrelativeScanMatcher, PullsAPoorGuessIntoTheRightBasin) {
  const LikelihoodFieldMap map = roomMap({Pose2D(0.0, 0.0, 0.0)});
  const Pose2D truth(0.12, -0.09, 0.23);
  const std::vector<Point2D> points = hits(scan(room(), truth));
  CorrelativeScanMatcher::Options o;
  o.linear_window = 0.2;
  o.angular_window = 0.3;
  const CorrelativeScanMatcher matcher(o);
  const CorrelativeScanMatcher::Result r = matcher.match(map.field(), points, Pose2D());
  EXPECT_NEAR(r.pose.x, truth.x, o.linear_step);
  EXPECT_NEAR(r.pose.y, truth.y, o.linear_step);
  EXPECT_NEAR(r.pose.theta, truth.theta, o.angular_step);
  EXPECT_GT(r.score, 0.5);
  EXPECT_EQ(r.evaluated, 61 * 9 * 9);
  // A gradient matcher alone, from the same guess 0.23 rad off, does worse.
  const ScanMatcher::Result direct = ScanMatcher().match(map.field(), points, Pose2D());
  const ScanMatcher::Result seeded = ScanMatcher().match(map.field(), points, r.pose);
  EXPECT_LT(std::hypot(seeded.pose.x - truth.x, seeded.pose.y - truth.y), 0.02);
  EXPECT_LE(seeded.cost, direct.cost);
  EXPECT_THROW(CorrelativeScanMatcher(CorrelativeScanMatcher::Options{0.2, 0.3, 0.0, 0.01, 0.05}),
               std::invalid_argument);
}

TEST(Submap, MapsGridCoordinatesThroughItsAnchor) {
  LikelihoodFieldMap::Options o;
  const Pose2D anchor(2.0, -1.0, 0.4);
  Submap s(o, anchor);
  EXPECT_FALSE(s.finished());
  EXPECT_EQ(s.scans(), 0);
  s.insert(scan(room(), anchor), anchor);
  s.insert(scan(room(), Pose2D(3.0, -1.0, 0.4)), Pose2D(3.0, -1.0, 0.4));
  EXPECT_EQ(s.scans(), 2);
  EXPECT_NEAR(s.centre().x, 2.5, 1e-12);
  EXPECT_NEAR(s.centre().y, -1.0, 1e-12);
  // With the anchor at global pose S, the grid maps into the global frame by S ⊕ anchor⁻¹.
  const Pose2D global(-5.0, 4.0, -1.1);
  const Pose2D a = s.gridToFrame(global) * anchor;
  EXPECT_NEAR(a.x, global.x, 1e-12);
  EXPECT_NEAR(a.y, global.y, 1e-12);
  EXPECT_NEAR(wheelchair_hw::normalizeAngle(a.theta - global.theta), 0.0, 1e-12);
  s.finish();
  EXPECT_TRUE(s.finished());
  EXPECT_GT(s.memoryBytes(), 0u);
}
