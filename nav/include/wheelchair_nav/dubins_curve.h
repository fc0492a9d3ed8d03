#pragma once

#include <array>

#include "wheelchair_hw/pose2d.h"

namespace wheelchair_nav {

// The shortest forward-only path of bounded curvature between two poses
// (Dubins, 1957): three segments, each a left arc, a right arc or a straight,
// of one of the six words LSL, RSR, LSR, RSL, RLR, LRL. Every candidate is
// checked by driving it to the end pose, so a word whose closed form is
// numerically off (near-equal poses, near-tangent circles) is skipped rather
// than trusted; there is always a valid one.
class DubinsCurve {
 public:
  enum class Segment { kLeft, kStraight, kRight };
  enum class Word { kLSL, kRSR, kLSR, kRSL, kRLR, kLRL };

  // radius > 0 (m); poses with finite fields (else std::invalid_argument).
  static DubinsCurve shortest(const wheelchair_hw::Pose2D& from, const wheelchair_hw::Pose2D& to, double radius);

  Word word() const { return word_; }
  std::array<Segment, 3> segments() const { return segmentsOf(word_); }
  // The segments' lengths (m): arcs as arc length.
  const std::array<double, 3>& lengths() const { return lengths_; }
  double length() const { return lengths_[0] + lengths_[1] + lengths_[2]; }
  // The pose after driving s metres along the curve (clamped to [0, length]).
  wheelchair_hw::Pose2D at(double s) const;
  const wheelchair_hw::Pose2D& from() const { return from_; }

  static std::array<Segment, 3> segmentsOf(Word word);

 private:
  wheelchair_hw::Pose2D from_;
  double radius_ = 1.0;
  Word word_ = Word::kLSL;
  std::array<double, 3> lengths_{{0.0, 0.0, 0.0}};
};

}  // namespace wheelchair_nav
