#pragma once

namespace wheelchair_hw {

// Body velocity as cmd_vel carries it: linear x (m/s), angular z (rad/s).
struct VelocityCommand {
  double linear = 0.0;
  double angular = 0.0;
};

}  // namespace wheelchair_hw
