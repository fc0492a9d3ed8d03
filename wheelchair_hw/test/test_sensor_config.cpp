#include <gtest/gtest.h>

#include <fstream>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/sensor_config.h"

using wheelchair_hw::ConfigError;
using wheelchair_hw::SensorConfig;
using wheelchair_hw::SensorMount;
using wheelchair_hw::WheelchairModel;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Expects parse() to fail with a message naming the file and the key.
void expectError(const std::string& yaml, const std::string& key_fragment) {
  const WheelchairModel model;
  try {
    SensorConfig::parse(yaml, "bad.yaml", model);
    FAIL() << "no error for:\n" << yaml;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(key_fragment), std::string::npos) << "expected '" << key_fragment << "' in: " << msg;
  }
}
}  // namespace

TEST(SensorConfig, DefaultIsFrontCentreForward180deg18m) {
  const WheelchairModel model;
  const SensorMount m = SensorConfig::defaultSensor(model);
  EXPECT_NEAR(m.x, 0.545, 1e-12);
  EXPECT_NEAR(m.y, 0.0, 1e-12);
  EXPECT_NEAR(m.yaw, 0.0, 1e-12);
  EXPECT_NEAR(m.fov, M_PI, 1e-12);
  EXPECT_NEAR(m.max_range, 18.0, 1e-12);
  EXPECT_NEAR(m.noise_std, 0.03, 1e-12);
}

TEST(SensorConfig, ParsesPerimeterAndCartesianMounts) {
  const WheelchairModel model;
  const auto mounts = SensorConfig::parse(
      "sensors:\n"
      "  - {name: side, s: 1.30, yaw_deg: 90, fov_deg: 180, max_range: 20}\n"
      "  - {name: rear, x: -0.377, y: 0.245, z: 0.3, yaw_deg: 0, fov_deg: 270, beams: 720,\n"
      "     rate_hz: 30, min_range: 0.2, max_range: 15, noise_std: 0.01}\n",
      "ok.yaml", model);
  ASSERT_EQ(mounts.size(), 2u);
  EXPECT_EQ(mounts[0].name, "side");
  EXPECT_NEAR(mounts[0].x, 0.545 - (1.30 - 0.72), 1e-9);
  EXPECT_NEAR(mounts[0].y, 0.36, 1e-9);
  EXPECT_NEAR(mounts[0].yaw, 90 * kDeg, 1e-12);
  EXPECT_NEAR(mounts[0].max_range, 20.0, 1e-12);
  EXPECT_NEAR(mounts[0].noise_std, 0.03, 1e-12);  // default
  EXPECT_NEAR(mounts[1].z, 0.3, 1e-12);
  EXPECT_EQ(mounts[1].beams, 720);
  EXPECT_NEAR(mounts[1].fov, 270 * kDeg, 1e-12);
  EXPECT_NEAR(mounts[1].angleIncrement(), 270 * kDeg / 719, 1e-12);
}

TEST(SensorConfig, YawIsWrappedIntoPlusMinusPi) {
  const WheelchairModel model;
  const auto m = SensorConfig::parse("sensors: [{s: 3.0, yaw_deg: 270}]", "ok.yaml", model);
  EXPECT_NEAR(m[0].yaw, -90 * kDeg, 1e-12);
}

TEST(SensorConfig, RoundTripsThroughYaml) {
  const WheelchairModel model;
  const auto a = SensorConfig::parse("sensors: [{name: a, s: 2.0, yaw_deg: 170, fov_deg: 120}]", "x", model);
  const auto b = SensorConfig::parse(SensorConfig::toYaml(a), "y", model);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(a[0].x, b[0].x, 1e-9);
  EXPECT_NEAR(a[0].yaw, b[0].yaw, 1e-9);
  EXPECT_NEAR(a[0].fov, b[0].fov, 1e-9);
}

TEST(SensorConfig, BadInputNamesFileAndKey) {
  expectError("sensors: [{s: 0.3, fov_deg: 0}]", "sensors[0].fov_deg");
  expectError("sensors: [{s: 0.3, fov_deg: 361}]", "sensors[0].fov_deg");
  expectError("sensors: [{s: 0.3, min_range: 5, max_range: 4}]", "sensors[0].min_range");
  expectError("sensors: [{s: 0.3, max_range: .nan}]", "sensors[0].max_range");
  expectError("sensors: [{s: 0.3, colour: red}]", "sensors[0].colour");
  expectError("sensors: [{s: 0.3}]\nextra: 1", "extra");
  expectError("sensors: [{s: 9.0}]", "sensors[0].s");
  expectError("sensors: [{s: 0.3, x: 0.1, y: 0}]", "sensors[0].s");
  expectError("sensors: [{x: 3.0, y: 0.0}]", "sensors[0].x");
  expectError("sensors: [{x: 0.1}]", "sensors[0].y");
  expectError("sensors: [{s: 0.3, beams: many}]", "sensors[0].beams");
  expectError("sensors: [{s: 0.3, beams: 1}]", "sensors[0].beams");
  expectError("sensors: [{name: a, s: 0.3}, {name: a, s: 1.0}]", "sensors[1].name");
  expectError("sensors: [{name: 'bad name', s: 0.3}]", "sensors[0].name");
  expectError("sensors: []", "sensors");
  expectError("sensors: [{s: 0.3, fov_deg: [1, 2]}", "line");
  expectError("", "empty");
  expectError("name: x", "sensors");
}

TEST(SensorConfig, MissingFileIsAConfigError) {
  const WheelchairModel model;
  try {
    SensorConfig::load("/nonexistent/sensors.yaml", model);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/sensors.yaml"), std::string::npos);
  }
}

TEST(WheelchairModel, LoadsAndRejectsBadModel) {
  const std::string path = ::testing::TempDir() + "/model.yaml";
  {
    std::ofstream out(path);
    out << "wheel_separation: 0.6\nfootprint: [[-0.4, -0.3], [0.6, -0.3], [0.6, 0.3], [-0.4, 0.3]]\n";
  }
  const WheelchairModel m = WheelchairModel::load(path);
  EXPECT_NEAR(m.wheel_separation, 0.6, 1e-12);
  EXPECT_NEAR(m.wheel_diameter, 0.368, 1e-12);
  EXPECT_TRUE(m.footprint.contains(0.5, 0.2));
  {
    std::ofstream out(path);
    out << "wheel_diameter: -1\n";
  }
  EXPECT_THROW(WheelchairModel::load(path), ConfigError);
  {
    std::ofstream out(path);
    out << "perimeter: [[0, 0], [0, 1], [1, 1], [1, 0]]\n";  // clockwise
  }
  EXPECT_THROW(WheelchairModel::load(path), ConfigError);
}
