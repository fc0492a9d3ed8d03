#include "wheelchair_sim/odometry_noise.h"

#include <cmath>
#include <stdexcept>

#include "wheelchair_sim/no_odometry_noise.h"
#include "wheelchair_sim/probabilistic_odometry_noise.h"
#include "wheelchair_sim/thesis_odometry_noise.h"

namespace wheelchair_sim {

using wheelchair_hw::normalizeAngle;
using wheelchair_hw::Pose2D;

std::unique_ptr<OdometryNoise> OdometryNoise::create(const std::string& name) {
  if (name == "thesis") return std::make_unique<ThesisOdometryNoise>();
  if (name == "probabilistic") return std::make_unique<ProbabilisticOdometryNoise>();
  if (name == "none") return std::make_unique<NoOdometryNoise>();
  throw std::invalid_argument("unknown odometry noise model '" + name + "' (choose thesis, probabilistic or none)");
}

Pose2D ThesisOdometryNoise::apply(const Pose2D& d, Random& random) const {
  const Options& o = options_;
  const double ax = std::fabs(d.x), ay = std::fabs(d.y), at = std::fabs(d.theta);
  const double sigma_x = o.a1 * ax + o.cross * o.a1 * ay + o.a2 * at;
  const double sigma_y = o.a1 * ay + o.cross * o.a1 * ax + o.a2 * at;
  const double sigma_t = o.a3 * at + o.a4 * std::sqrt(d.x * d.x + d.y * d.y);
  // Always three draws per tick, so the random stream does not depend on the motion.
  const double nx = random.normal(), ny = random.normal(), nt = random.normal();
  return {o.scale * d.x + sigma_x * nx, o.scale * d.y + sigma_y * ny, o.scale * d.theta + sigma_t * nt};
}

Pose2D ProbabilisticOdometryNoise::apply(const Pose2D& d, Random& random) const {
  const Options& o = options_;
  double trans = std::sqrt(d.x * d.x + d.y * d.y);
  double rot1 = trans < 1e-9 ? 0.0 : std::atan2(d.y, d.x);
  // Driving backwards: a negative translation, not a half turn.
  if (std::fabs(rot1) > 0.5 * M_PI) {
    rot1 = normalizeAngle(rot1 - M_PI);
    trans = -trans;
  }
  const double rot2 = normalizeAngle(d.theta - rot1);
  const double n1 = random.normal(), n2 = random.normal(), n3 = random.normal();
  const double r1 = rot1 - std::sqrt(o.alpha1 * rot1 * rot1 + o.alpha2 * trans * trans) * n1;
  const double tr = trans - std::sqrt(o.alpha3 * trans * trans + o.alpha4 * (rot1 * rot1 + rot2 * rot2)) * n2;
  const double r2 = rot2 - std::sqrt(o.alpha1 * rot2 * rot2 + o.alpha2 * trans * trans) * n3;
  return {tr * std::cos(r1), tr * std::sin(r1), normalizeAngle(r1 + r2)};
}

}  // namespace wheelchair_sim
