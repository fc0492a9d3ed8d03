#include "wheelchair_nav/ompl_planner.h"

#include "wheelchair_nav/drivable_path.h"
#include "wheelchair_nav/grid_planner.h"
#include "dubins_space.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace wheelchair_nav {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// OMPL's SO(2) holds [-pi, pi): any other yaw makes a state invalid.
double omplYaw(double yaw) {
  const double a = wheelchair_hw::normalizeAngle(yaw);
  return a >= M_PI ? a - 2.0 * M_PI : a;
}

bool finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

// SE(2) whose motions are the chair's (see DrivableMotionValidator): a turn on
// the spot to face the other state, a straight run, a turn to its heading,
// parametrised by length with a radian weighted as the rotation weight. A
// state the simplifier picks part way along a motion then lies on that
// motion, so the two parts it leaves are checked motions too.
class DriveSpace : public ob::SE2StateSpace {
 public:
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    const auto* a = from->as<StateType>();
    const auto* b = to->as<StateType>();
    const double dx = b->getX() - a->getX(), dy = b->getY() - a->getY(), length = std::hypot(dx, dy);
    if (length < 1e-9) {
      ob::SE2StateSpace::interpolate(from, to, t, state);
      return;
    }
    const double along = std::atan2(dy, dx);
    const double turn1 = wheelchair_hw::normalizeAngle(along - a->getYaw());
    const double turn2 = wheelchair_hw::normalizeAngle(b->getYaw() - along);
    const double w = getSubspaceWeight(1);
    const double l1 = w * std::fabs(turn1), l3 = w * std::fabs(turn2);
    const double at = t * (l1 + length + l3);
    auto* out = state->as<StateType>();
    if (at < l1) {
      out->setXY(a->getX(), a->getY());
      out->setYaw(omplYaw(a->getYaw() + turn1 * at / l1));
    } else if (at <= l1 + length) {
      const double f = (at - l1) / length;
      out->setXY(a->getX() + f * dx, a->getY() + f * dy);
      out->setYaw(omplYaw(along));
    } else {
      out->setXY(b->getX(), b->getY());
      out->setYaw(omplYaw(l3 > 0.0 ? along + turn2 * std::min(1.0, (at - l1 - length) / l3) : b->getYaw()));
    }
  }
};

// SE(2) with a weighted rotation: OMPL's default weighs a radian like a metre.
std::shared_ptr<ob::SE2StateSpace> makeSpace(const OmplPlanner::Options& o) {
  switch (o.space) {
    case OmplPlanner::Space::kReedsShepp:
      return std::make_shared<ob::ReedsSheppStateSpace>(o.turning_radius);
    case OmplPlanner::Space::kDubins:
      return std::make_shared<DubinsSpace>(o.turning_radius);
    case OmplPlanner::Space::kSE2:
    default: {
      auto space = o.drivable ? std::make_shared<DriveSpace>() : std::make_shared<ob::SE2StateSpace>();
      space->setSubspaceWeight(1, o.rotation_weight_m);
      return space;
    }
  }
}

// The path with each heading along the chord from span_m behind to span_m
// ahead (the goal's heading kept at the end).
std::vector<Pose2D> headingsAlong(std::vector<Pose2D> path, double span_m, double spacing_m) {
  const int n = static_cast<int>(path.size());
  const int k = std::max(1, static_cast<int>(std::lround(span_m / spacing_m)));
  std::vector<Pose2D> out = path;
  for (int i = 0; i + 1 < n; ++i) {
    const Pose2D& a = path[std::max(0, i - k)];
    const Pose2D& b = path[std::min(n - 1, i + k)];
    if (a.x != b.x || a.y != b.y) out[i].theta = std::atan2(b.y - a.y, b.x - a.x);
  }
  return out;
}

// Draws most samples near a guide path (the grid planner's), the rest
// uniformly: narrow doors and long corridors need far fewer samples.
class GuidedSampler : public ob::StateSampler {
  static constexpr double kTightSigmaM = 0.03;
  static constexpr double kTightSigmaRad = 0.05;

 public:
  // tight_share: of the guided samples, those right on the path (0 on Dubins and
  // Reeds-Shepp spaces).
  GuidedSampler(const ob::StateSpace* space, const std::vector<Pose2D>& guide, double bias, double sigma,
                double tight_share)
      : ob::StateSampler(space),
        uniform_(space->allocDefaultStateSampler()),
        guide_(guide),
        bias_(bias),
        sigma_(sigma),
        tight_share_(tight_share) {}

  void sampleUniform(ob::State* state) override {
    if (guide_.empty() || rng_.uniform01() >= bias_) {
      uniform_->sampleUniform(state);
      return;
    }
    const Pose2D& p = guide_[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(guide_.size()) - 1))];
    auto* se2 = state->as<ob::SE2StateSpace::StateType>();
    if (rng_.uniform01() < tight_share_) {
      // On the path, facing along it: the grid path keeps to the middle of a
      // door, where a chair fits only within a few centimetres and degrees.
      const double along = rng_.uniform01() < 0.8 ? p.theta : p.theta + M_PI;
      se2->setXY(p.x + rng_.gaussian(0.0, kTightSigmaM), p.y + rng_.gaussian(0.0, kTightSigmaM));
      se2->setYaw(wheelchair_hw::normalizeAngle(along + rng_.gaussian(0.0, kTightSigmaRad)));
    } else {
      // Near the path, along it either way or any heading.
      se2->setXY(p.x + rng_.gaussian(0.0, sigma_), p.y + rng_.gaussian(0.0, sigma_));
      const double u = rng_.uniform01();
      const double yaw = u < 0.4 ? p.theta : u < 0.6 ? p.theta + M_PI : rng_.uniformReal(-M_PI, M_PI);
      se2->setYaw(wheelchair_hw::normalizeAngle(yaw + rng_.gaussian(0.0, 0.3)));
    }
    space_->enforceBounds(state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    uniform_->sampleUniformNear(state, near, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    uniform_->sampleGaussian(state, mean, stddev);
  }

 private:
  ob::StateSamplerPtr uniform_;
  std::vector<Pose2D> guide_;
  double bias_, sigma_, tight_share_;
};

// A motion between two SE(2) states as the chair drives it: a turn on the
// spot to face the other state, a straight run, a turn to its heading. A path
// of such motions always converts to a drivable one (DrivablePath); OMPL's
// default, a straight line with the heading interpolated along it, lets the
// chair slide sideways through a door it cannot drive through.
class DrivableMotionValidator : public ob::MotionValidator {
 public:
  using Valid = std::function<bool(double x, double y, double yaw)>;
  // valid: the state validity test, applied every step_m along the run.
  DrivableMotionValidator(const ob::SpaceInformationPtr& si, const Costmap& costmap, Valid valid, double step_m)
      : ob::MotionValidator(si), costmap_(costmap), valid_state_(std::move(valid)), step_m_(step_m) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (!si_->isValid(s2)) {
      ++invalid_;
      return false;
    }
    const auto* a = s1->as<ob::SE2StateSpace::StateType>();
    const auto* b = s2->as<ob::SE2StateSpace::StateType>();
    const double dx = b->getX() - a->getX(), dy = b->getY() - a->getY(), length = std::hypot(dx, dy);
    bool ok = true;
    if (length < 1e-9) {
      ok = DrivablePath::turnFree(costmap_, a->getX(), a->getY(), a->getYaw(), b->getYaw());
    } else {
      const double along = std::atan2(dy, dx);
      ok = DrivablePath::turnFree(costmap_, a->getX(), a->getY(), a->getYaw(), along) &&
           DrivablePath::turnFree(costmap_, b->getX(), b->getY(), along, b->getYaw());
      const int steps = static_cast<int>(std::ceil(length / step_m_));
      for (int k = 0; ok && k <= steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        ok = valid_state_(a->getX() + t * dx, a->getY() + t * dy, along);
      }
    }
    if (ok) {
      ++valid_;
    } else {
      ++invalid_;
    }
    return ok;
  }

  // Only whole motions are judged: the last valid state is the first.
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const Costmap& costmap_;
  Valid valid_state_;
  double step_m_;
};

void quietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

}  // namespace

OmplPlanner::OmplPlanner(Options options) : options_(options) {
  const Options& o = options_;
  if (!(o.time_limit_s > 0.0)) throw std::invalid_argument("OmplPlanner: time_limit_s must be > 0");
  if (!(o.refine_time_s >= 0.0)) throw std::invalid_argument("OmplPlanner: refine_time_s must be >= 0");
  if (!(o.turning_radius > 0.0)) throw std::invalid_argument("OmplPlanner: turning_radius must be > 0");
  if (!(o.start_escape_m >= 0.0)) throw std::invalid_argument("OmplPlanner: start_escape_m must be >= 0");
  if (!(o.range_m >= 0.0)) throw std::invalid_argument("OmplPlanner: range_m must be >= 0");
  if (!(o.waypoint_spacing_m > 0.0)) throw std::invalid_argument("OmplPlanner: waypoint_spacing_m must be > 0");
  if (!(o.rotation_weight_m > 0.0)) throw std::invalid_argument("OmplPlanner: rotation_weight_m must be > 0");
  if (!(o.guide_bias >= 0.0 && o.guide_bias <= 1.0)) throw std::invalid_argument("OmplPlanner: guide_bias must be in [0, 1]");
  if (!(o.guide_sigma_m > 0.0)) throw std::invalid_argument("OmplPlanner: guide_sigma_m must be > 0");
  if (o.centre_cost_limit < 0 || o.centre_cost_limit > 255) {
    throw std::invalid_argument("OmplPlanner: centre_cost_limit must be in [0, 255]");
  }
  quietOmpl();
}

OmplPlanner::Algorithm OmplPlanner::algorithmByName(const std::string& name) {
  if (name == "rrt_star") return Algorithm::kRrtStar;
  if (name == "informed_rrt_star") return Algorithm::kInformedRrtStar;
  if (name == "prm_star") return Algorithm::kPrmStar;
  throw std::invalid_argument("unknown planner '" + name + "' (rrt_star, informed_rrt_star, prm_star)");
}

OmplPlanner::Space OmplPlanner::spaceByName(const std::string& name) {
  if (name == "se2") return Space::kSE2;
  if (name == "reeds_shepp") return Space::kReedsShepp;
  if (name == "dubins") return Space::kDubins;
  throw std::invalid_argument("unknown state space '" + name + "' (se2, reeds_shepp, dubins)");
}

OmplPlanner::Result OmplPlanner::plan(const Costmap& costmap, const Pose2D& start, const Pose2D& goal) const {
  const double t0 = now();
  Result r;
  const Options& o = options_;
  auto fail = [&](const std::string& why) {
    r.reason = why;
    r.time_s = now() - t0;
    return r;
  };
  int cx = 0, cy = 0;
  if (!finite(start)) return fail("start pose is not finite");
  if (!finite(goal)) return fail("goal pose is not finite");
  if (!costmap.worldToCell(start.x, start.y, cx, cy)) return fail("start is outside the map");
  if (!costmap.worldToCell(goal.x, goal.y, cx, cy)) return fail("goal is outside the map");
  if (costmap.footprintInCollision(goal)) return fail("goal is in an obstacle (the footprint does not fit there)");

  auto valid = [&costmap, &o](double x, double y, double yaw) {
    if (costmap.footprintInCollision({x, y, yaw})) return false;
    const uint8_t c = costmap.costAt(x, y);
    if (c == Costmap::kUnknown) return o.allow_unknown;
    return o.centre_cost_limit == 0 || c < o.centre_cost_limit;
  };
  if (!valid(goal.x, goal.y, goal.theta)) return fail("goal is in unknown space or too close to obstacles");

  // A chair whose footprint touches an obstacle (it drifted against a wall, or
  // the map moved) starts from the nearest valid pose within start_escape_m;
  // the path begins with the short step there.
  Pose2D from = start;
  if (!valid(start.x, start.y, start.theta)) {
    bool found = false;
    const double step = costmap.resolution();
    const int n = static_cast<int>(std::floor(o.start_escape_m / step));
    for (int ring = 1; ring <= n && !found; ++ring) {
      for (int dy = -ring; dy <= ring && !found; ++dy) {
        for (int dx = -ring; dx <= ring && !found; ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
          for (double dth : {0.0, 0.15, -0.15}) {
            const Pose2D p{start.x + dx * step, start.y + dy * step, wheelchair_hw::normalizeAngle(start.theta + dth)};
            if (valid(p.x, p.y, p.theta)) {
              from = p;
              found = true;
              break;
            }
          }
        }
      }
    }
    if (!found) return fail("start is in collision (the footprint touches an obstacle)");
  }

  // The grid planner first (milliseconds): it settles unreachable goals at
  // once and gives the guide path for the sampler.
  std::vector<Pose2D> guide;
  if (o.guide_bias > 0.0) {
    GridPlanner::Options go;
    go.allow_unknown = o.allow_unknown;
    const GridPlanner::Result grid = GridPlanner(go).plan(costmap, from, goal);
    if (!grid.ok && grid.reason.find("no path") != std::string::npos) return fail(grid.reason);
    if (grid.ok) guide = grid.path;
  }

  auto space = makeSpace(o);
  if (!guide.empty()) {
    const double bias = o.guide_bias, sigma = o.guide_sigma_m;
    const double tight = o.space == Space::kSE2 ? 0.5 : 0.0;
    space->setStateSamplerAllocator([guide, bias, sigma, tight](const ob::StateSpace* sp) {
      return std::make_shared<GuidedSampler>(sp, guide, bias, sigma, tight);
    });
  }
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, costmap.originX());
  bounds.setHigh(0, costmap.originX() + costmap.width() * costmap.resolution());
  bounds.setLow(1, costmap.originY());
  bounds.setHigh(1, costmap.originY() + costmap.height() * costmap.resolution());
  space->setBounds(bounds);

  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&valid](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return valid(se2->getX(), se2->getY(), se2->getYaw());
  });
  // Motions are checked every half cell; drivable SE(2) paths as the chair drives them.
  const double extent = space->getMaximumExtent();
  setup.getSpaceInformation()->setStateValidityCheckingResolution(0.5 * costmap.resolution() / extent);
  if (o.space == Space::kSE2 && o.drivable) {
    setup.getSpaceInformation()->setMotionValidator(
        std::make_shared<DrivableMotionValidator>(setup.getSpaceInformation(), costmap, valid, 0.5 * costmap.resolution()));
  }

  ob::ScopedState<ob::SE2StateSpace> s(space), g(space);
  s->setXY(from.x, from.y);
  s->setYaw(omplYaw(from.theta));
  g->setXY(goal.x, goal.y);
  g->setYaw(omplYaw(goal.theta));
  setup.setStartAndGoalStates(s, g);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.getProblemDefinition()->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  // Informed sampling needs a metric space: on Reeds-Shepp and Dubins curves it is plain RRT*.
  Algorithm algorithm = o.algorithm;
  if (algorithm == Algorithm::kInformedRrtStar && o.space != Space::kSE2) algorithm = Algorithm::kRrtStar;
  switch (algorithm) {
    case Algorithm::kRrtStar: {
      auto p = std::make_shared<og::RRTstar>(si);
      if (o.range_m > 0.0) p->setRange(o.range_m);
      setup.setPlanner(p);
      break;
    }
    case Algorithm::kInformedRrtStar: {
      auto p = std::make_shared<og::InformedRRTstar>(si);
      if (o.range_m > 0.0) p->setRange(o.range_m);
      setup.setPlanner(p);
      break;
    }
    case Algorithm::kPrmStar:
      setup.setPlanner(std::make_shared<og::PRMstar>(si));
      break;
  }
  setup.setup();

  // A grid path as a path in its own right, if the footprint fits all along
  // it: the smoothed guide, else the unsmoothed cell path (it keeps to the
  // middle of the cost valley, so it meets a door square on) with its headings
  // averaged over a few spans, so that the chair does not turn in a doorway.
  std::vector<Pose2D> guided;
  auto fits = [&](const std::vector<Pose2D>& grid_path) {
    std::vector<Pose2D> p{from};
    p.insert(p.end(), grid_path.begin(), grid_path.end());
    ob::ScopedState<ob::SE2StateSpace> a(space), b(space);
    for (std::size_t i = 1; i < p.size(); ++i) {
      a->setXY(p[i - 1].x, p[i - 1].y);
      a->setYaw(omplYaw(p[i - 1].theta));
      b->setXY(p[i].x, p[i].y);
      b->setYaw(omplYaw(p[i].theta));
      if (!si->checkMotion(a.get(), b.get())) return false;
    }
    guided = std::move(p);
    return true;
  };
  if (o.guide_fallback && !guide.empty() && !fits(guide)) {
    GridPlanner::Options go;
    go.allow_unknown = o.allow_unknown;
    go.smooth = false;
    const GridPlanner::Result raw = GridPlanner(go).plan(costmap, from, goal);
    for (double span_m : {0.3, 0.6, 1.0}) {
      if (!raw.ok || fits(headingsAlong(raw.path, span_m, costmap.resolution()))) break;
    }
  }

  // Stops at the limit, or refine_time_s after the first exact solution; a
  // fifth of the limit is kept for the simplifier.
  const double search_end = t0 + (o.simplify ? 0.8 : 1.0) * o.time_limit_s;
  const ob::ProblemDefinitionPtr pdef = setup.getProblemDefinition();
  double first = -1.0;
  // RRT* reports its solutions through this callback (it adds them to the
  // problem only when it returns); PRM* adds them as it goes.
  pdef->setIntermediateSolutionCallback(
      [&first](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
        if (first < 0.0) first = now();
      });
  ob::PlannerTerminationCondition stop([&] {
    const double t = now();
    if (t >= search_end) return true;
    if (first < 0.0 && pdef->hasExactSolution()) first = t;
    return first >= 0.0 && t - first >= o.refine_time_s;
  });
  const ob::PlannerStatus status = setup.solve(stop);
  if (first < 0.0 && pdef->hasExactSolution()) first = now();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    r.timed_out = status == ob::PlannerStatus::APPROXIMATE_SOLUTION || status == ob::PlannerStatus::TIMEOUT;
    if (r.timed_out && !guided.empty()) {
      if (from.x != start.x || from.y != start.y || from.theta != start.theta) r.path.push_back(start);
      // Resampled to the waypoint spacing, as OMPL's paths are.
      r.path.push_back(guided.front());
      for (std::size_t i = 1; i < guided.size(); ++i) {
        const Pose2D& a = guided[i - 1];
        const Pose2D& b = guided[i];
        const double turn = wheelchair_hw::normalizeAngle(b.theta - a.theta);
        const int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / o.waypoint_spacing_m)));
        for (int k = 1; k < steps; ++k) {
          const double t = static_cast<double>(k) / steps;
          r.path.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), wheelchair_hw::normalizeAngle(a.theta + t * turn)});
        }
        r.path.push_back(b);
      }
      r.length_m = DrivablePath::length(r.path);
      r.ok = true;
      r.from_guide = true;
      r.time_s = now() - t0;
      return r;
    }
    return fail(r.timed_out ? "no path found within " + std::to_string(o.time_limit_s) + " s (goal unreachable or too hard)"
                            : std::string("planner failed: ") + status.asString());
  }
  r.first_solution_s = first - t0;
  // The simplified solution, else (when it cannot be driven or a resampled
  // pose touches an obstacle: OMPL's smoothing can leave such a path) the
  // solution as found.
  std::vector<og::PathGeometric> paths{setup.getSolutionPath()};
  if (o.simplify) {
    setup.simplifySolution(std::max(0.0, t0 + o.time_limit_s - now()));
    paths.insert(paths.begin(), setup.getSolutionPath());
  }
  for (og::PathGeometric& path : paths) {
    r.path.clear();
    if (o.space == Space::kSE2 && o.drivable) {
      std::vector<Point2D> vertices;
      if (from.x != start.x || from.y != start.y) vertices.push_back({from.x, from.y});
      for (std::size_t i = 1; i + 1 < path.getStateCount(); ++i) {
        const auto* se2 = path.getState(i)->as<ob::SE2StateSpace::StateType>();
        vertices.push_back({se2->getX(), se2->getY()});
      }
      if (DrivablePath::throughVertices(costmap, start, vertices, goal, o.waypoint_spacing_m, o.spot_turn_rad, r.path)) {
        r.length_m = DrivablePath::length(r.path);
        r.ok = true;
        r.drivable = true;
        r.time_s = now() - t0;
        return r;
      }
      r.path.clear();
    }
    const double length = path.length();
    const unsigned n = static_cast<unsigned>(std::ceil(length / o.waypoint_spacing_m)) + 1;
    path.interpolate(std::max(2u, n));
    r.path.reserve(path.getStateCount() + 1);
    if (from.x != start.x || from.y != start.y || from.theta != start.theta) r.path.push_back(start);
    bool clear = true;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const auto* se2 = path.getState(i)->as<ob::SE2StateSpace::StateType>();
      r.path.push_back({se2->getX(), se2->getY(), wheelchair_hw::normalizeAngle(se2->getYaw())});
      clear = clear && (i == 0 || !costmap.footprintInCollision(r.path.back()));
    }
    if (!clear) continue;
    r.length_m = DrivablePath::length(r.path);
    r.ok = true;
    r.time_s = now() - t0;
    return r;
  }
  r.path.clear();
  return fail("the solution touches an obstacle between its checked states");
}

}  // namespace wheelchair_nav
