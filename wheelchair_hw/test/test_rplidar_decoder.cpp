#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "wheelchair_hw/rplidar_decoder.h"
#include "wheelchair_hw/rplidar_scan_builder.h"
#include "wheelchair_hw/rplidar_stream_encoder.h"

using namespace wheelchair_hw;
using Bytes = std::vector<uint8_t>;
using Enc = RplidarStreamEncoder;

namespace {

const Bytes kScanDescriptor = {0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81};

std::vector<RplidarRevolution> decodeAll(RplidarDecoder& d, const Bytes& b, size_t chunk = 0) {
  std::vector<RplidarRevolution> out;
  if (chunk == 0) chunk = b.size();
  for (size_t at = 0; at < b.size(); at += chunk)
    d.feed(b.data() + at, std::min(chunk, b.size() - at), 1.0, out);
  return out;
}

double angleDiff(double a, double b) { return std::remainder(a - b, 360.0); }

// The ultra capsules' angle compensation, written out for the test (deg).
double ultraOffset(double d_mm) {
  const int q2 = static_cast<int>(d_mm * 4);
  if (q2 < 200) return 7.5;
  const int k2 = 98361 / q2;
  return (8.0 * M_PI / 180.0 - (k2 * 64 + (k2 * k2 * k2) / 98304) / 65536.0) * 180.0 / M_PI;
}

// Standard nodes by hand: A (S, 0°, 500 mm), B (90°, 1000 mm), C (180°,
// 1500 mm), D (270.5°, no return), F (300°), G (330°), H (355°), all 1000 mm
// but D; then A' (S, 0.25°) closes the turn. Resynchronising needs three
// valid nodes less than 45° apart (D F G, or H A' E).
const Bytes kA = {0xBD, 0x01, 0x00, 0xD0, 0x07};
const Bytes kB = {0xBE, 0x01, 0x2D, 0xA0, 0x0F};
const Bytes kC = {0xBE, 0x01, 0x5A, 0x70, 0x17};
const Bytes kD = {0xBE, 0x41, 0x87, 0x00, 0x00};
const Bytes kA2 = {0xBD, 0x21, 0x00, 0xD0, 0x07};
const Bytes kE = {0xBE, 0x41, 0x00, 0xD0, 0x07};  // 0.75°
const Bytes kF = {0xBE, 0x01, 0x96, 0xA0, 0x0F};
const Bytes kG = {0xBE, 0x01, 0xA5, 0xA0, 0x0F};
const Bytes kH = {0xBE, 0x81, 0xB1, 0xA0, 0x0F};

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace

TEST(RplidarDecoder, StandardNodesByHand) {
  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs = decodeAll(d, cat({kScanDescriptor, kA, kB, kC, kD, kF, kG, kH, kA2}));
  ASSERT_EQ(revs.size(), 1u);
  const auto& s = revs[0].samples;
  ASSERT_EQ(s.size(), 7u);
  EXPECT_FLOAT_EQ(s[0].angle_deg, 0.0f);
  EXPECT_FLOAT_EQ(s[0].distance_mm, 500.0f);
  EXPECT_EQ(s[0].quality, 47);
  EXPECT_FLOAT_EQ(s[1].angle_deg, 90.0f);
  EXPECT_FLOAT_EQ(s[1].distance_mm, 1000.0f);
  EXPECT_FLOAT_EQ(s[2].angle_deg, 180.0f);
  EXPECT_FLOAT_EQ(s[2].distance_mm, 1500.0f);
  EXPECT_FLOAT_EQ(s[3].angle_deg, 270.5f);
  EXPECT_FLOAT_EQ(s[3].distance_mm, 0.0f);
  EXPECT_FLOAT_EQ(s[4].angle_deg, 300.0f);
  EXPECT_FLOAT_EQ(s[5].angle_deg, 330.0f);
  EXPECT_FLOAT_EQ(s[6].angle_deg, 355.0f);
  EXPECT_FLOAT_EQ(s[6].distance_mm, 1000.0f);
  EXPECT_EQ(d.stats().descriptors, 1u);
  EXPECT_EQ(d.stats().dropped_packets, 0u);
  EXPECT_EQ(d.format(), RplidarFormat::kStandard);
}

TEST(RplidarDecoder, StandardCheckBitErrorDropsTheNode) {
  Bytes bad_c = kC;
  bad_c[1] = 0x00;  // check bit cleared
  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs =
      decodeAll(d, cat({kScanDescriptor, kA, kB, bad_c, kD, kF, kG, kH, kA2, kE, kB}));
  ASSERT_EQ(revs.size(), 1u);
  const auto& s = revs[0].samples;
  ASSERT_EQ(s.size(), 6u);
  EXPECT_FLOAT_EQ(s[1].angle_deg, 90.0f);
  EXPECT_FLOAT_EQ(s[2].angle_deg, 270.5f);
  EXPECT_FLOAT_EQ(s[5].angle_deg, 355.0f);
  EXPECT_EQ(d.stats().dropped_packets, 1u);
  EXPECT_GE(d.stats().dropped_bytes, 5u);
}

TEST(RplidarDecoder, StandardSyncBitErrorAndGarbageResync) {
  Bytes bad_g = kG;
  bad_g[0] = 0xBF;  // S and not-S both set
  const Bytes garbage = {0x13, 0x37, 0xFF, 0x00, 0xA5, 0x5A, 0x42, 0x99, 0x01, 0x02, 0x03};
  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs = decodeAll(
      d, cat({kScanDescriptor, kA, kB, kC, kD, kF, garbage, bad_g, kH, kA2, kE, kB}), 3);
  ASSERT_EQ(revs.size(), 1u);
  const auto& s = revs[0].samples;
  ASSERT_EQ(s.size(), 6u);
  EXPECT_FLOAT_EQ(s[0].angle_deg, 0.0f);
  EXPECT_FLOAT_EQ(s[4].angle_deg, 300.0f);
  EXPECT_FLOAT_EQ(s[5].angle_deg, 355.0f);
  EXPECT_EQ(d.stats().dropped_packets, 1u);
  EXPECT_EQ(d.stats().dropped_bytes, garbage.size() + 5u);
}

TEST(RplidarDecoder, DescriptorAfterOtherAnswersAndJunk) {
  // A late health answer and line noise before the scan descriptor.
  const Bytes junk = {0xA5, 0x5A, 0x03, 0x00, 0x00, 0x00, 0x06, 0x00, 0x00, 0x00, 0x5A, 0xA5};
  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kUltra, true});
  const auto revs = decodeAll(d, cat({junk, kScanDescriptor, kA, kB, kC, kD, kA2}), 1);
  ASSERT_EQ(revs.size(), 1u);
  EXPECT_EQ(revs[0].samples.size(), 4u);  // wide steps, but no resync was needed
  EXPECT_EQ(d.stats().skipped_bytes, junk.size());
  EXPECT_EQ(d.format(), RplidarFormat::kStandard);
}

// A legacy express capsule computed by hand: start 10°, cabin 0 holds
// 1000 mm with dθ = +1° and 2000 mm with dθ = -0.5°; the next capsule
// starts at 12°, so the samples step by 2°/32.
TEST(RplidarDecoder, ExpressCapsuleByHand) {
  Bytes hand = {0xA9, 0x5B, 0x80, 0x02, 0xA0, 0x0F, 0x43, 0x1F, 0xC8};
  hand.resize(84, 0x00);
  Bytes next = {0xA3, 0x50, 0x00, 0x03};
  next.resize(84, 0x00);
  Bytes stream = RplidarProtocol::descriptor(84, 1, 0x82);
  const uint16_t zeros[32] = {};
  const double no_dtheta[32] = {};
  for (double a = 350.0; a < 360.0; a += 2.0) Enc::expressCapsule(stream, a, false, zeros, no_dtheta);
  for (double a = 0.0; a < 10.0; a += 2.0) Enc::expressCapsule(stream, a, false, zeros, no_dtheta);
  stream.insert(stream.end(), hand.begin(), hand.end());
  stream.insert(stream.end(), next.begin(), next.end());
  for (double a = 14.0; a < 366.0; a += 2.0) Enc::expressCapsule(stream, a, false, zeros, no_dtheta);

  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs = decodeAll(d, stream, 7);
  ASSERT_EQ(revs.size(), 1u);
  EXPECT_EQ(d.stats().dropped_packets, 0u);
  int found = 0;
  for (const RplidarSample& s : revs[0].samples) {
    if (s.distance_mm == 1000.0f) {
      EXPECT_NEAR(s.angle_deg, 9.0, 1e-4);
      ++found;
    } else if (s.distance_mm == 2000.0f) {
      EXPECT_NEAR(s.angle_deg, 10.5625, 1e-4);
      ++found;
    } else {
      EXPECT_EQ(s.distance_mm, 0.0f);
    }
  }
  EXPECT_EQ(found, 2);
  EXPECT_EQ(revs[0].samples.size(), 180u * 32u);
}

TEST(RplidarDecoder, ExpressCapsuleBadChecksumIsDropped) {
  Bytes stream = Enc::synthetic(RplidarFormat::kExpress, 3, 400, true);
  stream[7 + 84 * 5 + 40] ^= 0x10;  // inside the sixth capsule
  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs = decodeAll(d, stream);
  EXPECT_EQ(revs.size(), 3u);
  EXPECT_EQ(d.stats().checksum_errors, 1u);
  EXPECT_EQ(d.stats().dropped_packets, 1u);
  EXPECT_EQ(d.stats().dropped_bytes, 84u);
}

// Round trips through the encoder: every decoded angle and distance.
class CapsuleRoundTrip : public ::testing::TestWithParam<RplidarFormat> {};

TEST_P(CapsuleRoundTrip, AnglesAndDistances) {
  const RplidarFormat f = GetParam();
  const int n = 1600;
  auto range = [](double a) { return 800.0 + 12000.0 * (0.5 + 0.5 * std::sin(a * M_PI / 90.0)); };
  const Bytes stream = Enc::synthetic(f, 5, n, true, range);
  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs = decodeAll(d, stream, 1000);
  ASSERT_EQ(revs.size(), 5u);
  EXPECT_EQ(d.stats().dropped_packets, 0u);
  for (const RplidarRevolution& rev : revs) {
    EXPECT_NEAR(static_cast<double>(rev.samples.size()), n, 2.0);
    for (size_t i = 0; i < rev.samples.size(); ++i) {
      const RplidarSample& s = rev.samples[i];
      ASSERT_GT(s.distance_mm, 0.0f);
      const double raw = f == RplidarFormat::kUltra ? s.angle_deg + ultraOffset(s.distance_mm)
                                                    : s.angle_deg;
      // Sample i of a turn sits at 360 i / n (start angles are q6).
      EXPECT_NEAR(angleDiff(raw, 360.0 * i / n), 0.0, 0.02) << i;
      const double tol = f == RplidarFormat::kUltra ? 16.0 : 1.0;
      EXPECT_NEAR(s.distance_mm, range(360.0 * i / n), tol) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, CapsuleRoundTrip,
                         ::testing::Values(RplidarFormat::kExpress, RplidarFormat::kDense,
                                           RplidarFormat::kUltra));

TEST(RplidarDecoder, StandardRoundTrip) {
  const Bytes stream = Enc::synthetic(RplidarFormat::kStandard, 4, 360, true);
  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs = decodeAll(d, stream, 13);
  ASSERT_EQ(revs.size(), 4u);
  for (const auto& rev : revs) {
    ASSERT_EQ(rev.samples.size(), 360u);
    for (size_t i = 0; i < 360; ++i) EXPECT_NEAR(rev.samples[i].angle_deg, i, 1e-6);
  }
}

// Ultra cabin by hand: 1000 mm is major 756 (512 + 488 / 2, scale 1);
// 1010 mm predicts +5 (x2) from it; 1016 mm predicts -2 (x2) from the next
// major 766 (1020 mm). Start 20°, next capsule at 25°.
TEST(RplidarDecoder, UltraCabinByHand) {
  int level = -1;
  EXPECT_EQ(Enc::ultraMajor(1000, level), 756);
  EXPECT_EQ(level, 1);
  EXPECT_EQ(Enc::ultraMajor(300, level), 300);
  EXPECT_EQ(Enc::ultraMajor(20000, level), 3328 + (3616 >> 4));
  EXPECT_EQ(level, 4);

  auto capsule = [](uint16_t q6, const std::vector<uint32_t>& cabins) {
    Bytes c = {0, 0, static_cast<uint8_t>(q6), static_cast<uint8_t>(q6 >> 8)};
    for (int k = 0; k < 32; ++k) {
      // Empty cabins: major 0 and both predictions "no sample" (0x1FF).
      const uint32_t w = k < static_cast<int>(cabins.size()) ? cabins[k] : 0x7FDFF000u;
      for (int b = 0; b < 4; ++b) c.push_back(static_cast<uint8_t>(w >> (8 * b)));
    }
    const uint8_t cs = RplidarProtocol::checksum(c.data() + 2, c.size() - 2);
    c[0] = 0xA0 | (cs & 0xF);
    c[1] = 0x50 | (cs >> 4);
    return c;
  };
  // Fill a whole turn around the hand-made capsule so it ends in a revolution.
  Bytes stream = RplidarProtocol::descriptor(132, 1, 0x84);
  auto append = [&](const Bytes& b) { stream.insert(stream.end(), b.begin(), b.end()); };
  for (int a = 340; a < 360; a += 5) append(capsule(static_cast<uint16_t>(a * 64), {}));
  for (int a = 0; a < 20; a += 5) append(capsule(static_cast<uint16_t>(a * 64), {}));
  append(capsule(20 * 64, {0xFF8052F4u, 0x7FDFF2FEu}));
  for (int a = 25; a < 380; a += 5) append(capsule(static_cast<uint16_t>((a % 360) * 64), {}));

  RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
  const auto revs = decodeAll(d, stream, 50);
  ASSERT_EQ(revs.size(), 1u);
  std::vector<RplidarSample> hits;
  for (const RplidarSample& s : revs[0].samples)
    if (s.distance_mm > 0) hits.push_back(s);
  ASSERT_EQ(hits.size(), 4u);
  EXPECT_EQ(hits[0].distance_mm, 1000.0f);
  EXPECT_EQ(hits[1].distance_mm, 1010.0f);
  EXPECT_EQ(hits[2].distance_mm, 1016.0f);
  EXPECT_EQ(hits[3].distance_mm, 1020.0f);
  // 1000 mm: k2 = 98361 / 4000 = 24, offset 8° - 24*64/65536 rad = 6.6571°.
  EXPECT_NEAR(hits[0].angle_deg, 20.0 - 6.6571, 1e-3);
  EXPECT_NEAR(hits[1].angle_deg, 20.0 + 5.0 / 96 - ultraOffset(1010), 1e-3);
  EXPECT_EQ(revs[0].samples.size(), 72u * 96u);
}

TEST(RplidarDecoder, ChunkingDoesNotMatter) {
  for (RplidarFormat f : {RplidarFormat::kStandard, RplidarFormat::kExpress, RplidarFormat::kDense,
                          RplidarFormat::kUltra}) {
    const Bytes stream = Enc::synthetic(f, 3, 800, true);
    RplidarDecoder a(RplidarDecoder::Options{RplidarFormat::kStandard, true});
    RplidarDecoder b(RplidarDecoder::Options{RplidarFormat::kStandard, true});
    const auto ra = decodeAll(a, stream);
    const auto rb = decodeAll(b, stream, 1);
    ASSERT_EQ(ra.size(), 3u);
    ASSERT_EQ(ra.size(), rb.size());
    for (size_t i = 0; i < ra.size(); ++i) {
      ASSERT_EQ(ra[i].samples.size(), rb[i].samples.size());
      for (size_t j = 0; j < ra[i].samples.size(); ++j)
        EXPECT_EQ(ra[i].samples[j].angle_deg, rb[i].samples[j].angle_deg);
    }
  }
}

// 1% of the bytes replaced at random over 200 revolutions, each format.
TEST(RplidarDecoder, OnePercentCorruption) {
  struct Case {
    RplidarFormat format;
    int samples;
  };
  // Samples per turn as the devices send them at 10 Hz (ultra: A3, 16 kHz).
  for (const Case c : {Case{RplidarFormat::kStandard, 360}, Case{RplidarFormat::kExpress, 400},
                       Case{RplidarFormat::kDense, 1000}, Case{RplidarFormat::kUltra, 1600}}) {
    Bytes stream = Enc::synthetic(c.format, 200, c.samples, true);
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> byte(1, 255);
    int corrupted = 0;
    for (size_t i = 7; i < stream.size(); ++i) {
      if (u(rng) < 0.01) {
        stream[i] ^= static_cast<uint8_t>(byte(rng));
        ++corrupted;
      }
    }
    RplidarDecoder d(RplidarDecoder::Options{RplidarFormat::kStandard, true});
    std::vector<RplidarRevolution> revs;
    std::uniform_int_distribution<size_t> chunk(1, 600);
    for (size_t at = 0; at < stream.size();) {
      const size_t n = std::min(chunk(rng), stream.size() - at);
      d.feed(stream.data() + at, n, 0.0, revs);
      at += n;
    }
    SCOPED_TRACE(static_cast<int>(c.format));
    EXPECT_GE(revs.size(), 190u);
    EXPECT_LE(revs.size(), 205u);
    EXPECT_GT(d.stats().dropped_packets, 0u);
    EXPECT_GT(d.stats().dropped_bytes, 0u);
    if (c.format != RplidarFormat::kStandard) {
      // Every corrupted capsule fails its checksum.
      EXPECT_GT(d.stats().checksum_errors, static_cast<uint64_t>(corrupted) / 3);
    }
    // What comes out is still the room: most beams within 5 cm.
    int good = 0, total = 0;
    for (const RplidarRevolution& rev : revs) {
      for (const RplidarSample& s : rev.samples) {
        if (s.distance_mm <= 0) continue;
        const double raw = c.format == RplidarFormat::kUltra ? s.angle_deg + ultraOffset(s.distance_mm)
                                                             : s.angle_deg;
        const double r = raw * M_PI / 180.0;
        const double cs = std::abs(std::cos(r)), sn = std::abs(std::sin(r));
        const double expect = std::min(cs > 1e-6 ? 2000.0 / cs : 1e9, sn > 1e-6 ? 3000.0 / sn : 1e9);
        ++total;
        if (std::abs(s.distance_mm - expect) < 50.0) ++good;
      }
    }
    EXPECT_GT(good, 0.95 * total);
  }
}

TEST(RplidarScanBuilder, ClockwiseToCounterClockwise) {
  EXPECT_NEAR(RplidarScanBuilder::rosAngle(0.0), 0.0, 1e-12);
  EXPECT_NEAR(RplidarScanBuilder::rosAngle(90.0), -M_PI / 2, 1e-12);
  EXPECT_NEAR(RplidarScanBuilder::rosAngle(270.0), M_PI / 2, 1e-12);
  EXPECT_NEAR(std::abs(RplidarScanBuilder::rosAngle(180.0)), M_PI, 1e-12);
  EXPECT_NEAR(RplidarScanBuilder::rosAngle(10.0, M_PI / 2), M_PI / 2 - 10.0 * M_PI / 180, 1e-12);

  RplidarScanBuilder::Options o;
  o.mount.fov = 2 * M_PI;
  o.mount.beams = 360;
  RplidarRevolution rev;
  rev.stamp = 12.5;
  rev.samples = {{90.0f, 1000.0f, 47}, {270.0f, 2000.0f, 47}, {0.2f, 3000.0f, 47},
                 {359.9f, 2500.0f, 47}, {45.0f, 0.0f, 0}};
  const Scan scan = RplidarScanBuilder(o).build(rev, 0.1);
  ASSERT_EQ(scan.ranges.size(), 360u);
  EXPECT_DOUBLE_EQ(scan.stamp, 12.5);
  EXPECT_DOUBLE_EQ(scan.scan_time, 0.1);
  EXPECT_NEAR(scan.angle_min, -M_PI, 1e-12);
  EXPECT_NEAR(scan.angle_increment, 2 * M_PI / 360, 1e-12);
  // 90° clockwise is -pi/2: beam 90 from angle_min = -pi.
  EXPECT_FLOAT_EQ(scan.ranges[90], 1.0f);
  EXPECT_FLOAT_EQ(scan.ranges[270], 2.0f);
  // 0.2° and 359.9° both round to 0 rad (beam 180): the nearer wins.
  EXPECT_FLOAT_EQ(scan.ranges[180], 2.5f);
  int finite = 0;
  for (float r : scan.ranges) finite += std::isfinite(r);
  EXPECT_EQ(finite, 3);
  EXPECT_TRUE(std::isinf(scan.ranges[135]));  // the no-return sample at 45° CW
}

TEST(RplidarScanBuilder, PartialFovAndBeamsFromSamples) {
  RplidarScanBuilder::Options o;
  o.mount.fov = M_PI;
  o.mount.beams = 181;
  RplidarRevolution rev;
  rev.samples = {{0.0f, 1000.0f, 47}, {180.0f, 2000.0f, 47}, {270.0f, 3000.0f, 47},
                 {90.0f, 4000.0f, 47}};
  Scan scan = RplidarScanBuilder(o).build(rev, 0.1);
  ASSERT_EQ(scan.ranges.size(), 181u);
  EXPECT_NEAR(scan.angle_min, -M_PI / 2, 1e-12);
  EXPECT_FLOAT_EQ(scan.ranges[90], 1.0f);
  EXPECT_FLOAT_EQ(scan.ranges[180], 3.0f);  // 270° CW = +pi/2, the FOV's far end
  EXPECT_FLOAT_EQ(scan.ranges[0], 4.0f);    // 90° CW = -pi/2
  o.beams = -1;
  o.mount.fov = 2 * M_PI;
  scan = RplidarScanBuilder(o).build(rev, 0.1);
  EXPECT_EQ(scan.ranges.size(), 4u);
  EXPECT_EQ(scan.mount.beams, 4);
}
