// write_urdf [--sensors FILE] [--model FILE]: prints the chair's URDF (robot_description).
#include <cstring>
#include <iostream>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_hw/urdf_writer.h"

int main(int argc, char** argv) {
  std::string sensors_file, model_file;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--sensors" || arg == "--model") && i + 1 < argc) {
      (arg == "--sensors" ? sensors_file : model_file) = argv[++i];
    } else if (arg == "-h" || arg == "--help") {
      std::cout << "usage: write_urdf [--sensors FILE] [--model FILE]\n";
      return 0;
    } else {
      std::cerr << "write_urdf: unknown argument '" << arg << "'\n";
      return 2;
    }
  }
  try {
    using namespace wheelchair_hw;
    const WheelchairModel model = model_file.empty() ? WheelchairModel() : WheelchairModel::load(model_file);
    const auto sensors = sensors_file.empty() ? SensorConfig::defaults(model)
                                              : SensorConfig::load(sensors_file, model);
    std::cout << UrdfWriter::write(model, sensors);
  } catch (const wheelchair_hw::ConfigError& e) {
    std::cerr << "write_urdf: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "write_urdf: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
