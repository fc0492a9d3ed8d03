#include "wheelchair_hw/rplidar_stream_encoder.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_hw {
namespace {

void put16(std::vector<uint8_t>& out, uint32_t v) {
  out.push_back(static_cast<uint8_t>(v));
  out.push_back(static_cast<uint8_t>(v >> 8));
}

double wrap360(double a) {
  a = std::fmod(a, 360.0);
  if (a < 0.0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

// Starts a capsule: sync nibbles (checksum filled in by finishCapsule) and
// the start angle with the S flag.
size_t beginCapsule(std::vector<uint8_t>& out, double start_deg, bool start_flag) {
  const size_t at = out.size();
  out.push_back(0xA0);
  out.push_back(0x50);
  const uint32_t q6 = static_cast<uint32_t>(std::lround(wrap360(start_deg) * 64.0)) % (360 * 64);
  put16(out, q6 | (start_flag ? 0x8000u : 0u));
  return at;
}

void finishCapsule(std::vector<uint8_t>& out, size_t at) {
  const uint8_t cs = RplidarProtocol::checksum(out.data() + at + 2, out.size() - at - 2);
  out[at] = static_cast<uint8_t>(0xA0 | (cs & 0xF));
  out[at + 1] = static_cast<uint8_t>(0x50 | (cs >> 4));
}

int decodeMajor(int scaled, int& level) {
  static const int kScaledBase[] = {3328, 1792, 1280, 512, 0};
  static const int kTargetBase[] = {1 << 14, 1 << 12, 1 << 11, 1 << 9, 0};
  for (int i = 0; i < 5; ++i) {
    if (scaled >= kScaledBase[i]) {
      level = 4 - i;
      return kTargetBase[i] + ((scaled - kScaledBase[i]) << level);
    }
  }
  level = 0;
  return 0;
}

// A 10-bit prediction of `d` from `base`; 511 marks "no sample".
uint32_t predict(int d, int base, int level) {
  if (d <= 0) return 0x1FF;
  const long q = std::lround(static_cast<double>(d - base) / (1 << level));
  if (q < -511 || q > 510) return 0x1FF;
  return static_cast<uint32_t>(q) & 0x3FF;
}

}  // namespace

void RplidarStreamEncoder::node(std::vector<uint8_t>& out, double angle_deg, double distance_mm,
                                uint8_t quality, bool start) {
  const uint32_t q6 = static_cast<uint32_t>(std::lround(wrap360(angle_deg) * 64.0)) % (360 * 64);
  const uint32_t q2 = static_cast<uint32_t>(std::clamp(std::lround(distance_mm * 4.0), 0L, 65535L));
  out.push_back(static_cast<uint8_t>((quality << 2) | (start ? 0x1 : 0x2)));
  out.push_back(static_cast<uint8_t>(((q6 & 0x7F) << 1) | 1));
  out.push_back(static_cast<uint8_t>(q6 >> 7));
  put16(out, q2);
}

void RplidarStreamEncoder::expressCapsule(std::vector<uint8_t>& out, double start_deg,
                                          bool start_flag, const uint16_t distance_mm[32],
                                          const double dtheta_deg[32]) {
  const size_t at = beginCapsule(out, start_deg, start_flag);
  for (int k = 0; k < 16; ++k) {
    uint32_t t[2], d[2];
    for (int s = 0; s < 2; ++s) {
      t[s] = static_cast<uint32_t>(std::lround(dtheta_deg[2 * k + s] * 8.0)) & 0x3F;
      d[s] = (static_cast<uint32_t>(std::min<int>(distance_mm[2 * k + s], 16383)) << 2) | (t[s] >> 4);
      put16(out, d[s]);
    }
    out.push_back(static_cast<uint8_t>((t[0] & 0xF) | ((t[1] & 0xF) << 4)));
  }
  finishCapsule(out, at);
}

void RplidarStreamEncoder::denseCapsule(std::vector<uint8_t>& out, double start_deg,
                                        bool start_flag, const uint16_t distance_mm[40]) {
  const size_t at = beginCapsule(out, start_deg, start_flag);
  for (int j = 0; j < 40; ++j) put16(out, distance_mm[j]);
  finishCapsule(out, at);
}

int RplidarStreamEncoder::ultraMajor(int d, int& level) {
  int scaled;
  if (d < 512) scaled = std::max(0, d);
  else if (d < 2048) scaled = 512 + ((d - 512) >> 1);
  else if (d < 4096) scaled = 1280 + ((d - 2048) >> 2);
  else if (d < 16384) scaled = 1792 + ((d - 4096) >> 3);
  else scaled = std::min(4095, 3328 + ((d - 16384) >> 4));
  decodeMajor(scaled, level);
  return scaled;
}

void RplidarStreamEncoder::ultraCapsule(std::vector<uint8_t>& out, double start_deg,
                                        bool start_flag, const int distance_mm[96],
                                        int next_first_distance_mm) {
  const size_t at = beginCapsule(out, start_deg, start_flag);
  for (int k = 0; k < 32; ++k) {
    int level0, level_next;
    const uint32_t major = static_cast<uint32_t>(ultraMajor(distance_mm[3 * k], level0));
    const int next_d = k < 31 ? distance_mm[3 * k + 3] : next_first_distance_mm;
    const int next_major = ultraMajor(next_d, level_next);
    const int base0 = decodeMajor(static_cast<int>(major), level0);
    const int base_next = decodeMajor(next_major, level_next);
    int base1 = base0, level1 = level0;
    if (base0 == 0 && base_next != 0) {
      base1 = base_next;
      level1 = level_next;
    }
    const uint32_t p1 = predict(distance_mm[3 * k + 1], base1, level1);
    const uint32_t p2 = predict(distance_mm[3 * k + 2], base_next, level_next);
    const uint32_t w = major | (p1 << 12) | (p2 << 22);
    put16(out, w & 0xFFFF);
    put16(out, w >> 16);
  }
  finishCapsule(out, at);
}

int RplidarStreamEncoder::samplesPerPacket(RplidarFormat format) {
  switch (format) {
    case RplidarFormat::kStandard: return 1;
    case RplidarFormat::kExpress: return 32;
    case RplidarFormat::kDense: return 40;
    case RplidarFormat::kUltra: return 96;
  }
  return 1;
}

std::vector<uint8_t> RplidarStreamEncoder::synthetic(
    RplidarFormat format, int revolutions, int n, bool with_descriptor,
    const std::function<double(double)>& distance_mm) {
  auto dist = [&](double a) {
    if (distance_mm) return distance_mm(a);
    // A 4 m x 6 m room seen from off-centre, with one gap of no returns.
    if (a > 100.0 && a < 104.0) return 0.0;
    const double r = a * M_PI / 180.0;
    const double c = std::abs(std::cos(r)), s = std::abs(std::sin(r));
    return std::min(c > 1e-6 ? 2000.0 / c : 1e9, s > 1e-6 ? 3000.0 / s : 1e9);
  };
  std::vector<uint8_t> out;
  if (with_descriptor) {
    const RplidarDescriptor d = RplidarProtocol::scanDescriptor(format);
    out = RplidarProtocol::descriptor(d.length, d.send_mode, d.data_type);
  }
  const int m = samplesPerPacket(format);
  const double step = 360.0 / n;
  // Lead-in of two packets before 0°, tail of three packets past the end.
  const long first = -2L * m;
  const long last = static_cast<long>(revolutions) * n + 3L * m;
  out.reserve(out.size() + static_cast<size_t>(last - first) * 5);
  bool first_capsule = true;
  for (long i = first; i < last; i += m) {
    const double a0 = wrap360(i * step);
    const bool wraps = ((i % n) + n) % n == 0;
    switch (format) {
      case RplidarFormat::kStandard:
        node(out, a0, dist(a0), 15, wraps);
        break;
      case RplidarFormat::kExpress: {
        uint16_t d[32];
        double t[32];
        for (int j = 0; j < 32; ++j) {
          d[j] = static_cast<uint16_t>(std::lround(std::min(dist(wrap360(a0 + j * step)), 16000.0)));
          t[j] = 0.0;
        }
        expressCapsule(out, a0, first_capsule, d, t);
        break;
      }
      case RplidarFormat::kDense: {
        uint16_t d[40];
        for (int j = 0; j < 40; ++j)
          d[j] = static_cast<uint16_t>(std::lround(std::min(dist(wrap360(a0 + j * step)), 60000.0)));
        denseCapsule(out, a0, first_capsule, d);
        break;
      }
      case RplidarFormat::kUltra: {
        int d[96];
        for (int j = 0; j < 96; ++j)
          d[j] = static_cast<int>(std::lround(std::min(dist(wrap360(a0 + j * step)), 25000.0)));
        const int next = static_cast<int>(std::lround(std::min(dist(wrap360(a0 + 96 * step)), 25000.0)));
        ultraCapsule(out, a0, first_capsule, d, next);
        break;
      }
    }
    first_capsule = false;
  }
  return out;
}

}  // namespace wheelchair_hw
