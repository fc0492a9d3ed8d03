#include "wheelchair_hw/rplidar_decoder.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_hw {
namespace {

constexpr int kFullCircleQ6 = 360 * 64;
constexpr uint8_t kCapsuleQuality = 47;  // capsules carry no quality

uint16_t u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

double wrap360(double a) {
  if (a >= 0.0 && a < 360.0) return a;
  a = std::fmod(a, 360.0);
  if (a < 0.0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

// A standard node: S and not-S differ, check bit set, angle below 360°.
bool nodeValid(const uint8_t* q) {
  if ((q[0] & 1) == ((q[0] >> 1) & 1)) return false;
  if ((q[1] & 1) == 0) return false;
  return ((q[1] >> 1) | (q[2] << 7)) < kFullCircleQ6;
}

double nodeAngle(const uint8_t* q) { return ((q[1] >> 1) | (q[2] << 7)) / 64.0; }

// Ultra cabins: the 12-bit `major` is a variable-scale distance (mm):
// [0, 512) as is, then segments of step 2, 4, 8 and 16 mm.
int vbsDecode(int scaled, int& level) {
  static const int kScaledBase[] = {3328, 1792, 1280, 512, 0};
  static const int kLevel[] = {4, 3, 2, 1, 0};
  static const int kTargetBase[] = {1 << 14, 1 << 12, 1 << 11, 1 << 9, 0};
  for (int i = 0; i < 5; ++i) {
    const int remain = scaled - kScaledBase[i];
    if (remain >= 0) {
      level = kLevel[i];
      return kTargetBase[i] + remain * (1 << level);
    }
  }
  level = 0;
  return 0;
}

int signed10(uint32_t v) {
  const int x = static_cast<int>(v & 0x3FF);
  return (x & 0x200) ? x - 1024 : x;
}

// Ultra samples: the angle of the optical centre lags the start angle by a
// distance-dependent amount (degrees); the model of Slamtec's public SDK.
double ultraOffsetDeg(double distance_mm) {
  const int dist_q2 = static_cast<int>(distance_mm * 4.0);
  if (dist_q2 < 50 * 4) return 7.5;
  const double k2 = 98361 / dist_q2;  // integer division, as the device's model
  const double rad = 8.0 * M_PI / 180.0 - (k2 * 64.0 + std::floor(k2 * k2 * k2 / 98304.0)) / 65536.0;
  return rad * 180.0 / M_PI;
}

}  // namespace

RplidarDecoder::RplidarDecoder(const Options& options)
    : options_(options), format_(options.format) {
  reset(options.format);
  if (options.expect_descriptor) expectDescriptor();
}

void RplidarDecoder::clearRevolution() {
  current_.samples.clear();
  current_.stamp = 0.0;
  started_ = false;
  have_prev_ = false;
}

void RplidarDecoder::reset(RplidarFormat format) {
  buffer_.clear();
  resetState(format);
}

void RplidarDecoder::resetState(RplidarFormat format) {
  format_ = format;
  waiting_descriptor_ = false;
  synced_ = false;
  clearRevolution();
  cached_valid_ = false;
  gap_ = false;
  last_delta_ = 0.0;
}

void RplidarDecoder::expectDescriptor() {
  reset(format_);
  waiting_descriptor_ = true;
}

size_t RplidarDecoder::packetSize() const {
  switch (format_) {
    case RplidarFormat::kStandard: return RplidarProtocol::kNodeSize;
    case RplidarFormat::kExpress: return RplidarProtocol::kExpressCapsuleSize;
    case RplidarFormat::kDense: return RplidarProtocol::kDenseCapsuleSize;
    case RplidarFormat::kUltra: return RplidarProtocol::kUltraCapsuleSize;
  }
  return RplidarProtocol::kNodeSize;
}

size_t RplidarDecoder::feed(const uint8_t* data, size_t size, double stamp,
                            std::vector<RplidarRevolution>& out) {
  stats_.bytes += size;
  out_ = &out;
  stamp_ = stamp;
  const size_t before = out.size();
  buffer_.insert(buffer_.end(), data, data + size);
  size_t pos = 0;
  while (pos < buffer_.size()) {
    const uint8_t* p = buffer_.data() + pos;
    const size_t n = buffer_.size() - pos;
    size_t used;
    if (waiting_descriptor_)
      used = stepDescriptor(p, n);
    else if (format_ == RplidarFormat::kStandard)
      used = stepStandard(p, n);
    else
      used = stepCapsule(p, n);
    if (used == 0) break;
    pos += used;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos));
  out_ = nullptr;
  return out.size() - before;
}

size_t RplidarDecoder::stepDescriptor(const uint8_t* p, size_t n) {
  if (p[0] != RplidarProtocol::kSync1) {
    ++stats_.skipped_bytes;
    return 1;
  }
  if (n < 2) return 0;
  if (p[1] != RplidarProtocol::kSync2) {
    ++stats_.skipped_bytes;
    return 1;
  }
  if (n < RplidarProtocol::kDescriptorSize) return 0;
  RplidarDescriptor d;
  RplidarFormat f;
  if (RplidarProtocol::parseDescriptor(p, n, d) && RplidarProtocol::scanFormat(d, f)) {
    resetState(f);  // not the buffer: feed() is walking it
    synced_ = true;  // the first packet follows the descriptor
    ++stats_.descriptors;
    return RplidarProtocol::kDescriptorSize;
  }
  ++stats_.skipped_bytes;
  return 1;
}

void RplidarDecoder::loseSync(size_t bytes) {
  if (synced_) ++stats_.dropped_packets;
  synced_ = false;
  gap_ = true;
  stats_.dropped_bytes += bytes;
}

size_t RplidarDecoder::stepStandard(const uint8_t* p, size_t n) {
  constexpr size_t kSize = RplidarProtocol::kNodeSize;
  if (n < kSize) return 0;
  if (!synced_) {
    // Lock only onto a run of valid nodes with small forward angle steps.
    const size_t k = static_cast<size_t>(std::max(1, options_.resync_nodes));
    if (n < k * kSize) return 0;
    for (size_t i = 0; i < k; ++i) {
      const uint8_t* q = p + i * kSize;
      bool ok = nodeValid(q);
      if (ok && i > 0) ok = wrap360(nodeAngle(q) - nodeAngle(q - kSize)) < 45.0;
      if (!ok) {
        ++stats_.dropped_bytes;
        return 1;
      }
    }
    synced_ = true;
  } else if (!nodeValid(p)) {
    loseSync(1);
    return 1;
  }
  ++stats_.packets;
  const bool start = p[0] & 1;
  const double angle = nodeAngle(p);
  // A start flag counts where the angle went back (a corrupted flag alone
  // does not split a turn).
  if (start && (!have_prev_ || prev_raw_ - angle > 180.0)) boundary();
  sample(angle, angle, u16(p + 3) / 4.0, static_cast<uint8_t>(p[0] >> 2));
  return kSize;
}

size_t RplidarDecoder::stepCapsule(const uint8_t* p, size_t n) {
  const size_t size = packetSize();
  if ((p[0] >> 4) != 0xA) {
    loseSync(1);
    return 1;
  }
  if (n < 2) return 0;
  if ((p[1] >> 4) != 0x5) {
    loseSync(1);
    return 1;
  }
  if (n < size) return 0;
  const uint8_t expected = static_cast<uint8_t>((p[0] & 0xF) | ((p[1] & 0xF) << 4));
  const bool angle_ok = (u16(p + 2) & 0x7FFF) < kFullCircleQ6;
  if (RplidarProtocol::checksum(p + 2, size - 2) != expected || !angle_ok) {
    ++stats_.checksum_errors;
    if (!synced_) ++stats_.dropped_packets;  // loseSync counts it when synced
    loseSync(1);
    return 1;
  }
  synced_ = true;
  ++stats_.packets;
  capsule(p);
  return size;
}

void RplidarDecoder::capsule(const uint8_t* p) {
  const double start = (u16(p + 2) & 0x7FFF) / 64.0;
  if (p[3] & 0x80) {  // S: a new measurement run; nothing before it to pair with
    cached_valid_ = false;
    last_delta_ = 0.0;
  }
  if (cached_valid_) {
    double delta = wrap360(start - cached_start_);
    if (gap_) {
      // The next capsule was lost: assume the speed did not change.
      if (last_delta_ > 0.0) decodeCached(last_delta_, nullptr);
    } else if (delta > 0.0) {
      if (last_delta_ > 0.0 && delta > 4.0 * last_delta_) delta = last_delta_;
      last_delta_ = delta;
      decodeCached(delta, p);
    }
  }
  cached_.assign(p, p + packetSize());
  cached_start_ = start;
  cached_valid_ = true;
  gap_ = false;
}

void RplidarDecoder::decodeCached(double delta, const uint8_t* next) {
  const uint8_t* c = cached_.data();
  const double start = cached_start_;
  switch (format_) {
    case RplidarFormat::kExpress: {
      const double step = delta / 32.0;
      for (int k = 0; k < 16; ++k) {
        const uint8_t* cab = c + 4 + 5 * k;
        const uint16_t d[2] = {u16(cab), u16(cab + 2)};
        int t[2] = {(cab[4] & 0xF) | ((d[0] & 3) << 4), (cab[4] >> 4) | ((d[1] & 3) << 4)};
        for (int s = 0; s < 2; ++s) {
          if (t[s] & 0x20) t[s] -= 64;  // 6-bit signed, q3 degrees
          const double raw = start + step * (2 * k + s);
          const double dist = d[s] >> 2;
          sample(raw, raw - t[s] / 8.0, dist, dist > 0 ? kCapsuleQuality : 0);
        }
      }
      break;
    }
    case RplidarFormat::kDense: {
      const double step = delta / 40.0;
      for (int j = 0; j < 40; ++j) {
        const double raw = start + step * j;
        const double dist = u16(c + 4 + 2 * j);
        sample(raw, raw, dist, dist > 0 ? kCapsuleQuality : 0);
      }
      break;
    }
    case RplidarFormat::kUltra: {
      const double step = delta / 96.0;
      for (int k = 0; k < 32; ++k) {
        const uint32_t w = u32(c + 4 + 4 * k);
        int major_next = -1;
        if (k < 31)
          major_next = static_cast<int>(u32(c + 8 + 4 * k) & 0xFFF);
        else if (next)
          major_next = static_cast<int>(u32(next + 4) & 0xFFF);
        int level1 = 0, level2 = 0;
        const int d0 = vbsDecode(static_cast<int>(w & 0xFFF), level1);
        const int d_next = major_next >= 0 ? vbsDecode(major_next, level2) : 0;
        int base1 = d0;
        if (d0 == 0 && d_next != 0) {
          base1 = d_next;
          level1 = level2;
        }
        const int p1 = signed10(w >> 12), p2 = signed10(w >> 22);
        int dist[3] = {d0, 0, 0};
        if (p1 != 511 && p1 != -512) dist[1] = base1 + p1 * (1 << level1);
        if (major_next >= 0 && p2 != 511 && p2 != -512) dist[2] = d_next + p2 * (1 << level2);
        for (int s = 0; s < 3; ++s) {
          const double dm = std::max(0, dist[s]);
          const double raw = start + step * (3 * k + s);
          sample(raw, raw - ultraOffsetDeg(dm), dm, dm > 0 ? kCapsuleQuality : 0);
        }
      }
      break;
    }
    case RplidarFormat::kStandard:
      break;
  }
}

void RplidarDecoder::sample(double raw_deg, double angle_deg, double distance_mm,
                            uint8_t quality) {
  ++stats_.samples;
  raw_deg = wrap360(raw_deg);
  // Capsules: a revolution ends where the raw angle wraps. Standard nodes
  // called boundary() already on their start flag.
  // Within a turn the raw angle only grows: any real decrease is a wrap, even
  // when most of a turn was lost. Half a capsule's span allows for a speed
  // change while extrapolating over a lost capsule.
  if (format_ != RplidarFormat::kStandard && have_prev_ &&
      prev_raw_ - raw_deg > std::max(1.0, 0.5 * last_delta_))
    boundary();
  have_prev_ = true;
  prev_raw_ = raw_deg;
  if (!started_) return;
  if (current_.samples.size() >= options_.max_samples) {
    ++stats_.discarded_revolutions;
    current_.samples.clear();
    started_ = false;
    return;
  }
  current_.samples.push_back(
      {static_cast<float>(wrap360(angle_deg)), static_cast<float>(distance_mm), quality});
  current_.stamp = stamp_;
}

void RplidarDecoder::boundary() {
  if (started_ && !current_.samples.empty()) {
    const size_t reserve = current_.samples.size() + 64;
    out_->push_back(std::move(current_));
    ++stats_.revolutions;
    current_ = RplidarRevolution{};
    current_.samples.reserve(reserve);
  }
  current_.samples.clear();
  started_ = true;
}

}  // namespace wheelchair_hw
