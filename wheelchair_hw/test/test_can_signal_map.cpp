#include <gtest/gtest.h>

#include <cmath>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/signal_map.h"

using wheelchair_hw::CanFrame;
using wheelchair_hw::CanSignal;
using wheelchair_hw::ConfigError;
using wheelchair_hw::SignalMap;

namespace {

SignalMap parse(const std::string& signals) { return SignalMap::parse("signals:\n" + signals, "map.yaml"); }

void expectError(const std::string& yaml, const std::string& key_fragment, const std::string& what = "") {
  try {
    SignalMap::parse(yaml, "bad.yaml");
    FAIL() << "no error for:\n" << yaml;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(key_fragment), std::string::npos) << "expected '" << key_fragment << "' in: " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
  }
}

CanFrame bytes(uint32_t id, std::vector<uint8_t> b) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) f.data[i] = b[i];
  return f;
}

}  // namespace

TEST(SignalMap, DefaultFileLoads) {
  const SignalMap map = SignalMap::load(CAN_SIGNALS_YAML);
  const CanSignal* l = map.find("left_encoder_ticks");
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->id, 0x181u);
  EXPECT_EQ(l->bits, 32);
  EXPECT_TRUE(l->is_signed);
  ASSERT_NE(map.find("right_encoder_ticks"), nullptr);
  EXPECT_EQ(map.find("right_encoder_ticks")->id, 0x182u);
  const CanSignal* c = map.find("left_wheel_velocity_command");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->id, 0x201u);
  EXPECT_EQ(c->bits, 16);
  EXPECT_DOUBLE_EQ(c->scale, 0.001);
  EXPECT_EQ(map.frameLength(0x201, false), 4);
}

TEST(SignalMap, LittleAndBigEndianSignedUnsigned) {
  const SignalMap map = parse(
      "  - {name: le16, id: 0x100, byte: 0, bytes: 2}\n"
      "  - {name: be16, id: 0x100, byte: 2, bytes: 2, byte_order: big}\n"
      "  - {name: les8, id: 0x100, byte: 4, bytes: 1, signed: true}\n"
      "  - {name: bes24, id: 0x100, byte: 5, bytes: 3, byte_order: big, signed: true}\n");
  std::map<std::string, double> v;
  EXPECT_EQ(map.decode(bytes(0x100, {0x34, 0x12, 0x12, 0x34, 0xFE, 0xFF, 0xFF, 0xFD}), v), 4u);
  EXPECT_EQ(v["le16"], 0x1234);
  EXPECT_EQ(v["be16"], 0x1234);
  EXPECT_EQ(v["les8"], -2);
  EXPECT_EQ(v["bes24"], -3);
  // Another id is not decoded.
  v.clear();
  EXPECT_EQ(map.decode(bytes(0x101, {1, 2, 3, 4, 5, 6, 7, 8}), v), 0u);
  // A frame too short for some signals decodes the rest.
  EXPECT_EQ(map.decode(bytes(0x100, {1, 0, 0, 2}), v), 2u);
  EXPECT_EQ(v["be16"], 2);
}

TEST(SignalMap, ScaledEncodeDecodeRoundTrip) {
  const SignalMap map = parse(
      "  - {name: l, id: 0x201, byte: 0, bytes: 2, signed: true, scale: 0.001, unit: rad/s}\n"
      "  - {name: r, id: 0x201, byte: 2, bytes: 2, signed: true, scale: 0.001, byte_order: big}\n"
      "  - {name: t, id: 0x202, byte: 0, bytes: 1, scale: 0.5, offset: -40}\n");
  const auto frames = map.encode({{"l", 1.0}, {"r", -2.5}, {"t", 20.0}});
  ASSERT_EQ(frames.size(), 2u);
  const CanFrame& f = frames[0].id == 0x201 ? frames[0] : frames[1];
  EXPECT_EQ(f.dlc, 4);
  EXPECT_EQ(f.data[0], 0xE8);  // 1000 = 0x03E8 little-endian
  EXPECT_EQ(f.data[1], 0x03);
  EXPECT_EQ(f.data[2], 0xF6);  // -2500 = 0xF63C big-endian
  EXPECT_EQ(f.data[3], 0x3C);
  const CanFrame& g = frames[0].id == 0x202 ? frames[0] : frames[1];
  EXPECT_EQ(g.data[0], 120);  // (20 + 40) / 0.5
  std::map<std::string, double> v;
  map.decode(f, v);
  map.decode(g, v);
  EXPECT_DOUBLE_EQ(v["l"], 1.0);
  EXPECT_DOUBLE_EQ(v["r"], -2.5);
  EXPECT_DOUBLE_EQ(v["t"], 20.0);
  EXPECT_THROW(map.encode({{"nope", 1.0}}), std::invalid_argument);
}

TEST(SignalMap, EncodeSaturates) {
  const SignalMap map = parse("  - {name: s, id: 0x10, byte: 0, bytes: 1, signed: true}\n"
                              "  - {name: u, id: 0x10, byte: 1, bytes: 1}\n");
  CanFrame f;
  f.dlc = 2;
  EXPECT_FALSE(map.find("s")->encode(1000, f));
  EXPECT_EQ(f.data[0], 0x7F);
  EXPECT_FALSE(map.find("s")->encode(-1000, f));
  EXPECT_EQ(f.data[0], 0x80);
  EXPECT_FALSE(map.find("u")->encode(-5, f));
  EXPECT_EQ(f.data[1], 0);
  EXPECT_FALSE(map.find("u")->encode(std::nan(""), f));
  EXPECT_TRUE(map.find("u")->encode(255, f));
  EXPECT_EQ(f.data[1], 255);
  EXPECT_EQ(f.data[0], 0x80);  // the other signal untouched
}

TEST(SignalMap, BitFieldsInBothOrders) {
  const SignalMap map = parse(
      "  - {name: lo, id: 0x10, byte: 0, bit: 0, bits: 4}\n"
      "  - {name: hi, id: 0x10, byte: 0, bit: 4, bits: 4, signed: true}\n"
      "  - {name: be12, id: 0x10, byte: 1, bit: 4, bits: 12, byte_order: big}\n"
      "  - {name: flag, id: 0x10, byte: 2, bit: 0, bits: 1, byte_order: big}\n");
  // byte 0 = 0xA5: lo 5, hi -6; bytes 1-2 big-endian 0xABC1: be12 = 0xABC; flag = bit 0 of byte 2.
  std::map<std::string, double> v;
  EXPECT_EQ(map.decode(bytes(0x10, {0xA5, 0xAB, 0xC1}), v), 4u);
  EXPECT_EQ(v["lo"], 5);
  EXPECT_EQ(v["hi"], -6);
  EXPECT_EQ(v["be12"], 0xABC);
  EXPECT_EQ(v["flag"], 1);
  const auto frames = map.encode(v);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], bytes(0x10, {0xA5, 0xAB, 0xC1}));
}

TEST(SignalMap, SixtyFourBitSignals) {
  const SignalMap map = parse("  - {name: u, id: 0x10, byte: 0, bytes: 8}\n"
                              "  - {name: s, id: 0x11, byte: 0, bytes: 8, signed: true, byte_order: big}\n");
  std::map<std::string, double> v;
  map.decode(bytes(0x10, {0, 0, 0, 0, 0, 0, 0, 0x80}), v);
  EXPECT_EQ(v["u"], 9223372036854775808.0);
  map.decode(bytes(0x11, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}), v);
  EXPECT_EQ(v["s"], -1.0);
  CanFrame f;
  f.dlc = 8;
  EXPECT_FALSE(map.find("u")->encode(1e30, f));
  EXPECT_EQ(f.data[7], 0xFF);
}

TEST(SignalMap, ExtendedIds) {
  const SignalMap map = parse("  - {name: x, id: 0x18FF0102, extended: true, byte: 0, bytes: 1}\n");
  CanFrame f = bytes(0x18FF0102, {7});
  f.extended = true;
  std::map<std::string, double> v;
  EXPECT_EQ(map.decode(f, v), 1u);
  f.extended = false;
  EXPECT_EQ(map.decode(f, v), 0u);
}

TEST(SignalMap, ErrorsNameFileAndKey) {
  expectError("signals: []\n", "signals", "at least one");
  expectError("version: 2\nsignals: [{name: a, id: 1, byte: 0, bytes: 1}]\n", "version", "unsupported");
  expectError("sinals: []\n", "sinals", "unknown key");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 1, colour: red}\n", "signals[0].colour", "unknown key");
  expectError("signals:\n  - {id: 1, byte: 0, bytes: 1}\n", "signals[0].name", "missing");
  expectError("signals:\n  - {name: a, byte: 0, bytes: 1}\n", "signals[0].id", "missing");
  expectError("signals:\n  - {name: a, id: 0x800, byte: 0, bytes: 1}\n", "signals[0].id", "11-bit");
  expectError("signals:\n  - {name: a, id: 0x20000000, extended: true, byte: 0, bytes: 1}\n", "signals[0].id", "29-bit");
  expectError("signals:\n  - {name: a, id: -1, byte: 0, bytes: 1}\n", "signals[0].id", "out of range");
  expectError("signals:\n  - {name: a, id: 1, byte: 8, bytes: 1}\n", "signals[0].byte", "0..7");
  expectError("signals:\n  - {name: a, id: 1, byte: 6, bytes: 4}\n", "signals[0].bytes", "beyond the 8-byte payload");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 9}\n", "signals[0].bytes", "1..8");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bits: 0}\n", "signals[0].bits", "1..64");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bit: 4, bits: 64}\n", "signals[0].bits", "beyond");
  expectError("signals:\n  - {name: a, id: 1, byte: 0}\n", "signals[0].bytes", "exactly one");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 1, bits: 8}\n", "signals[0].bits", "exactly one");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 1, byte_order: middle}\n", "signals[0].byte_order", "little or big");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 1, scale: 0}\n", "signals[0].scale", "not be 0");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 1, scale: abc}\n", "signals[0].scale", "number");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 1, signed: maybe}\n", "signals[0].signed", "true or false");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 2}\n  - {name: a, id: 2, byte: 0, bytes: 2}\n",
              "signals[1].name", "duplicate");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bytes: 2}\n  - {name: b, id: 1, byte: 1, bytes: 2}\n",
              "signals[1].bytes", "overlaps signals[0] 'a'");
  expectError("signals:\n  - {name: a, id: 1, byte: 0, bits: 4}\n  - {name: b, id: 1, byte: 0, bit: 3, bits: 2}\n",
              "signals[1].bits", "overlaps");
  expectError("signals: [\n", "", "YAML syntax error");
  expectError("- 1\n- 2\n", "(top level)", "map");
  expectError("signals:\n  - {? [a, b] : 1}\n", "", "");
}

TEST(SignalMap, SameBytesOnDifferentIdsDoNotOverlap) {
  const SignalMap map = parse("  - {name: a, id: 1, byte: 0, bytes: 8}\n"
                              "  - {name: b, id: 2, byte: 0, bytes: 8}\n"
                              "  - {name: c, id: 1, byte: 0, bytes: 8, extended: true}\n");
  EXPECT_EQ(map.signals().size(), 3u);
}
