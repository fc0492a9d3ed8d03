#pragma once

// What the Optimiser nodelet publishes, built by plain functions that need no
// ROS master (nor ros::init), so that they can be unit-tested on their own.

#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "placement_opt/optimisation_run.h"
#include "placement_opt/placement_state.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace placement_opt {

// A state as JSON: [{"s": .., "yaw_deg": .., "fov_deg": .., "range_m": ..,
// "z_m": .., "beams_per_deg": ..}, ...], one object per sensor.
std::string stateJson(const PlacementState& state);

// One progress report as a JSON object on one line: optimiser,
// optimiser_index, optimiser_count, used, budget, computed, from_store,
// elapsed_s, eta_s (null when unknown), best_value (null while there is no
// best) and best (stateJson, null while there is no best).
std::string progressJson(const OptimisationRun::Progress& progress);

struct PlacementMarkerOptions {
  std::string frame_id = "base_link";
  double fan_radius = 1.0;        // m; a FOV wedge reaches min(this, the sensor's max range)
  double fan_step_deg = 5.0;      // angle of one triangle of a wedge
  double arrow_length = 0.25;     // m
};

// The chair and a placement for rviz, all in options.frame_id and
// frame-locked: ns "footprint" (id 0) the chair's footprint and ns
// "perimeter" (id 0) the placement perimeter, as closed LINE_STRIPs at z = 0;
// per mount i, ns "sensor" (id i) an ARROW at the mount pointing along its
// yaw, and ns "fov" (id i) a translucent TRIANGLE_LIST fan covering its FOV.
// Stamps are zero (rviz uses the latest transform).
visualization_msgs::MarkerArray placementMarkers(const wheelchair_hw::WheelchairModel& model,
                                                 const std::vector<wheelchair_hw::SensorMount>& mounts,
                                                 const PlacementMarkerOptions& options = {});

}  // namespace placement_opt
