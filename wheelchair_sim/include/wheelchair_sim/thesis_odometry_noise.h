#pragma once

#include "wheelchair_sim/odometry_noise.h"

namespace wheelchair_sim {

// The dissertation's model (eqs. 4.1-4.6):
//   noisy = scale * [dx, dy, dθ] + [N(0, σx), N(0, σy), N(0, σθ)]
//   σx = a1|dx| + 0.3 a1|dy| + a2|dθ|,  σy = a1|dy| + 0.3 a1|dx| + a2|dθ|
//   σθ = a3|dθ| + a4 sqrt(dx² + dy²)
class ThesisOdometryNoise : public OdometryNoise {
 public:
  struct Options {
    double scale = 0.75;  // α1
    double a1 = 0.2;
    double a2 = 0.2;
    double a3 = 0.2;
    double a4 = 0.2;
    double cross = 0.3;  // σx's |dy| term is cross * a1 (0.06 in eq. 4.6)
  };
  ThesisOdometryNoise() = default;
  explicit ThesisOdometryNoise(const Options& options) : options_(options) {}

  std::string name() const override { return "thesis"; }
  wheelchair_hw::Pose2D apply(const wheelchair_hw::Pose2D& increment, Random& random) const override;
  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace wheelchair_sim
