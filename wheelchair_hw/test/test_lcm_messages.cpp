#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "wheelchair_hw/lcm_messages.h"

using namespace wheelchair_hw;

namespace {

LcmSerialChunk serialChunk() {
  LcmSerialChunk m;
  m.stamp_ns = 1700000000123456789LL;
  m.direction = LcmDirection::kTx;
  m.bytes = {0xA5, 0x20, 0x00, 0xFF, 0x5A};
  return m;
}

LcmCanFrame canFrame() {
  LcmCanFrame m;
  m.stamp_ns = -42;
  m.direction = LcmDirection::kRx;
  m.frame.id = 0x181;
  m.frame.dlc = 6;
  for (int i = 0; i < 6; ++i) m.frame.data[i] = static_cast<uint8_t>(0x10 * i + 1);
  return m;
}

template <typename F>
size_t errorOffset(F decode) {
  try {
    decode();
  } catch (const LcmMessageError& e) {
    return e.offset();
  }
  ADD_FAILURE() << "no LcmMessageError";
  return static_cast<size_t>(-1);
}

}  // namespace

TEST(LcmMessages, SerialChunkRoundTrip) {
  const LcmSerialChunk m = serialChunk();
  const std::vector<uint8_t> b = encodeLcmMessage(m);
  ASSERT_EQ(b.size(), 15u + m.bytes.size());
  EXPECT_EQ(b[0], 'S');
  EXPECT_EQ(b[1], kLcmMessageVersion);
  const LcmSerialChunk d = decodeLcmSerialChunk(b.data(), b.size());
  EXPECT_EQ(d.stamp_ns, m.stamp_ns);
  EXPECT_EQ(d.direction, m.direction);
  EXPECT_EQ(d.bytes, m.bytes);

  LcmSerialChunk empty;
  const std::vector<uint8_t> e = encodeLcmMessage(empty);
  EXPECT_TRUE(decodeLcmSerialChunk(e.data(), e.size()).bytes.empty());
}

TEST(LcmMessages, CanFrameRoundTrip) {
  for (bool ext : {false, true}) {
    for (bool tx : {false, true}) {
      LcmCanFrame m = canFrame();
      m.frame.extended = ext;
      if (ext) m.frame.id = 0x1ABCDEF0;
      m.direction = tx ? LcmDirection::kTx : LcmDirection::kRx;
      const std::vector<uint8_t> b = encodeLcmMessage(m);
      EXPECT_EQ(b.size(), 16u + m.frame.dlc);
      const LcmCanFrame d = decodeLcmCanFrame(b.data(), b.size());
      EXPECT_EQ(d.stamp_ns, m.stamp_ns);
      EXPECT_EQ(d.direction, m.direction);
      EXPECT_EQ(d.frame, m.frame);
    }
  }
  LcmCanFrame rtr;
  rtr.frame.id = 0x7FF;
  rtr.frame.rtr = true;
  const std::vector<uint8_t> b = encodeLcmMessage(rtr);
  EXPECT_TRUE(decodeLcmCanFrame(b.data(), b.size()).frame.rtr);
}

TEST(LcmMessages, MotorCommandRoundTripIsBitExact) {
  LcmMotorCommand m;
  m.stamp_ns = 5;
  m.left = 0.1 + 0.2;
  m.right = -std::numeric_limits<double>::denorm_min();
  const std::vector<uint8_t> b = encodeLcmMessage(m);
  EXPECT_EQ(b.size(), 26u);
  const LcmMotorCommand d = decodeLcmMotorCommand(b.data(), b.size());
  EXPECT_EQ(d.stamp_ns, 5);
  EXPECT_EQ(d.left, m.left);
  EXPECT_EQ(d.right, m.right);
}

TEST(LcmMessages, EveryTruncationIsReportedAtItsEnd) {
  const std::vector<uint8_t> s = encodeLcmMessage(serialChunk());
  const std::vector<uint8_t> c = encodeLcmMessage(canFrame());
  const std::vector<uint8_t> m = encodeLcmMessage(LcmMotorCommand{});
  for (size_t n = 0; n < s.size(); ++n) EXPECT_EQ(errorOffset([&] { decodeLcmSerialChunk(s.data(), n); }), n);
  for (size_t n = 0; n < c.size(); ++n) EXPECT_EQ(errorOffset([&] { decodeLcmCanFrame(c.data(), n); }), n);
  for (size_t n = 0; n < m.size(); ++n) EXPECT_EQ(errorOffset([&] { decodeLcmMotorCommand(m.data(), n); }), n);
}

TEST(LcmMessages, ErrorsNameTheProblemAndTheOffset) {
  std::vector<uint8_t> b = encodeLcmMessage(serialChunk());
  b[1] = 2;
  try {
    decodeLcmSerialChunk(b.data(), b.size());
    FAIL();
  } catch (const LcmMessageError& e) {
    EXPECT_EQ(e.offset(), 1u);
    EXPECT_NE(std::string(e.what()).find("unknown version 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("byte 1"), std::string::npos) << e.what();
  }
  // Wrong kind at byte 0.
  const std::vector<uint8_t> c = encodeLcmMessage(canFrame());
  EXPECT_EQ(errorOffset([&] { decodeLcmSerialChunk(c.data(), c.size()); }), 0u);
  // Trailing bytes after the whole message.
  std::vector<uint8_t> t = encodeLcmMessage(LcmMotorCommand{});
  t.push_back(0);
  EXPECT_EQ(errorOffset([&] { decodeLcmMotorCommand(t.data(), t.size()); }), 26u);
  // A bad direction at byte 10, a dlc over 8 at byte 15.
  std::vector<uint8_t> d = encodeLcmMessage(serialChunk());
  d[10] = 7;
  EXPECT_EQ(errorOffset([&] { decodeLcmSerialChunk(d.data(), d.size()); }), 10u);
  std::vector<uint8_t> l = encodeLcmMessage(canFrame());
  l[15] = 9;
  EXPECT_EQ(errorOffset([&] { decodeLcmCanFrame(l.data(), l.size()); }), 15u);
  // A length that claims more than the message holds.
  std::vector<uint8_t> n = encodeLcmMessage(serialChunk());
  n[11] = 0xFF;
  EXPECT_EQ(errorOffset([&] { decodeLcmSerialChunk(n.data(), n.size()); }), n.size());
}

TEST(LcmMessages, StampsConvertToTheNanosecond) {
  EXPECT_EQ(lcmStampNs(1.5), 1500000000LL);
  EXPECT_EQ(lcmStampNs(-0.25), -250000000LL);
  const int64_t ns = 1700000000123456789LL;
  EXPECT_NEAR(lcmStampSeconds(ns), 1700000000.123456789, 1e-6);
  EXPECT_EQ(lcmStampSeconds(lcmStampNs(12.000001)), 12.000001);
}
