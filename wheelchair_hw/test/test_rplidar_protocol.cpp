#include <gtest/gtest.h>

#include "wheelchair_hw/rplidar_protocol.h"

using wheelchair_hw::LidarHealth;
using wheelchair_hw::LidarInfo;
using wheelchair_hw::RplidarDescriptor;
using wheelchair_hw::RplidarFormat;
using P = wheelchair_hw::RplidarProtocol;
using Bytes = std::vector<uint8_t>;

// Requests without payload are two bytes (protocol document, "Request packets").
TEST(RplidarProtocol, PlainRequests) {
  EXPECT_EQ(P::stop(), (Bytes{0xA5, 0x25}));
  EXPECT_EQ(P::reset(), (Bytes{0xA5, 0x40}));
  EXPECT_EQ(P::scan(), (Bytes{0xA5, 0x20}));
  EXPECT_EQ(P::getInfo(), (Bytes{0xA5, 0x50}));
  EXPECT_EQ(P::getHealth(), (Bytes{0xA5, 0x52}));
  EXPECT_EQ(P::getSampleRate(), (Bytes{0xA5, 0x59}));
}

// Checksums by hand: XOR of A5, command, size and payload.
TEST(RplidarProtocol, RequestsWithPayload) {
  // A5 ^ 82 ^ 05 = 22: the legacy express scan of the document.
  EXPECT_EQ(P::expressScan(0), (Bytes{0xA5, 0x82, 0x05, 0, 0, 0, 0, 0, 0x22}));
  // Mode 2: 22 ^ 02 = 20.
  EXPECT_EQ(P::expressScan(2), (Bytes{0xA5, 0x82, 0x05, 2, 0, 0, 0, 0, 0x20}));
  // PWM 660 = 0x0294: A5 ^ F0 ^ 02 ^ 94 ^ 02 = 0xC1.
  EXPECT_EQ(P::setMotorPwm(660), (Bytes{0xA5, 0xF0, 0x02, 0x94, 0x02, 0xC1}));
  EXPECT_EQ(P::setMotorPwm(0), (Bytes{0xA5, 0xF0, 0x02, 0x00, 0x00, 0x57}));
  // Motor speed 600 rpm = 0x0258: A5 ^ A8 ^ 02 ^ 58 ^ 02 = 0x55.
  EXPECT_EQ(P::motorSpeedCtrl(600), (Bytes{0xA5, 0xA8, 0x02, 0x58, 0x02, 0x55}));
  // GET_LIDAR_CONF scan mode count (0x70): A5 ^ 84 ^ 04 ^ 70 = 0x55.
  EXPECT_EQ(P::getLidarConf(0x70), (Bytes{0xA5, 0x84, 0x04, 0x70, 0, 0, 0, 0x55}));
  // Typical mode (0x7C): A5 ^ 84 ^ 04 ^ 7C = 0x59.
  EXPECT_EQ(P::getLidarConf(0x7C), (Bytes{0xA5, 0x84, 0x04, 0x7C, 0, 0, 0, 0x59}));
  // Answer type (0x75) of mode 3: A5 ^ 84 ^ 06 ^ 75 ^ 03 = 0x51.
  EXPECT_EQ(P::getLidarConf(0x75, 3), (Bytes{0xA5, 0x84, 0x06, 0x75, 0, 0, 0, 3, 0, 0x51}));
  // us per sample (0x71) of mode 1: A5 ^ 84 ^ 06 ^ 71 ^ 01 = 0x57.
  EXPECT_EQ(P::getLidarConf(0x71, 1), (Bytes{0xA5, 0x84, 0x06, 0x71, 0, 0, 0, 1, 0, 0x57}));
  // Max distance (0x74), name (0x7F) of mode 0.
  EXPECT_EQ(P::getLidarConf(0x74, 0).back(), 0xA5 ^ 0x84 ^ 0x06 ^ 0x74);
  EXPECT_EQ(P::getLidarConf(0x7F, 0).back(), 0xA5 ^ 0x84 ^ 0x06 ^ 0x7F);
}

// The descriptors the document shows for each command.
TEST(RplidarProtocol, Descriptors) {
  RplidarDescriptor d;
  const uint8_t scan[] = {0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81};
  ASSERT_TRUE(P::parseDescriptor(scan, sizeof scan, d));
  EXPECT_EQ(d.length, 5u);
  EXPECT_EQ(d.send_mode, 1);
  EXPECT_EQ(d.data_type, 0x81);
  RplidarFormat f;
  ASSERT_TRUE(P::scanFormat(d, f));
  EXPECT_EQ(f, RplidarFormat::kStandard);

  const uint8_t info[] = {0xA5, 0x5A, 0x14, 0x00, 0x00, 0x00, 0x04};
  ASSERT_TRUE(P::parseDescriptor(info, sizeof info, d));
  EXPECT_EQ(d.length, 20u);
  EXPECT_EQ(d.send_mode, 0);
  EXPECT_EQ(d.data_type, 0x04);
  EXPECT_FALSE(P::scanFormat(d, f));

  const uint8_t express[] = {0xA5, 0x5A, 0x54, 0x00, 0x00, 0x40, 0x82};
  ASSERT_TRUE(P::parseDescriptor(express, sizeof express, d));
  EXPECT_EQ(d.length, 84u);
  ASSERT_TRUE(P::scanFormat(d, f));
  EXPECT_EQ(f, RplidarFormat::kExpress);

  const uint8_t ultra[] = {0xA5, 0x5A, 0x84, 0x00, 0x00, 0x40, 0x84};
  ASSERT_TRUE(P::parseDescriptor(ultra, sizeof ultra, d));
  EXPECT_EQ(d.length, 132u);
  ASSERT_TRUE(P::scanFormat(d, f));
  EXPECT_EQ(f, RplidarFormat::kUltra);

  const uint8_t dense[] = {0xA5, 0x5A, 0x54, 0x00, 0x00, 0x40, 0x85};
  ASSERT_TRUE(P::parseDescriptor(dense, sizeof dense, d));
  ASSERT_TRUE(P::scanFormat(d, f));
  EXPECT_EQ(f, RplidarFormat::kDense);

  // 30-bit length and 2-bit mode share one word.
  const uint8_t big[] = {0xA5, 0x5A, 0xFF, 0xFF, 0xFF, 0xFF, 0x20};
  ASSERT_TRUE(P::parseDescriptor(big, sizeof big, d));
  EXPECT_EQ(d.length, 0x3FFFFFFFu);
  EXPECT_EQ(d.send_mode, 3);

  const uint8_t bad[] = {0xA5, 0x5B, 0x05, 0x00, 0x00, 0x40, 0x81};
  EXPECT_FALSE(P::parseDescriptor(bad, sizeof bad, d));
  EXPECT_FALSE(P::parseDescriptor(scan, 6, d));

  EXPECT_EQ(P::descriptor(5, 1, 0x81), Bytes(scan, scan + 7));
  EXPECT_EQ(P::descriptor(132, 1, 0x84), Bytes(ultra, ultra + 7));
}

TEST(RplidarProtocol, Answers) {
  LidarInfo info;
  Bytes p = {0x28, 0x1D, 0x01, 0x07};  // model A2M8, firmware 1.29, hardware 7
  for (int i = 0; i < 16; ++i) p.push_back(static_cast<uint8_t>(i * 17));
  ASSERT_TRUE(P::parseInfo(p, info));
  EXPECT_EQ(info.model, "A2M8");
  EXPECT_EQ(info.firmware, "1.29");
  EXPECT_EQ(info.hardware, "7");
  EXPECT_EQ(info.serial_number, "00112233445566778899AABBCCDDEEFF");
  EXPECT_FALSE(P::parseInfo(Bytes(19, 0), info));

  LidarHealth h;
  ASSERT_TRUE(P::parseHealth({0x02, 0x34, 0x12}, h));
  EXPECT_EQ(h.status, LidarHealth::Status::kError);
  EXPECT_EQ(h.error_code, 0x1234);
  ASSERT_TRUE(P::parseHealth({0x01, 0, 0}, h));
  EXPECT_EQ(h.status, LidarHealth::Status::kWarning);
  ASSERT_TRUE(P::parseHealth({0x00, 0, 0}, h));
  EXPECT_EQ(h.status, LidarHealth::Status::kGood);

  double standard_us = 0, express_us = 0;
  ASSERT_TRUE(P::parseSampleRate({0xFA, 0x00, 0x7D, 0x00}, standard_us, express_us));
  EXPECT_EQ(standard_us, 250.0);
  EXPECT_EQ(express_us, 125.0);

  Bytes value;
  // us per sample of a mode: 64000 q8 = 250 us.
  ASSERT_TRUE(P::parseConf({0x71, 0, 0, 0, 0x00, 0xFA, 0x00, 0x00}, 0x71, value));
  uint32_t x = 0;
  ASSERT_TRUE(P::confValue(value, 4, x));
  EXPECT_EQ(x, 64000u);
  EXPECT_FALSE(P::parseConf({0x72, 0, 0, 0, 1}, 0x71, value));

  RplidarFormat f;
  ASSERT_TRUE(P::formatForAnswerType(0x83, f));
  EXPECT_EQ(f, RplidarFormat::kUltra);
  ASSERT_TRUE(P::formatForAnswerType(0x85, f));
  EXPECT_EQ(f, RplidarFormat::kDense);
  EXPECT_FALSE(P::formatForAnswerType(0x99, f));
  EXPECT_EQ(P::modelName(0x18), "A1M8");
  EXPECT_EQ(P::modelName(0x31), "A3M1");
}
