#include "hw_config.h"

#include <cmath>
#include <set>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_hw {

namespace {

// A2M8/A1 datasheet range; the A2M7 and A3 reach further, set ~<name>/max_range.
constexpr double kDefaultMaxRange = 12.0;

const SensorMount* findMount(const std::vector<SensorMount>& mounts, const std::string& name) {
  for (const SensorMount& m : mounts) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

HwLidarConfig loadLidar(const HwParameters& p, const std::string& name, const std::vector<SensorMount>& mounts,
                        const std::string& sensors_file, const WheelchairModel& model, HwConfig& config) {
  const std::string k = name + "/";
  HwLidarConfig c;
  c.name = name;
  c.backend = p.choice(k + "backend", "rplidar", {"rplidar", "replay", "sim"});

  // The mount: the sensor file's entry of this name, else the defaults of a
  // full-circle RPLidar at base_link; single values given as parameters win.
  if (!sensors_file.empty()) {
    const SensorMount* m = findMount(mounts, name);
    if (!m) p.fail("sensors", "'" + sensors_file + "' has no sensor named '" + name + "' (listed in ~lidars)");
    c.mount = *m;
  } else {
    c.mount.fov = 2.0 * M_PI;
    c.mount.beams = 360;
    c.mount.max_range = kDefaultMaxRange;
    c.mount.z = 0.0;
  }
  SensorMount& m = c.mount;
  m.name = name;
  m.x = p.number(k + "x", m.x);
  m.y = p.number(k + "y", m.y);
  m.z = p.number(k + "z", m.z);
  m.yaw = p.number(k + "yaw", m.yaw);
  m.fov = p.number(k + "fov", m.fov);
  m.beams = p.integer(k + "beams", m.beams);
  m.min_range = p.number(k + "min_range", m.min_range);
  m.max_range = p.number(k + "max_range", m.max_range);
  m.rate_hz = p.number(k + "rate_hz", m.rate_hz);
  m.noise_std = 0.0;  // a real device: its noise is its own
  if (!(m.fov > 0.0 && m.fov <= 2.0 * M_PI + 1e-9)) p.fail(k + "fov", "must be in (0, 2 pi] rad");
  if (m.beams < 1 || m.beams > 100000) p.fail(k + "beams", "must be in [1, 100000]");
  if (!(m.min_range >= 0.0 && m.min_range < m.max_range)) p.fail(k + "min_range", "must be in [0, max_range)");
  if (!(m.rate_hz > 0.0 && m.rate_hz <= 100.0)) p.fail(k + "rate_hz", "must be in (0, 100] Hz");
  // The rest (height, on the chair): the error names ~<name>.<key>.
  SensorConfig::validate(m, model, "ROS parameters", "~" + name);

  for (const std::string& u :
       p.unknown(name, {"backend", "device", "model", "baud", "scan_mode", "motor", "motor_pwm", "angle_offset", "x",
                        "y", "z", "yaw", "fov", "beams", "min_range", "max_range", "rate_hz", "file", "log", "channel",
                        "realtime", "speed"})) {
    config.warnings.push_back("unknown parameter " + u + " (ignored)");
  }
  if (c.backend == "sim") return c;
  if (c.backend == "replay") {
    ReplayLidarDriver::Options& o = c.replay;
    o.log_path = p.text(k + "log", "");
    if (o.log_path.empty()) p.fail(k + "log", "the replay backend needs the LCM log to play");
    o.channel = p.text(k + "channel", "HW_SERIAL_" + name);
    o.realtime = p.boolean(k + "realtime", true);
    o.speed = p.number(k + "speed", 1.0);
    if (!(o.speed > 0.0)) p.fail(k + "speed", "must be > 0");
    o.angle_offset = p.number(k + "angle_offset", 0.0);
    o.mount = m;
    return c;
  }

  RplidarDriver::Options& r = c.rplidar;
  r.device = p.text(k + "device", r.device);
  if (r.device.empty()) p.fail(k + "device", "must not be empty");
  r.model = p.text(k + "model", r.model);
  r.baud = p.integer(k + "baud", 0);
  if (r.baud < 0) p.fail(k + "baud", "must be > 0 (or 0: the model's)");
  if (r.baud == 0 && RplidarDriver::baudForModel(r.model) == 0) {
    p.fail(k + "model", "unknown RPLidar model '" + r.model + "' (A1, A2M8, A2M7, A3; or give ~" + k + "baud)");
  }
  r.scan_mode = p.choice(k + "scan_mode", "auto", {"auto", "standard", "express", "dense", "ultra"});
  const bool a1 = r.model.compare(0, 2, "A1") == 0;
  r.motor = p.choice(k + "motor", a1 ? "dtr" : "pwm", {"dtr", "pwm", "none"});
  r.motor_pwm = p.integer(k + "motor_pwm", r.motor_pwm);
  if (r.motor_pwm < 0 || r.motor_pwm > 1023) p.fail(k + "motor_pwm", "must be in [0, 1023]");
  r.angle_offset = p.number(k + "angle_offset", 0.0);
  r.mount = m;
  r.beams = 0;  // the mount's
  return c;
}

HwBaseConfig loadBase(const HwParameters& p, const WheelchairModel& model, HwConfig& config) {
  HwBaseConfig b;
  b.backend = p.choice("base/backend", "can", {"can", "replay", "sim", "none"});
  for (const std::string& u :
       p.unknown("base", {"backend", "log", "channel", "realtime", "speed", "transport", "device", "baud", "bitrate", "adapter_timestamps",
                          "interface", "signals", "ticks_per_rev",
                          "wheel_separation", "wheel_diameter", "max_linear_velocity", "max_angular_velocity",
                          "max_linear_acceleration", "max_angular_acceleration", "watchdog_timeout",
                          "command_rate"})) {
    config.warnings.push_back("unknown parameter " + u + " (ignored)");
  }
  if (b.backend == "none") return b;

  if (b.backend == "replay") {
    ReplayBaseDriver::Options& o = b.replay;
    o.log_path = p.text("base/log", "");
    if (o.log_path.empty()) p.fail("base/log", "the replay backend needs the LCM log to play");
    o.channel = p.text("base/channel", "HW_CAN_base");
    o.realtime = p.boolean("base/realtime", true);
    o.speed = p.number("base/speed", 1.0);
    if (!(o.speed > 0.0)) p.fail("base/speed", "must be > 0");
  } else if (b.backend == "can") {
    b.transport = p.choice("base/transport", "slcan", {"slcan", "socketcan"});
  }
  if (b.backend == "can" && b.transport == "slcan") {
    b.slcan.device = p.text("base/device", b.slcan.device);
    if (b.slcan.device.empty()) p.fail("base/device", "must not be empty");
    b.slcan.baud = p.integer("base/baud", b.slcan.baud);
    if (b.slcan.baud <= 0) p.fail("base/baud", "must be > 0");
    b.slcan.bitrate = p.integer("base/bitrate", b.slcan.bitrate);
    static const int kBitrates[] = {10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};
    bool ok = false;
    for (int r : kBitrates) ok = ok || r == b.slcan.bitrate;
    if (!ok) p.fail("base/bitrate", "not an SLCAN bitrate (10k, 20k, 50k, 100k, 125k, 250k, 500k, 800k, 1M)");
    b.slcan.timestamps = p.boolean("base/adapter_timestamps", b.slcan.timestamps);
  } else if (b.backend == "can") {
    b.socketcan.interface = p.text("base/interface", b.socketcan.interface);
    if (b.socketcan.interface.empty()) p.fail("base/interface", "must not be empty");
  }
  if (b.backend != "sim") b.signals = p.requiredText("base/signals");

  b.odometry = DiffDriveOdometry::Options::fromModel(model);
  b.odometry.ticks_per_revolution = p.positive("base/ticks_per_rev", b.odometry.ticks_per_revolution);
  b.odometry.wheel_separation = p.positive("base/wheel_separation", b.odometry.wheel_separation);
  b.odometry.wheel_diameter = p.positive("base/wheel_diameter", b.odometry.wheel_diameter);
  b.odometry.counter_bits = 64;  // CanBaseDriver already unwraps the counters at their signal's width

  b.commander = MotorCommander::Options::fromModel(model);
  b.commander.wheel_separation = b.odometry.wheel_separation;
  b.commander.wheel_diameter = b.odometry.wheel_diameter;
  b.commander.max_linear_velocity = p.positive("base/max_linear_velocity", b.commander.max_linear_velocity);
  b.commander.max_angular_velocity = p.positive("base/max_angular_velocity", b.commander.max_angular_velocity);
  b.commander.max_linear_acceleration =
      p.positive("base/max_linear_acceleration", b.commander.max_linear_acceleration);
  b.commander.max_angular_acceleration =
      p.positive("base/max_angular_acceleration", b.commander.max_angular_acceleration);
  b.commander.watchdog_timeout_s = p.positive("base/watchdog_timeout", b.commander.watchdog_timeout_s);
  b.command_rate_hz = p.positive("base/command_rate", b.command_rate_hz);
  if (b.command_rate_hz > 1000.0) p.fail("base/command_rate", "must be <= 1000 Hz");
  if (1.0 / b.command_rate_hz > 0.5 * b.commander.watchdog_timeout_s) {
    p.fail("base/command_rate", "too slow for the watchdog: give at least 2 commands per ~base/watchdog_timeout");
  }
  return b;
}

}  // namespace

HwConfig HwConfig::load(const HwParameters& p) {
  HwConfig c;
  const std::vector<std::string> names = p.names("lidars", {});
  std::set<std::string> known{"lidars", "sensors", "model", "odom_frame", "base_frame", "publish_tf", "lcm_url", "base",
                              "sim"};
  known.insert(names.begin(), names.end());  // their groups are checked per LiDAR
  for (const std::string& u : p.unknown("", known)) c.warnings.push_back("unknown parameter " + u + " (ignored)");

  c.odom_frame = p.text("odom_frame", c.odom_frame);
  if (c.odom_frame.empty()) p.fail("odom_frame", "must not be empty");
  c.base_frame = p.text("base_frame", c.base_frame);
  if (c.base_frame.empty()) p.fail("base_frame", "must not be empty");
  c.publish_tf = p.boolean("publish_tf", c.publish_tf);
  c.lcm_url = p.text("lcm_url", c.lcm_url);

  c.model_file = p.text("model", "");
  const WheelchairModel model = c.model_file.empty() ? WheelchairModel() : WheelchairModel::load(c.model_file);
  const std::string sensors_file = p.text("sensors", "");
  const std::vector<SensorMount> mounts =
      sensors_file.empty() ? std::vector<SensorMount>() : SensorConfig::load(sensors_file, model);

  for (const std::string& name : names) {
    if (name == "base") p.fail("lidars", "'base' is reserved for the drive base's parameters");
    c.lidars.push_back(loadLidar(p, name, mounts, sensors_file, model, c));
  }
  c.base = loadBase(p, model, c);

  c.sim_parameters = p.scalars("sim");
  auto plugin = c.sim_parameters.find("plugin");
  if (plugin != c.sim_parameters.end()) {
    c.sim_plugin = plugin->second;
    if (c.sim_plugin.empty()) p.fail("sim/plugin", "must not be empty");
    c.sim_parameters.erase(plugin);
  }
  if (!c.usesSim() && !c.sim_parameters.empty()) {
    c.warnings.push_back("~sim is set but no LiDAR and not the base use backend sim (ignored)");
  }
  return c;
}

bool HwConfig::usesSim() const {
  if (base.backend == "sim") return true;
  for (const HwLidarConfig& l : lidars) {
    if (l.backend == "sim") return true;
  }
  return false;
}

}  // namespace wheelchair_hw
