#include "placement_opt/cma_es.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "placement_opt/search_session.h"

namespace placement_opt {

void CmaEs::configure(const wheelchair_hw::ConfigReader& r) {
  r.allowOnly({"population", "initial_std", "margin", "stall_generations", "idle_generations", "bipop", "max_population_doublings"});
  options_.population = r.integer("population", options_.population);
  options_.initial_std = r.number("initial_std", options_.initial_std);
  options_.margin = r.number("margin", options_.margin);
  options_.stall_generations = r.integer("stall_generations", options_.stall_generations);
  options_.idle_generations = r.integer("idle_generations", options_.idle_generations);
  options_.bipop = r.boolean("bipop", options_.bipop);
  options_.max_population_doublings = r.integer("max_population_doublings", options_.max_population_doublings);
  if (options_.population < 0) r.fail("population", "must be >= 0 (0: 4 + floor(3 ln N))");
  if (!(options_.initial_std > 0.0 && options_.initial_std <= 1.0)) r.fail("initial_std", "must be in (0, 1]");
  if (!(options_.margin >= 0.0 && options_.margin < 0.5)) r.fail("margin", "must be in [0, 0.5)");
  if (options_.stall_generations < 1) r.fail("stall_generations", "must be >= 1");
  if (options_.idle_generations < 1) r.fail("idle_generations", "must be >= 1");
  if (options_.max_population_doublings < 0) r.fail("max_population_doublings", "must be >= 0");
}

namespace {
constexpr double kEps = 1e-9;

enum Variable { kS = 0, kYaw, kFov, kRange, kZ, kResolution };

double& field(SensorGene& g, int variable) {
  switch (variable) {
    case kS: return g.s;
    case kYaw: return g.yaw_deg;
    case kFov: return g.fov_deg;
    case kRange: return g.range_m;
    case kZ: return g.z_m;
    default: return g.beams_per_deg;
  }
}

// One coordinate of the continuous relaxation, in grid steps.
struct Coordinate {
  int sensor = 0;
  int variable = kS;
  bool periodic = false;
  double period = 0.0;         // periodic: the circle in steps
  double lo = 0.0, hi = 0.0;   // bounded: the interval in steps
  double origin = 0.0, step = 1.0;  // value = origin + x * step
  double extent = 1.0;         // the range a sample should cover at first, in steps
};

// x in [0, period).
double wrap(double x, double period) {
  double w = std::fmod(x, period);
  if (w < 0.0) w += period;
  return w >= period ? 0.0 : w;
}

// x reflected into [lo, hi].
double reflect(double x, double lo, double hi) {
  const double width = hi - lo;
  if (width <= 0.0) return lo;
  double u = std::fmod(x - lo, 2.0 * width);
  if (u < 0.0) u += 2.0 * width;
  return lo + (u <= width ? u : 2.0 * width - u);
}

// The states' continuous relaxation (see the header).
class Encoding {
 public:
  explicit Encoding(const StateSpace& space) : space_(space) {
    const StateSpace::Options& o = space.options();
    const double length = space.model().perimeter.length();
    for (int i = 0; i < o.sensors; ++i) {
      if (o.free_s && space.perimeterSlots() > 1) {
        Coordinate c;
        c.sensor = i;
        c.variable = kS;
        c.periodic = true;
        c.step = o.s_step;
        c.period = length / o.s_step;
        c.extent = c.period;
        coordinates_.push_back(c);
      }
      if (o.free_yaw) {
        Coordinate c;
        c.sensor = i;
        c.variable = kYaw;
        c.periodic = true;
        c.step = o.yaw_step;
        c.period = 360.0 / o.yaw_step;
        c.extent = 180.0 / o.yaw_step;  // a side's limits span half the circle
        coordinates_.push_back(c);
      }
      const std::pair<int, const StateSpace::Variable*> bounded[] = {
          {kFov, &o.fov}, {kRange, &o.range}, {kZ, &o.z}, {kResolution, &o.beams_per_deg}};
      for (const auto& b : bounded) {
        const StateSpace::Variable& v = *b.second;
        if (!v.free) continue;
        const int n = static_cast<int>(std::floor((v.max - v.min) / v.step + kEps)) + 1;
        if (n < 2) continue;
        Coordinate c;
        c.sensor = i;
        c.variable = b.first;
        c.origin = v.min;
        c.step = v.step;
        c.lo = -0.5;
        c.hi = n - 0.5;
        c.extent = n;
        coordinates_.push_back(c);
      }
    }
  }

  int dims() const { return static_cast<int>(coordinates_.size()); }
  const Coordinate& coordinate(int j) const { return coordinates_[j]; }

  // Sensor i's values as coordinates (genes in the order given).
  Eigen::VectorXd encode(const std::vector<SensorGene>& genes) const {
    Eigen::VectorXd x(dims());
    for (int j = 0; j < dims(); ++j) {
      const Coordinate& c = coordinates_[j];
      SensorGene g = genes[c.sensor];
      x[j] = (field(g, c.variable) - c.origin) / c.step;
      if (c.periodic) x[j] = wrap(x[j], c.period);
    }
    return x;
  }

  // Difference a - b in coordinate j (the short way round for periodic ones).
  double difference(int j, double a, double b) const {
    const Coordinate& c = coordinates_[j];
    double d = a - b;
    if (c.periodic) {
      d = wrap(d, c.period);
      if (d > 0.5 * c.period) d -= c.period;
    }
    return d;
  }

  // Keeps bounded coordinates inside their interval (periodic ones need nothing).
  void fold(Eigen::VectorXd& x) const {
    for (int j = 0; j < dims(); ++j) {
      const Coordinate& c = coordinates_[j];
      if (!c.periodic) x[j] = reflect(x[j], c.lo, c.hi);
    }
  }

  // The grid state of a sample, and how far (squared, in steps) the sample
  // lies from it. False if no valid state could be made of it.
  bool decode(const Eigen::VectorXd& x, PlacementState& state, double& distance) const {
    const int sensors = space_.options().sensors;
    std::vector<SensorGene> genes(sensors);
    for (int j = 0; j < dims(); ++j) {
      const Coordinate& c = coordinates_[j];
      const double u = c.periodic ? wrap(x[j], c.period) : x[j];
      field(genes[c.sensor], c.variable) = c.origin + u * c.step;
    }
    const double length = space_.model().perimeter.length();
    const double s_step = space_.options().s_step;
    std::vector<SensorGene> snapped;
    std::vector<double> folded_yaw;
    for (int i = 0; i < sensors; ++i) {
      double yaw = 0.0;
      SensorGene g = place(genes[i], genes[i].s, yaw);
      auto collides = [&](const SensorGene& h) {
        for (const SensorGene& e : snapped) {
          if (std::llround(e.s * 1e6) == std::llround(h.s * 1e6)) return true;
        }
        return false;
      };
      if (collides(g)) {
        // Move along the perimeter, first to the side the sample leans to.
        double lean = std::fmod(genes[i].s - g.s, length);
        if (lean < -0.5 * length) lean += length;
        if (lean > 0.5 * length) lean -= length;
        const double dir = lean >= 0.0 ? 1.0 : -1.0;
        bool placed = false;
        for (int k = 1; k <= space_.perimeterSlots() && !placed; ++k) {
          for (double d : {dir, -dir}) {
            double y = 0.0;
            const SensorGene h = place(genes[i], wrap(g.s + d * k * s_step, length), y);
            if (!collides(h)) {
              g = h;
              yaw = y;
              placed = true;
              break;
            }
          }
        }
        if (!placed) return false;
      }
      snapped.push_back(g);
      folded_yaw.push_back(yaw);
    }
    const Eigen::VectorXd grid = encode(snapped);
    distance = 0.0;
    for (int j = 0; j < dims(); ++j) {
      const Coordinate& c = coordinates_[j];
      const double d = c.variable == kYaw ? (folded_yaw[c.sensor] - snapped[c.sensor].yaw_deg) / c.step
                                          : difference(j, x[j], grid[j]);
      distance += d * d;
    }
    state.sensors = snapped;
    state.canonicalize();
    return space_.check(state).empty();
  }

 private:
  // The gene on the grids at perimeter coordinate s (snapped). Its orientation
  // is first folded into the side's limits, so that the part of the circle
  // the side does not allow maps continuously onto the part it does (no
  // plateau where every sample is clamped to one limit); `yaw` is the folded value.
  SensorGene place(SensorGene g, double s, double& yaw) const {
    g.s = s;
    g.s = snapGene(g).s;
    double lo, hi;
    space_.yawLimits(g.s, lo, hi);
    const double width = hi - lo;
    double u = wrap(g.yaw_deg - lo, 360.0);
    if (u > width && width < 360.0) u = width * (360.0 - u) / (360.0 - width);
    if (space_.options().free_yaw) g.yaw_deg = lo + u;
    yaw = g.yaw_deg;
    return snapGene(g);
  }

  SensorGene snapGene(const SensorGene& g) const {
    PlacementState one;
    one.sensors = {g};
    return space_.snap(one).sensors.front();
  }

  const StateSpace& space_;
  std::vector<Coordinate> coordinates_;
};

// z with P(N(0,1) > z) = p, by bisection.
double upperQuantile(double p) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

void CmaEs::run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SearchSession session(evaluator, trace);
  const Options& o = options_;
  const Encoding encoding(space);
  const int n = encoding.dims();
  if (n == 0) {  // nothing free: the one state there is
    session.evaluate({space.random(rng)});
    return;
  }
  const int default_lambda = o.population > 0 ? o.population : 4 + static_cast<int>(std::floor(3.0 * std::log(n)));
  std::size_t used_large = 0, used_small = 0;
  int doublings = 0;

  for (int restart = 0; !session.exhausted() && !session.idle(); ++restart) {
    // This run's population and initial step size (BIPOP).
    int lambda = default_lambda;
    double sigma = 1.0;
    bool large = true;
    if (restart > 0) {
      large = !o.bipop || used_large <= used_small;
      if (large) {
        doublings = std::min(doublings + 1, std::max(0, o.max_population_doublings));
        lambda = default_lambda << doublings;
      } else {
        const double u = uniform(rng);
        const double ratio = static_cast<double>(default_lambda << doublings) / default_lambda;
        lambda = std::max(default_lambda, static_cast<int>(std::floor(default_lambda * std::pow(ratio, u * u))));
        sigma = std::pow(10.0, -2.0 * uniform(rng));
      }
    }
    const std::size_t used_before = session.used();

    // Strategy parameters (Hansen's tutorial, Table 1).
    const int mu = lambda / 2;
    Eigen::VectorXd weights(mu);
    for (int i = 0; i < mu; ++i) weights[i] = std::log(mu + 0.5) - std::log(i + 1.0);
    weights /= weights.sum();
    const double mueff = 1.0 / weights.squaredNorm();
    const double cc = (4.0 + mueff / n) / (n + 4.0 + 2.0 * mueff / n);
    const double cs = (mueff + 2.0) / (n + mueff + 5.0);
    const double c1 = 2.0 / ((n + 1.3) * (n + 1.3) + mueff);
    const double cmu = std::min(1.0 - c1, 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((n + 2.0) * (n + 2.0) + mueff));
    const double damps = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff - 1.0) / (n + 1.0)) - 1.0) + cs;
    const double chin = std::sqrt(static_cast<double>(n)) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
    const double alpha = o.margin > 0.0 ? o.margin : 1.0 / (static_cast<double>(n) * lambda);
    const double floor_std = 0.5 / upperQuantile(std::min(0.5, alpha) / 2.0);

    // The initial distribution: a random mean, each coordinate's std a fraction of its extent.
    PlacementState start = space.random(rng);
    Eigen::VectorXd mean = encoding.encode(start.sensors);
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) c(j, j) = std::pow(std::max(0.5, o.initial_std * encoding.coordinate(j).extent), 2);
    Eigen::MatrixXd b = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd d = c.diagonal().cwiseSqrt();
    Eigen::MatrixXd inv_sqrt_c = d.cwiseInverse().asDiagonal();
    Eigen::VectorXd pc = Eigen::VectorXd::Zero(n), ps = Eigen::VectorXd::Zero(n);

    Trace::Run run;
    run.start = start;
    double run_best = std::numeric_limits<double>::infinity();
    int stalled = 0, idle = 0;
    bool out_of_budget = false;
    for (int generation = 0; !session.exhausted(); ++generation) {
      // The margin: widen a coordinate whose std fell below the floor.
      Eigen::VectorXd a(n);
      for (int j = 0; j < n; ++j) a[j] = std::max(1.0, floor_std / (sigma * std::sqrt(c(j, j))));

      std::vector<Eigen::VectorXd> ys(lambda);
      std::vector<PlacementState> states;
      std::vector<int> state_of(lambda, -1);
      std::vector<double> distance(lambda, 0.0);
      std::size_t fresh = 0;
      for (int k = 0; k < lambda; ++k) {
        Eigen::VectorXd z(n);
        for (int j = 0; j < n; ++j) z[j] = gauss(rng);
        const Eigen::VectorXd y = b * d.cwiseProduct(z);
        Eigen::VectorXd x = mean + sigma * a.cwiseProduct(y);
        encoding.fold(x);
        ys[k] = (x - mean).cwiseQuotient(sigma * a);
        PlacementState s;
        if (encoding.decode(x, s, distance[k])) {
          state_of[k] = static_cast<int>(states.size());
          if (!session.asked(s)) ++fresh;
          states.push_back(s);
        }
      }
      const std::vector<Score> scores = states.empty() ? std::vector<Score>() : session.evaluate(states);
      if (scores.size() < states.size()) {
        out_of_budget = true;
        break;
      }
      std::vector<double> value(lambda, std::numeric_limits<double>::infinity());
      for (int k = 0; k < lambda; ++k) {
        if (state_of[k] >= 0) value[k] = SearchSession::value(scores[state_of[k]]);
      }
      std::vector<int> order(lambda);
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
        if (value[p] != value[q]) return value[p] < value[q];
        return distance[p] < distance[q];
      });
      if (value[order[0]] < run_best) {
        run_best = value[order[0]];
        run.end = states[state_of[order[0]]];
        run.end_score = scores[state_of[order[0]]];
        stalled = 0;
      } else {
        ++stalled;
      }
      idle = fresh == 0 ? idle + 1 : 0;
      ++run.moves;

      // The update (Hansen's tutorial, eqs. 39-47), on the y of the ranked samples.
      Eigen::VectorXd yw = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < mu; ++i) yw += weights[i] * ys[order[i]];
      mean += sigma * a.cwiseProduct(yw);
      ps = (1.0 - cs) * ps + std::sqrt(cs * (2.0 - cs) * mueff) * (inv_sqrt_c * yw);
      const double ps_norm = ps.norm();
      const bool hsig =
          ps_norm / std::sqrt(1.0 - std::pow(1.0 - cs, 2.0 * (generation + 1))) / chin < 1.4 + 2.0 / (n + 1.0);
      pc = (1.0 - cc) * pc + (hsig ? std::sqrt(cc * (2.0 - cc) * mueff) : 0.0) * yw;
      Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < mu; ++i) rank_mu += weights[i] * ys[order[i]] * ys[order[i]].transpose();
      c = (1.0 - c1 - cmu) * c + c1 * (pc * pc.transpose() + (hsig ? 0.0 : cc * (2.0 - cc)) * c) + cmu * rank_mu;
      c = 0.5 * (c + c.transpose());
      sigma *= std::exp(std::min(1.0, (cs / damps) * (ps_norm / chin - 1.0)));
      for (int j = 0; j < n; ++j) {
        const Coordinate& k = encoding.coordinate(j);
        if (k.periodic) mean[j] = wrap(mean[j], k.period);
      }
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(c);
      b = eigen.eigenvectors();
      d = eigen.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
      inv_sqrt_c = b * d.cwiseInverse().asDiagonal() * b.transpose();

      // When to give up on this run.
      const double condition = d.maxCoeff() / d.minCoeff();
      if (stalled >= std::max(1, o.stall_generations) || idle >= std::max(1, o.idle_generations) ||
          condition > 1e7 || !std::isfinite(sigma) || sigma < 1e-12 || sigma * d.maxCoeff() > 1e6 || session.idle()) {
        break;
      }
    }
    if (std::isfinite(run_best)) trace.addRun(run);
    (large ? used_large : used_small) += session.used() - used_before;
    if (out_of_budget) return;
  }
}

}  // namespace placement_opt
