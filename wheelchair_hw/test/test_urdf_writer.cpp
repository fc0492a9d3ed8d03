#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_hw/urdf_writer.h"

using namespace wheelchair_hw;

TEST(UrdfWriter, ParsesBackWithUrdfdom) {
  const WheelchairModel model;
  const auto sensors = SensorConfig::parse(
      "sensors:\n"
      "  - {name: front_right, x: 0.578, y: -0.235, z: 0.24, yaw_deg: 193.5, fov_deg: 270}\n"
      "  - {name: back_left, x: -0.377, y: 0.245, z: 0.24, yaw_deg: 0, fov_deg: 270}\n",
      "intellwheels.yaml", model);
  const std::string text = UrdfWriter::write(model, sensors);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  ASSERT_TRUE(urdf) << text;
  EXPECT_EQ(urdf->getName(), "wheelchair");
  ASSERT_TRUE(urdf->getRoot());
  EXPECT_EQ(urdf->getRoot()->name, "base_link");

  for (const SensorMount& m : sensors) {
    auto joint = urdf->getJoint(m.frameId() + "_joint");
    ASSERT_TRUE(joint) << m.name;
    EXPECT_EQ(joint->type, urdf::Joint::FIXED);
    EXPECT_EQ(joint->parent_link_name, "base_link");
    const auto& t = joint->parent_to_joint_origin_transform;
    EXPECT_NEAR(t.position.x, m.x, 1e-6);
    EXPECT_NEAR(t.position.y, m.y, 1e-6);
    EXPECT_NEAR(t.position.z, m.z, 1e-6);
    double roll, pitch, yaw;
    t.rotation.getRPY(roll, pitch, yaw);
    EXPECT_NEAR(std::remainder(yaw - m.yaw, 2 * M_PI), 0.0, 1e-6);
  }
  auto left = urdf->getJoint("left_wheel_joint");
  ASSERT_TRUE(left);
  EXPECT_EQ(left->type, urdf::Joint::CONTINUOUS);
  EXPECT_NEAR(left->parent_to_joint_origin_transform.position.y, 0.286, 1e-9);
  EXPECT_NEAR(left->parent_to_joint_origin_transform.position.z, 0.184, 1e-9);
}
