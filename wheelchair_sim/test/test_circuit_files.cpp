#include <gtest/gtest.h>

#include <fstream>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/circuit.h"

using wheelchair_hw::ConfigError;
using wheelchair_hw::Pose2D;
using wheelchair_hw::WheelchairModel;
using wheelchair_sim::Circuit;

namespace {
std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void expectError(const std::string& text, const std::string& key, const std::string& file = "bad_circuit.yaml") {
  const std::string path = writeTemp("bad_circuit.yaml", text);
  try {
    Circuit::load(path, WheelchairModel());
    FAIL() << "no error for " << text;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(CircuitFiles, LoadsEachType) {
  const WheelchairModel model;
  auto bf = Circuit::load(writeTemp("bf.yaml", "type: back_and_forth\nfrom: [-3, 1]\nto: [3, 1]\nlaps: 2\n"), model);
  Pose2D start;
  ASSERT_TRUE(bf->start(start));
  EXPECT_DOUBLE_EQ(start.x, -3.0);
  EXPECT_DOUBLE_EQ(start.y, 1.0);
  EXPECT_EQ(bf->name(), "back_and_forth");

  auto wp = Circuit::load(writeTemp("wp.yaml", "type: waypoints\nname: loop\nwaypoints: [[0, 0], [0, 2], [1, 2]]\n"
                                                "loops: 3\nspeed: 0.3\n"), model);
  ASSERT_TRUE(wp->start(start));
  EXPECT_NEAR(start.theta, M_PI / 2, 1e-12);
  EXPECT_EQ(wp->name(), "loop");
  EXPECT_GT(wp->timeLimit(), 3 * (2 + 1 + std::sqrt(5.0)) / 0.3);

  writeTemp("cmds.txt", "# t v w\n0 0.2 0\n1.5 0 0.1\n\n3 0 0\n");
  auto replay = Circuit::load(writeTemp("rp.yaml", "type: cmd_vel_replay\nfile: cmds.txt\nstart: [1, 2, 0.5]\n"), model);
  ASSERT_TRUE(replay->start(start));
  EXPECT_DOUBLE_EQ(start.theta, 0.5);
  EXPECT_EQ(replay->command(1.6, start).angular, 0.1);
  auto inline_replay = Circuit::load(writeTemp("ri.yaml", "type: cmd_vel_replay\ncommands: [[0, 0.1, 0], [2, 0, 0]]\n"), model);
  EXPECT_FALSE(inline_replay->start(start));
  EXPECT_EQ(inline_replay->command(0.5, start).linear, 0.1);
}

TEST(CircuitFiles, BadInputNamesFileAndKey) {
  expectError("type: spiral\n", "type");
  expectError("laps: 2\n", "type");
  expectError("type: back_and_forth\nlaps: 0\n", "laps");
  expectError("type: back_and_forth\nfrom: [0, 0]\nto: [0, 0]\n", "to");
  expectError("type: back_and_forth\nspeed: 0.9\n", "speed");
  expectError("type: back_and_forth\ncolour: red\n", "colour");
  expectError("type: waypoints\nwaypoints: [[0, 0]]\n", "waypoints");
  expectError("type: waypoints\nwaypoints: [[0, 0], [0, 0]]\n", "waypoints");
  expectError("type: waypoints\nwaypoints: [[0, 0], [1, .nan]]\n", "waypoints[1]");
  expectError("type: cmd_vel_replay\ncommands: [[0, 0.1, 0], [-1, 0, 0]]\n", "commands[1]");
  expectError("type: cmd_vel_replay\ncommands: [[0, 0.1]]\n", "commands[0]");
  expectError("type: cmd_vel_replay\n", "commands");
  writeTemp("bad_cmds.txt", "0 0.1 0\n1 zero 0\n");
  expectError("type: cmd_vel_replay\nfile: bad_cmds.txt\n", "line 2", "bad_cmds.txt");
  const std::string missing = ::testing::TempDir() + "/no_such_circuit.yaml";
  EXPECT_THROW(Circuit::load(missing, WheelchairModel()), ConfigError);
}
