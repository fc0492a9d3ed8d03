#include "placement_opt/state_space.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace placement_opt {

using wheelchair_hw::PerimeterPoint;
using wheelchair_hw::SensorMount;

namespace {
constexpr double kEps = 1e-9;
constexpr double kDeg = M_PI / 180.0;

void checkVariable(const StateSpace::Variable& v, const std::string& name) {
  if (!std::isfinite(v.min) || !std::isfinite(v.max) || !std::isfinite(v.step) || !std::isfinite(v.fixed)) {
    throw std::invalid_argument(name + ": values must be finite");
  }
  if (v.free) {
    if (!(v.min <= v.max)) throw std::invalid_argument(name + ": min must not exceed max");
    if (!(v.step > 0.0)) throw std::invalid_argument(name + ": step must be > 0");
  }
}

// The grid values of a variable: min, min + step, ..., up to max.
std::vector<double> gridValues(const StateSpace::Variable& v) {
  if (!v.free) return {v.fixed};
  std::vector<double> out;
  for (int k = 0;; ++k) {
    const double x = v.min + k * v.step;
    if (x > v.max + kEps) break;
    out.push_back(x);
  }
  return out;
}

double snapTo(const StateSpace::Variable& v, double x) {
  if (!v.free) return v.fixed;
  const double k = std::round((x - v.min) / v.step);
  return std::min(v.max, std::max(v.min, v.min + k * v.step));
}
}  // namespace

StateSpace::StateSpace(const Options& options, const wheelchair_hw::WheelchairModel& model)
    : options_(options), model_(model) {
  if (options_.sensors < 1 || options_.sensors > 4) throw std::invalid_argument("sensors: must be 1 to 4");
  if (!(options_.s_step > 0.0)) throw std::invalid_argument("s_step: must be > 0");
  if (!(options_.yaw_step > 0.0)) throw std::invalid_argument("yaw_step: must be > 0");
  checkVariable(options_.fov, "fov");
  checkVariable(options_.range, "range");
  checkVariable(options_.z, "z");
  checkVariable(options_.beams_per_deg, "beams_per_deg");
  if (options_.fov.free ? (options_.fov.min <= 0.0 || options_.fov.max > 360.0)
                        : (options_.fov.fixed <= 0.0 || options_.fov.fixed > 360.0)) {
    throw std::invalid_argument("fov: must lie in (0, 360]");
  }
  if ((options_.range.free ? options_.range.min : options_.range.fixed) <= 0.0) {
    throw std::invalid_argument("range: must be > 0");
  }
  if ((options_.beams_per_deg.free ? options_.beams_per_deg.min : options_.beams_per_deg.fixed) <= 0.0) {
    throw std::invalid_argument("beams_per_deg: must be > 0");
  }
  for (const auto& f : options_.forbidden) {
    if (!(f.first <= f.second) || !std::isfinite(f.first) || !std::isfinite(f.second)) {
      throw std::invalid_argument("forbidden: each zone needs from <= to");
    }
  }
  const double length = model_.perimeter.length();
  if (options_.free_s) {
    for (int k = 0;; ++k) {
      const double s = k * options_.s_step;
      if (s > length - kEps) break;
      if (!forbidden(s)) s_values_.push_back(s);
    }
  } else {
    if (options_.fixed_s < 0.0 || options_.fixed_s > length) throw std::invalid_argument("fixed_s: outside the perimeter");
    if (forbidden(options_.fixed_s)) throw std::invalid_argument("fixed_s: lies in a forbidden zone");
    s_values_.push_back(options_.fixed_s);
  }
  if (s_values_.empty()) throw std::invalid_argument("forbidden: the zones cover the whole perimeter");
  if (static_cast<int>(s_values_.size()) < options_.sensors) {
    throw std::invalid_argument("sensors: more sensors than free perimeter positions");
  }
}

bool StateSpace::forbidden(double s) const {
  for (const auto& f : options_.forbidden) {
    if (s >= f.first - kEps && s <= f.second + kEps) return true;
  }
  return false;
}

void StateSpace::yawLimits(double s, double& lo, double& hi) const {
  const PerimeterPoint p = model_.perimeter.at(s);
  // The outward normal in [0, 360): front 0, left 90, back 180, right 270 (Table 4.1).
  double normal = std::fmod(p.normal_yaw / kDeg, 360.0);
  if (normal < -kEps) normal += 360.0;
  normal = std::round(normal * 1e6) / 1e6;
  if (normal >= 360.0) normal -= 360.0;
  lo = normal - 90.0;
  hi = normal + 90.0;
}

double StateSpace::snapYaw(double s, double yaw) const {
  double lo, hi;
  yawLimits(s, lo, hi);
  if (!options_.free_yaw) yaw = options_.fixed_yaw;
  // Bring the angle into [lo, lo + 360) before clamping.
  while (yaw < lo - kEps) yaw += 360.0;
  while (yaw >= lo + 360.0 - kEps) yaw -= 360.0;
  if (options_.free_yaw) yaw = std::round(yaw / options_.yaw_step) * options_.yaw_step;
  if (yaw > hi + kEps) {
    // Past the upper limit: to whichever limit is nearer round the circle.
    yaw = (yaw - hi < lo + 360.0 - yaw) ? hi : lo;
  }
  return std::min(hi, std::max(lo, yaw));
}

PlacementState StateSpace::snap(PlacementState state) const {
  for (SensorGene& g : state.sensors) {
    // The nearest allowed perimeter coordinate, round the closed perimeter.
    const double length = model_.perimeter.length();
    double best = s_values_.front(), best_d = 1e18;
    for (double s : s_values_) {
      double d = std::fabs(std::fmod(g.s - s, length));
      d = std::min(d, length - d);
      if (d < best_d - kEps) {
        best_d = d;
        best = s;
      }
    }
    g.s = best;
    g.yaw_deg = snapYaw(g.s, g.yaw_deg);
    g.fov_deg = snapTo(options_.fov, g.fov_deg);
    g.range_m = snapTo(options_.range, g.range_m);
    g.z_m = snapTo(options_.z, g.z_m);
    g.beams_per_deg = snapTo(options_.beams_per_deg, g.beams_per_deg);
  }
  state.canonicalize();
  return state;
}

std::string StateSpace::check(const PlacementState& state) const {
  if (static_cast<int>(state.sensors.size()) != options_.sensors) {
    return "has " + std::to_string(state.sensors.size()) + " sensors, the space " + std::to_string(options_.sensors);
  }
  std::set<long long> positions;
  for (std::size_t i = 0; i < state.sensors.size(); ++i) {
    const SensorGene& g = state.sensors[i];
    const std::string who = "sensor " + std::to_string(i) + ": ";
    if (forbidden(g.s)) return who + "perimeter coordinate in a forbidden zone";
    if (g.s < -kEps || g.s > model_.perimeter.length() + kEps) return who + "perimeter coordinate off the perimeter";
    double lo, hi;
    yawLimits(g.s, lo, hi);
    double yaw = g.yaw_deg;
    while (yaw < lo - kEps) yaw += 360.0;
    while (yaw >= lo + 360.0 - kEps) yaw -= 360.0;
    if (yaw > hi + kEps) return who + "orientation outside its side's limits (Table 4.1)";
    auto inside = [](const Variable& v, double x) { return !v.free ? std::fabs(x - v.fixed) < 1e-6 : x >= v.min - kEps && x <= v.max + kEps; };
    if (!inside(options_.fov, g.fov_deg)) return who + "FOV outside its limits";
    if (!inside(options_.range, g.range_m)) return who + "range outside its limits";
    if (!inside(options_.z, g.z_m)) return who + "height outside its limits";
    if (!inside(options_.beams_per_deg, g.beams_per_deg)) return who + "resolution outside its limits";
    if (!positions.insert(std::llround(g.s * 1e6)).second) return who + "shares its perimeter position with another";
  }
  return "";
}

PlacementState StateSpace::random(std::mt19937_64& rng) const {
  const std::vector<double> fovs = gridValues(options_.fov), ranges = gridValues(options_.range),
                            zs = gridValues(options_.z), res = gridValues(options_.beams_per_deg);
  auto pick = [&](const std::vector<double>& v) {
    return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
  };
  while (true) {
    PlacementState state;
    for (int i = 0; i < options_.sensors; ++i) {
      SensorGene g;
      g.s = pick(s_values_);
      double lo, hi;
      yawLimits(g.s, lo, hi);
      if (options_.free_yaw) {
        const int steps = static_cast<int>(std::floor((hi - lo) / options_.yaw_step + kEps));
        const double first = std::ceil(lo / options_.yaw_step - kEps) * options_.yaw_step;
        g.yaw_deg = first + options_.yaw_step * std::uniform_int_distribution<int>(0, std::max(0, steps))(rng);
        g.yaw_deg = std::min(g.yaw_deg, hi);
      } else {
        g.yaw_deg = snapYaw(g.s, options_.fixed_yaw);
      }
      g.fov_deg = pick(fovs);
      g.range_m = pick(ranges);
      g.z_m = pick(zs);
      g.beams_per_deg = pick(res);
      state.sensors.push_back(g);
    }
    state.canonicalize();
    if (check(state).empty()) return state;
  }
}

std::vector<PlacementState> StateSpace::neighbours(const PlacementState& state) const {
  std::vector<PlacementState> out;
  std::set<std::string> seen = {state.key()};
  auto consider = [&](PlacementState candidate) {
    candidate.canonicalize();
    if (!check(candidate).empty()) return;
    if (seen.insert(candidate.key()).second) out.push_back(candidate);
  };
  auto stepVariable = [&](const Variable& v, double SensorGene::*field, std::size_t i) {
    if (!v.free) return;
    for (int dir : {+1, -1}) {
      PlacementState c = state;
      const double x = c.sensors[i].*field + dir * v.step;
      if (x < v.min - kEps || x > v.max + kEps) continue;
      c.sensors[i].*field = x;
      consider(c);
    }
  };
  for (std::size_t i = 0; i < state.sensors.size(); ++i) {
    if (options_.free_s && s_values_.size() > 1) {
      // The neighbouring allowed positions, round the perimeter.
      const auto it = std::min_element(s_values_.begin(), s_values_.end(), [&](double a, double b) {
        return std::fabs(a - state.sensors[i].s) < std::fabs(b - state.sensors[i].s);
      });
      const std::size_t k = static_cast<std::size_t>(it - s_values_.begin()), n = s_values_.size();
      for (std::size_t j : {(k + 1) % n, (k + n - 1) % n}) {
        PlacementState c = state;
        c.sensors[i].s = s_values_[j];
        // A new side may allow other orientations: keep the nearest allowed one.
        c.sensors[i].yaw_deg = snapYaw(c.sensors[i].s, c.sensors[i].yaw_deg);
        consider(c);
      }
    }
    if (options_.free_yaw) {
      for (int dir : {+1, -1}) {
        PlacementState c = state;
        c.sensors[i].yaw_deg += dir * options_.yaw_step;
        consider(c);
      }
    }
    stepVariable(options_.fov, &SensorGene::fov_deg, i);
    stepVariable(options_.range, &SensorGene::range_m, i);
    stepVariable(options_.z, &SensorGene::z_m, i);
    stepVariable(options_.beams_per_deg, &SensorGene::beams_per_deg, i);
  }
  return out;
}

std::vector<SensorMount> StateSpace::mounts(const PlacementState& state, const SensorMount& base) const {
  std::vector<SensorMount> out;
  for (std::size_t i = 0; i < state.sensors.size(); ++i) {
    const SensorGene& g = state.sensors[i];
    SensorMount m = base;
    m.name = "laser" + std::to_string(i);
    const PerimeterPoint p = model_.perimeter.at(g.s);
    m.x = p.x;
    m.y = p.y;
    m.z = g.z_m;
    m.yaw = wheelchair_hw::normalizeAngle(g.yaw_deg * kDeg);
    m.fov = g.fov_deg * kDeg;
    m.max_range = g.range_m;
    const int beams = static_cast<int>(std::lround(g.fov_deg * g.beams_per_deg));
    m.beams = m.fullCircle() ? std::max(1, beams) : std::max(2, beams + 1);
    out.push_back(m);
  }
  return out;
}

}  // namespace placement_opt
