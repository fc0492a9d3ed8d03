#include "wheelchair_hw/lcm_messages.h"

#include <cmath>
#include <cstring>

namespace wheelchair_hw {
namespace {

constexpr uint8_t kFlagExtended = 1u << 0;
constexpr uint8_t kFlagRtr = 1u << 1;
constexpr uint8_t kFlagError = 1u << 2;
constexpr uint8_t kFlagTx = 1u << 3;
constexpr uint8_t kKnownFlags = kFlagExtended | kFlagRtr | kFlagError | kFlagTx;

void putU8(std::vector<uint8_t>& out, uint8_t v) { out.push_back(v); }

void putLe(std::vector<uint8_t>& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

void putF64(std::vector<uint8_t>& out, double v) {
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  putLe(out, bits, 8);
}

void header(std::vector<uint8_t>& out, uint8_t tag, int64_t stamp_ns) {
  putU8(out, tag);
  putU8(out, kLcmMessageVersion);
  putLe(out, static_cast<uint64_t>(stamp_ns), 8);
}

const char* kindName(uint8_t tag) {
  switch (tag) {
    case kLcmSerialChunkTag: return "serial chunk";
    case kLcmCanFrameTag: return "CAN frame";
    case kLcmMotorCommandTag: return "motor command";
    default: return "unknown";
  }
}

// Reads fields in order; every failure names the field and the offset.
class Reader {
 public:
  Reader(const uint8_t* data, size_t size, uint8_t tag) : p_(data), n_(size), tag_(tag) {
    if (!data && size > 0) fail("null message buffer");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw LcmMessageError(std::string(kindName(tag_)) + " message: " + what, pos_);
  }

  void need(size_t bytes, const char* field) const {
    if (n_ - pos_ < bytes) {
      throw LcmMessageError(std::string(kindName(tag_)) + " message truncated: " + field + " needs " +
                                std::to_string(bytes) + " byte(s), " + std::to_string(n_ - pos_) + " left",
                            n_);
    }
  }

  uint64_t le(int bytes, const char* field) {
    need(static_cast<size_t>(bytes), field);
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += static_cast<size_t>(bytes);
    return v;
  }

  double f64(const char* field) {
    const uint64_t bits = le(8, field);
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

  void header(int64_t& stamp_ns) {
    need(1, "kind");
    if (p_[0] != tag_) {
      fail(std::string("not a ") + kindName(tag_) + " message (kind byte 0x" + hex(p_[0]) + ", " +
           kindName(p_[0]) + ")");
    }
    pos_ = 1;
    need(1, "version");
    const uint8_t version = p_[1];
    if (version != kLcmMessageVersion) {
      fail("unknown version " + std::to_string(version) + " (this build reads version " +
           std::to_string(kLcmMessageVersion) + ")");
    }
    pos_ = 2;
    stamp_ns = static_cast<int64_t>(le(8, "stamp"));
  }

  void bytes(uint8_t* out, size_t count, const char* field) {
    need(count, field);
    if (count > 0) std::memcpy(out, p_ + pos_, count);
    pos_ += count;
  }

  void end() const {
    if (pos_ != n_) fail(std::to_string(n_ - pos_) + " trailing byte(s)");
  }

  size_t pos() const { return pos_; }
  void back(size_t bytes) { pos_ -= bytes; }

 private:
  static std::string hex(uint8_t v) {
    static const char* d = "0123456789abcdef";
    return {d[v >> 4], d[v & 15]};
  }

  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
  uint8_t tag_;
};

LcmDirection direction(Reader& r, uint8_t v) {
  if (v > 1) {
    r.back(1);
    r.fail("bad direction " + std::to_string(v) + " (0 rx, 1 tx)");
  }
  return static_cast<LcmDirection>(v);
}

}  // namespace

int64_t lcmStampNs(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

double lcmStampSeconds(int64_t ns) {
  // Whole seconds and the rest apart: exact for any stamp a double can hold.
  const int64_t s = ns / 1000000000;
  const int64_t rest = ns % 1000000000;
  return static_cast<double>(s) + static_cast<double>(rest) * 1e-9;
}

std::vector<uint8_t> encodeLcmMessage(const LcmSerialChunk& m) {
  if (m.bytes.size() > 0xFFFFFFFFu) throw std::invalid_argument("serial chunk larger than 4 GiB");
  std::vector<uint8_t> out;
  out.reserve(15 + m.bytes.size());
  header(out, kLcmSerialChunkTag, m.stamp_ns);
  putU8(out, static_cast<uint8_t>(m.direction));
  putLe(out, m.bytes.size(), 4);
  out.insert(out.end(), m.bytes.begin(), m.bytes.end());
  return out;
}

std::vector<uint8_t> encodeLcmMessage(const LcmCanFrame& m) {
  if (m.frame.dlc > 8) throw std::invalid_argument("CAN frame dlc " + std::to_string(m.frame.dlc) + " > 8");
  std::vector<uint8_t> out;
  out.reserve(16 + 8);
  header(out, kLcmCanFrameTag, m.stamp_ns);
  putLe(out, m.frame.id, 4);
  uint8_t flags = 0;
  if (m.frame.extended) flags |= kFlagExtended;
  if (m.frame.rtr) flags |= kFlagRtr;
  if (m.frame.error) flags |= kFlagError;
  if (m.direction == LcmDirection::kTx) flags |= kFlagTx;
  putU8(out, flags);
  putU8(out, m.frame.dlc);
  out.insert(out.end(), m.frame.data.begin(), m.frame.data.begin() + m.frame.dlc);
  return out;
}

std::vector<uint8_t> encodeLcmMessage(const LcmMotorCommand& m) {
  std::vector<uint8_t> out;
  out.reserve(26);
  header(out, kLcmMotorCommandTag, m.stamp_ns);
  putF64(out, m.left);
  putF64(out, m.right);
  return out;
}

LcmSerialChunk decodeLcmSerialChunk(const uint8_t* data, size_t size) {
  Reader r(data, size, kLcmSerialChunkTag);
  LcmSerialChunk m;
  r.header(m.stamp_ns);
  m.direction = direction(r, static_cast<uint8_t>(r.le(1, "direction")));
  const uint64_t n = r.le(4, "length");
  r.need(n, "data");
  m.bytes.resize(n);
  r.bytes(m.bytes.data(), n, "data");
  r.end();
  return m;
}

LcmCanFrame decodeLcmCanFrame(const uint8_t* data, size_t size) {
  Reader r(data, size, kLcmCanFrameTag);
  LcmCanFrame m;
  r.header(m.stamp_ns);
  m.frame.id = static_cast<uint32_t>(r.le(4, "id"));
  const uint8_t flags = static_cast<uint8_t>(r.le(1, "flags"));
  if (flags & ~kKnownFlags) {
    r.back(1);
    r.fail("unknown flag bits in " + std::to_string(flags));
  }
  m.frame.extended = flags & kFlagExtended;
  m.frame.rtr = flags & kFlagRtr;
  m.frame.error = flags & kFlagError;
  m.direction = (flags & kFlagTx) ? LcmDirection::kTx : LcmDirection::kRx;
  const uint32_t max_id = m.frame.extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId;
  if (!m.frame.error && m.frame.id > max_id) {
    r.back(5);
    r.fail("id " + std::to_string(m.frame.id) + " out of range for a " +
           (m.frame.extended ? "29" : "11") + "-bit identifier");
  }
  m.frame.dlc = static_cast<uint8_t>(r.le(1, "dlc"));
  if (m.frame.dlc > 8) {
    r.back(1);
    r.fail("dlc " + std::to_string(m.frame.dlc) + " > 8");
  }
  r.bytes(m.frame.data.data(), m.frame.dlc, "data");
  r.end();
  return m;
}

LcmMotorCommand decodeLcmMotorCommand(const uint8_t* data, size_t size) {
  Reader r(data, size, kLcmMotorCommandTag);
  LcmMotorCommand m;
  r.header(m.stamp_ns);
  m.left = r.f64("left");
  m.right = r.f64("right");
  r.end();
  return m;
}

}  // namespace wheelchair_hw
