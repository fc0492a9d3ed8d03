#pragma once

#include "slam_plugins/likelihood_field_map.h"
#include "slam_plugins/particle_path.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// One hypothesis of a Rao-Blackwellised particle filter: where base_link is,
// the path that led there and the map built along that path. Copying a
// particle (resampling) is cheap: the map shares every tile with the
// original until one of them writes to it (copy-on-write), and the path
// shares every node.
struct Particle {
  wheelchair_hw::Pose2D pose;  // base_link in the map at the last integration
  double log_weight = 0.0;     // log importance weight since the last resampling (up to a constant)
  LikelihoodFieldMap map;      // occupancy and distance field
  ParticlePath path;           // pose at every integration, oldest first
};

}  // namespace slam_plugins
