#include "wheelchair_hw/can_signal.h"

#include <cmath>
#include <limits>

namespace wheelchair_hw {
namespace {

uint64_t widthMask(int bits) { return bits >= 64 ? ~uint64_t{0} : ((uint64_t{1} << bits) - 1); }

uint64_t assemble(const CanSignal& s, const CanFrame& f) {
  const int n = s.byteCount();
  uint64_t u = 0;
  for (int k = 0; k < n; ++k) {
    if (s.big_endian) {
      u = (u << 8) | f.data[s.byte + k];
    } else {
      u |= uint64_t{f.data[s.byte + k]} << (8 * k);
    }
  }
  return u;
}

void scatter(const CanSignal& s, uint64_t u, CanFrame& f) {
  const int n = s.byteCount();
  for (int k = 0; k < n; ++k) {
    const int shift = s.big_endian ? 8 * (n - 1 - k) : 8 * k;
    f.data[s.byte + k] = static_cast<uint8_t>(u >> shift);
  }
}

bool fits(const CanSignal& s) {
  return s.bits >= 1 && s.bits <= 64 && s.bit >= 0 && s.bit <= 7 && s.byte >= 0 &&
         s.byte + s.byteCount() <= 8 && s.byteCount() <= 8;
}

}  // namespace

uint64_t CanSignal::occupancy() const {
  if (!fits(*this)) return 0;
  const int n = byteCount();
  uint64_t occ = 0;
  for (int j = bit; j < bit + bits; ++j) {
    const int k = j / 8;
    const int payload_byte = big_endian ? byte + (n - 1 - k) : byte + k;
    occ |= uint64_t{1} << (8 * payload_byte + j % 8);
  }
  return occ;
}

int64_t CanSignal::minRaw() const {
  if (!is_signed) return 0;
  return bits >= 64 ? std::numeric_limits<int64_t>::min() : -(int64_t{1} << (bits - 1));
}

int64_t CanSignal::maxRaw() const {
  if (is_signed) return bits >= 64 ? std::numeric_limits<int64_t>::max() : (int64_t{1} << (bits - 1)) - 1;
  return bits >= 63 ? std::numeric_limits<int64_t>::max() : (int64_t{1} << bits) - 1;
}

bool CanSignal::decodeRaw(const CanFrame& f, int64_t& raw) const {
  if (!fits(*this) || f.dlc < byte + byteCount()) return false;
  uint64_t v = (assemble(*this, f) >> bit) & widthMask(bits);
  if (is_signed && bits < 64 && (v >> (bits - 1)) & 1) v |= ~widthMask(bits);
  raw = static_cast<int64_t>(v);
  return true;
}

bool CanSignal::decode(const CanFrame& f, double& value) const {
  int64_t raw = 0;
  if (!decodeRaw(f, raw)) return false;
  const double r = is_signed ? static_cast<double>(raw) : static_cast<double>(static_cast<uint64_t>(raw));
  value = r * scale + offset;
  return true;
}

void CanSignal::encodeRaw(int64_t raw, CanFrame& f) const {
  if (!fits(*this)) return;
  const uint64_t mask = widthMask(bits) << bit;
  uint64_t u = assemble(*this, f);
  u = (u & ~mask) | ((static_cast<uint64_t>(raw) << bit) & mask);
  scatter(*this, u, f);
}

bool CanSignal::encode(double value, CanFrame& f) const {
  if (!std::isfinite(value) || scale == 0.0 || !std::isfinite(scale)) {
    encodeRaw(0, f);
    return false;
  }
  const double r = std::round((value - offset) / scale);
  if (!is_signed && bits == 64) {
    // The whole unsigned 64-bit range: saturate outside [0, 2^64).
    if (!(r >= 0.0)) {
      encodeRaw(0, f);
      return false;
    }
    if (r >= 18446744073709551616.0) {
      encodeRaw(-1, f);  // all ones
      return false;
    }
    encodeRaw(static_cast<int64_t>(static_cast<uint64_t>(r)), f);
    return true;
  }
  const int64_t lo = minRaw(), hi = maxRaw();
  // Compare in double against exact powers of two, then convert safely.
  if (!(r >= static_cast<double>(lo))) {
    encodeRaw(lo, f);
    return false;
  }
  if (r >= std::ldexp(1.0, is_signed ? bits - 1 : bits)) {
    encodeRaw(hi, f);
    return false;
  }
  encodeRaw(static_cast<int64_t>(r), f);
  return true;
}

}  // namespace wheelchair_hw
