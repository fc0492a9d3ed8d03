#include "wheelchair_nav/dubins_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

namespace {

double mod2pi(double a) {
  const double m = std::fmod(a, 2.0 * M_PI);
  return m < 0.0 ? m + 2.0 * M_PI : m;
}

// One segment of s metres from p.
Pose2D drive(const Pose2D& p, DubinsCurve::Segment segment, double s, double radius) {
  switch (segment) {
    case DubinsCurve::Segment::kLeft: {
      const double th = p.theta + s / radius;
      return {p.x + radius * (std::sin(th) - std::sin(p.theta)), p.y - radius * (std::cos(th) - std::cos(p.theta)),
              wheelchair_hw::normalizeAngle(th)};
    }
    case DubinsCurve::Segment::kRight: {
      const double th = p.theta - s / radius;
      return {p.x - radius * (std::sin(th) - std::sin(p.theta)), p.y + radius * (std::cos(th) - std::cos(p.theta)),
              wheelchair_hw::normalizeAngle(th)};
    }
    case DubinsCurve::Segment::kStraight:
    default:
      return {p.x + s * std::cos(p.theta), p.y + s * std::sin(p.theta), p.theta};
  }
}

// The word's segment lengths in radii, from the closed forms in the frame
// where the chord runs along +x with length d; false if the word has none.
bool candidate(DubinsCurve::Word word, double d, double a, double b, double out[3]) {
  const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b), cab = std::cos(a - b);
  constexpr double kSlack = 1e-9;  // rounding of squares that are zero
  using W = DubinsCurve::Word;
  switch (word) {
    case W::kLSL: {
      const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
      if (p2 < -kSlack) return false;
      const double h = std::atan2(cb - ca, d + sa - sb);
      out[0] = mod2pi(h - a);
      out[1] = std::sqrt(std::max(0.0, p2));
      out[2] = mod2pi(b - h);
      return true;
    }
    case W::kRSR: {
      const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
      if (p2 < -kSlack) return false;
      const double h = std::atan2(ca - cb, d - sa + sb);
      out[0] = mod2pi(a - h);
      out[1] = std::sqrt(std::max(0.0, p2));
      out[2] = mod2pi(h - b);
      return true;
    }
    case W::kLSR: {
      const double p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
      if (p2 < -kSlack) return false;
      const double p = std::sqrt(std::max(0.0, p2));
      const double h = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      out[0] = mod2pi(h - a);
      out[1] = p;
      out[2] = mod2pi(h - b);
      return true;
    }
    case W::kRSL: {
      const double p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
      if (p2 < -kSlack) return false;
      const double p = std::sqrt(std::max(0.0, p2));
      const double h = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      out[0] = mod2pi(a - h);
      out[1] = p;
      out[2] = mod2pi(b - h);
      return true;
    }
    case W::kRLR: {
      const double c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
      if (std::fabs(c) > 1.0 + kSlack) return false;
      const double p = mod2pi(2.0 * M_PI - std::acos(std::clamp(c, -1.0, 1.0)));
      out[0] = mod2pi(a - std::atan2(ca - cb, d - sa + sb) + 0.5 * p);
      out[1] = p;
      out[2] = mod2pi(a - b - out[0] + p);
      return true;
    }
    case W::kLRL:
    default: {
      const double c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
      if (std::fabs(c) > 1.0 + kSlack) return false;
      const double p = mod2pi(2.0 * M_PI - std::acos(std::clamp(c, -1.0, 1.0)));
      out[0] = mod2pi(-a + std::atan2(cb - ca, d + sa - sb) + 0.5 * p);
      out[1] = p;
      out[2] = mod2pi(b - a - out[0] + p);
      return true;
    }
  }
}

}  // namespace

std::array<DubinsCurve::Segment, 3> DubinsCurve::segmentsOf(Word word) {
  using S = Segment;
  switch (word) {
    case Word::kLSL: return {{S::kLeft, S::kStraight, S::kLeft}};
    case Word::kRSR: return {{S::kRight, S::kStraight, S::kRight}};
    case Word::kLSR: return {{S::kLeft, S::kStraight, S::kRight}};
    case Word::kRSL: return {{S::kRight, S::kStraight, S::kLeft}};
    case Word::kRLR: return {{S::kRight, S::kLeft, S::kRight}};
    case Word::kLRL:
    default: return {{S::kLeft, S::kRight, S::kLeft}};
  }
}

DubinsCurve DubinsCurve::shortest(const Pose2D& from, const Pose2D& to, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) throw std::invalid_argument("DubinsCurve: radius must be > 0");
  for (double v : {from.x, from.y, from.theta, to.x, to.y, to.theta}) {
    if (!std::isfinite(v)) throw std::invalid_argument("DubinsCurve: poses must be finite");
  }
  DubinsCurve best;
  best.from_ = from;
  best.radius_ = radius;
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / radius;
  const double phi = d > 0.0 ? std::atan2(dy, dx) : 0.0;
  const double a = mod2pi(from.theta - phi), b = mod2pi(to.theta - phi);
  // How near the driven end must come to `to`: rounding grows with the length.
  const double tolerance = 1e-6 * (radius + std::hypot(dx, dy));
  // At `to` already (the closed forms would give a full loop).
  if (std::hypot(dx, dy) <= tolerance && std::fabs(wheelchair_hw::normalizeAngle(to.theta - from.theta)) * radius <= tolerance) {
    return best;
  }
  double best_length = std::numeric_limits<double>::infinity();
  for (Word w : {Word::kLSL, Word::kRSR, Word::kLSR, Word::kRSL, Word::kRLR, Word::kLRL}) {
    double t[3];
    if (!candidate(w, d, a, b, t)) continue;
    const double length = radius * (t[0] + t[1] + t[2]);
    if (!(length < best_length)) continue;
    const std::array<Segment, 3> segs = segmentsOf(w);
    Pose2D p = from;
    for (int i = 0; i < 3; ++i) p = drive(p, segs[i], radius * t[i], radius);
    const double heading_error = std::fabs(wheelchair_hw::normalizeAngle(p.theta - to.theta));
    if (std::hypot(p.x - to.x, p.y - to.y) > tolerance || heading_error * radius > tolerance) continue;
    best_length = length;
    best.word_ = w;
    best.lengths_ = {{radius * t[0], radius * t[1], radius * t[2]}};
  }
  if (!std::isfinite(best_length)) {
    // Not reached for finite poses (every pair has a valid word); kept so
    // that a curve is always defined: a straight to `to`.
    best.word_ = Word::kLSL;
    best.lengths_ = {{0.0, std::hypot(dx, dy), 0.0}};
  }
  return best;
}

Pose2D DubinsCurve::at(double s) const {
  const std::array<Segment, 3> segs = segments();
  Pose2D p = from_;
  double left = std::max(0.0, s);
  for (int i = 0; i < 3; ++i) {
    const double step = std::min(left, lengths_[i]);
    p = drive(p, segs[i], step, radius_);
    left -= step;
    if (left <= 0.0) break;
  }
  return p;
}

}  // namespace wheelchair_nav
