#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_hw {

// The sensor configuration file: a list `sensors:` of mounts. Each mount is
// given either as `s` (perimeter coordinate) or as `x`, `y` (and `z`).
class SensorConfig {
 public:
  // The dissertation's comparison sensor: front centre, forward, 180°, 18 m.
  static SensorMount defaultSensor(const WheelchairModel& model);
  static std::vector<SensorMount> defaults(const WheelchairModel& model);

  // Loads and validates; throws ConfigError naming the file and key.
  static std::vector<SensorMount> load(const std::string& file, const WheelchairModel& model);
  static std::vector<SensorMount> parse(const std::string& yaml_text, const std::string& file,
                                        const WheelchairModel& model);
  // Checks one mount; `where` names it in the error (file, key path).
  static void validate(const SensorMount& mount, const WheelchairModel& model,
                       const std::string& file, const std::string& where);
  // Writes mounts back as a sensor YAML (x, y, z form).
  static std::string toYaml(const std::vector<SensorMount>& mounts);
};

}  // namespace wheelchair_hw
