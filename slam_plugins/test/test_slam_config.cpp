#include <gtest/gtest.h>

#include "slam_plugins/backend_registry.h"
#include "slam_plugins/slam_config.h"
#include "wheelchair_hw/config_error.h"

using slam_plugins::SlamConfig;
using wheelchair_hw::ConfigError;

namespace {
void expectError(const std::string& yaml, const std::string& key) {
  try {
    SlamConfig::parse(YAML::Load(yaml), "slam.yaml");
    FAIL() << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slam.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(SlamConfig, DefaultsAreTheDissertationsComparisonSettings) {
  const SlamConfig c = SlamConfig::parse(YAML::Load("{}"), "slam.yaml");
  EXPECT_EQ(c.plugin, "likelihood_field");
  EXPECT_DOUBLE_EQ(c.options.linear_update, 0.5);
  EXPECT_DOUBLE_EQ(c.options.angular_update, 0.25);
  EXPECT_EQ(c.options.particles, 30);
}

TEST(SlamConfig, ReadsCommonKeysAndThePluginSection) {
  const SlamConfig c = SlamConfig::parse(
      YAML::Load("plugin: likelihood_field\nmax_range: 25\nparticles: 12\nlikelihood_field: {foo: 1}\n"), "slam.yaml");
  EXPECT_DOUBLE_EQ(c.options.max_range, 25.0);
  EXPECT_EQ(c.options.particles, 12);
  EXPECT_TRUE(c.params["foo"]);
  EXPECT_EQ(c.backendReader().keyPath("foo"), "likelihood_field.foo");
}

TEST(SlamConfig, BadInputNamesFileAndKey) {
  expectError("plugin: gmapping\n", "plugin");
  expectError("colour: red\n", "colour");
  expectError("max_range: -1\n", "max_range");
  expectError("resolution: 0\n", "resolution");
  expectError("particles: 0\n", "particles");
  expectError("linear_update: .nan\n", "linear_update");
  expectError("likelihood_field: 3\n", "likelihood_field");
  for (const std::string& name : slam_plugins::BackendRegistry::names()) {
    EXPECT_NO_THROW(SlamConfig::parse(YAML::Load("plugin: " + name), "slam.yaml")) << name;
  }
}
