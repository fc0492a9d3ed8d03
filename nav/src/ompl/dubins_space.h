#pragma once

#include <ompl/base/spaces/SE2StateSpace.h>

#include <limits>

#include "wheelchair_nav/dubins_curve.h"

namespace wheelchair_nav {

// SE(2) with Dubins curves as its distance and interpolation, on DubinsCurve:
// OMPL 1.5's own DubinsStateSpace aborts the process on an assertion for some
// near-equal states.
class DubinsSpace : public ompl::base::SE2StateSpace {
 public:
  explicit DubinsSpace(double turning_radius) : radius_(turning_radius) { setName("Dubins" + getName()); }

  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }

  double distance(const ompl::base::State* a, const ompl::base::State* b) const override {
    return curve(a, b).length();
  }

  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override {
    const DubinsCurve c = curve(from, to);
    const wheelchair_hw::Pose2D p = c.at(t * c.length());
    auto* se2 = state->as<StateType>();
    se2->setXY(p.x, p.y);
    // OMPL's SO(2) holds [-pi, pi).
    se2->setYaw(p.theta >= M_PI ? p.theta - 2.0 * M_PI : p.theta);
  }

  void sanityChecks() const override {
    using ompl::base::StateSpace;
    const int flags = ~(StateSpace::STATESPACE_INTERPOLATION | StateSpace::STATESPACE_TRIANGLE_INEQUALITY |
                        StateSpace::STATESPACE_DISTANCE_BOUND | StateSpace::STATESPACE_DISTANCE_SYMMETRIC);
    StateSpace::sanityChecks(std::numeric_limits<double>::epsilon(), std::numeric_limits<float>::epsilon(), flags);
  }

  DubinsCurve curve(const ompl::base::State* a, const ompl::base::State* b) const {
    const auto* p = a->as<StateType>();
    const auto* q = b->as<StateType>();
    return DubinsCurve::shortest({p->getX(), p->getY(), p->getYaw()}, {q->getX(), q->getY(), q->getYaw()}, radius_);
  }

 private:
  double radius_;
};

}  // namespace wheelchair_nav
