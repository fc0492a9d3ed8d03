#pragma once

// The Hw nodelet's configuration, read from its private parameters in one
// place (the nodelet itself only builds drivers from it and moves messages).
//
//   ~lidars            list of LiDAR names (default []); each publishes <name>/scan
//                      in frame <name>_link
//   ~sensors           sensor YAML (SensorConfig); a LiDAR's mount is the entry of
//                      the same name. Default "": the mount from ~<name>/x ... below
//   ~model             chair model YAML (default "": the default chair): wheel
//                      geometry, velocity and acceleration limits, the footprint the
//                      mounts are checked against
//   ~odom_frame        default odom
//   ~base_frame        default base_link
//   ~publish_tf        odom -> base_link on tf (default true)
//   ~lcm_url           LCM provider for the raw traffic (serial chunks, CAN frames,
//                      motor commands; wheelchair_hw::LcmTraffic), default
//                      udpm://239.255.76.67:7667?ttl=0 (local only); "" turns it off
//
//   Per LiDAR, ~<name>/...
//     backend          rplidar (default) | replay (a recorded LCM log, re-run through
//                      the same decoder; its stamps are moved to now, keeping their spacing)
//                      | sim (the simulator, see ~sim below)
//     log, channel     replay: the LCM log (required) and its channel (default
//                      HW_SERIAL_<name>)
//     realtime, speed  replay: paced by the recorded stamps (default true, 1.0)
//     device           serial device (default /dev/ttyUSB0)
//     model            A1 | A2M8 | A2M7 | A3 (default A2M8): picks the baud rate
//     baud             0 (default): the model's
//     scan_mode        auto (default) | standard | express | dense | ultra
//     motor            dtr | pwm | none (default: dtr for A1, else pwm)
//     motor_pwm        default 660
//     angle_offset     rad, CCW: the device's 0 deg in the mount frame (default 0)
//     x, y, z, yaw     mount in base_link (m, rad); override the ~sensors entry
//     fov, beams       rad, count (default 2 pi, 360)
//     min_range, max_range, rate_hz   (defaults 0.15 m, 12 m, 10 Hz)
//
//   The drive base, ~base/...
//     backend          can (default) | replay (the CAN frames of an LCM log through the
//                      same signal map; commands are dropped) | sim | none (no odometry,
//                      cmd_vel ignored)
//     log, channel     replay: the LCM log (required) and its channel (default HW_CAN_base)
//     realtime, speed  replay: paced by the recorded stamps (default true, 1.0)
//     transport        slcan (default) | socketcan
//     device, baud     SLCAN serial device (default /dev/ttyACM0) and speed (115200)
//     bitrate          CAN bitrate for SLCAN (default 500000)
//     adapter_timestamps  SLCAN: stamp frames with the adapter's clock (Z1; default
//                      true; an adapter that refuses gives read-time stamps)
//     interface        SocketCAN interface (default can0)
//     signals          signal map YAML (required for can and replay; the launch file
//                      passes config/can_signals.yaml)
//     ticks_per_rev    encoder counts per wheel turn (default 4096)
//     wheel_separation, wheel_diameter                    (default: the model's)
//     max_linear_velocity, max_angular_velocity,
//     max_linear_acceleration, max_angular_acceleration  (default: the model's)
//     watchdog_timeout no cmd_vel for this long: zero command (default 0.25 s)
//     command_rate     wheel commands per second (default 50 Hz)
//
//   The simulator, for LiDARs and base of backend sim: one world under all of them,
//   in real time (wheelchair_hw::DriverBackend, loaded through pluginlib), ~sim/...
//     plugin           default wheelchair_sim/SimBackend
//     world, noise, seed, x, y, yaw, tick, range_noise: passed to the plugin
//                      (wheelchair_sim/sim_driver_backend.h lists them)
// For faster-than-real-time runs on /clock, wheelchair_sim/Sim publishes the same
// topics and tf instead (launch/hw.launch backend:=sim starts it).

#include <map>
#include <string>
#include <vector>

#include "hw_parameters.h"
#include "wheelchair_hw/diff_drive_odometry.h"
#include "wheelchair_hw/motor_commander.h"
#include "wheelchair_hw/replay_base_driver.h"
#include "wheelchair_hw/replay_lidar_driver.h"
#include "wheelchair_hw/rplidar_driver.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/slcan_transport.h"
#include "wheelchair_hw/can_socket_transport.h"

namespace wheelchair_hw {

struct HwLidarConfig {
  std::string name;
  std::string backend = "rplidar";
  SensorMount mount;
  RplidarDriver::Options rplidar;  // backend rplidar (mount copied in)
  ReplayLidarDriver::Options replay;  // backend replay (mount copied in)
};

struct HwBaseConfig {
  std::string backend = "can";  // can | replay | sim | none
  std::string transport = "slcan";
  SlcanTransport::Options slcan;
  SocketCanTransport::Options socketcan;
  std::string signals;
  ReplayBaseDriver::Options replay;  // backend replay
  DiffDriveOdometry::Options odometry;
  MotorCommander::Options commander;
  double command_rate_hz = 50.0;
};

struct HwConfig {
  std::vector<HwLidarConfig> lidars;
  HwBaseConfig base;
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  bool publish_tf = true;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string model_file;  // "" for the default chair
  // The sim backend: its plugin and its own parameters (~sim/..., as text).
  std::string sim_plugin = "wheelchair_sim/SimBackend";
  std::map<std::string, std::string> sim_parameters;
  bool usesSim() const;
  std::vector<std::string> warnings;  // unknown parameters and the like

  // Throws ConfigError naming the parameter (or file and key) on a bad value.
  static HwConfig load(const HwParameters& params);
};

}  // namespace wheelchair_hw
