#include "slam_plugins/native_map_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_error.h"

namespace slam_plugins {

using wheelchair_hw::ConfigError;

constexpr char NativeMapFile::kMagic[8];
constexpr uint32_t NativeMapFile::kVersion;

namespace {
constexpr std::size_t kHeaderSize = 20;  // magic, version, payload size
constexpr std::size_t kChecksumSize = 4;

std::string at(std::size_t offset) { return "byte " + std::to_string(offset); }

std::string hex(uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

// Little-endian writes, whatever the host.
class Writer {
 public:
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void f64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void bytes(const void* data, std::size_t n) { out_.append(static_cast<const char*>(data), n); }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// Little-endian reads within [begin, end); running past the end names the
// offset and the field.
class Reader {
 public:
  Reader(const std::string& bytes, std::size_t begin, std::size_t end, const std::string& file)
      : b_(bytes), pos_(begin), end_(end), file_(file) {}

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return end_ - pos_; }

  void need(std::size_t n, const char* field) const {
    if (n > remaining()) {
      throw ConfigError(file_, at(pos_),
                        std::string("corrupt: ") + field + " needs " + std::to_string(n) + " bytes, only " +
                            std::to_string(remaining()) + " left in the payload");
    }
  }
  uint64_t unsignedLe(int size, const char* field) {
    need(static_cast<std::size_t>(size), field);
    uint64_t v = 0;
    for (int i = 0; i < size; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(b_[pos_ + i])) << (8 * i);
    pos_ += static_cast<std::size_t>(size);
    return v;
  }
  uint32_t u32(const char* field) { return static_cast<uint32_t>(unsignedLe(4, field)); }
  uint64_t u64(const char* field) { return unsignedLe(8, field); }
  int32_t i32(const char* field) { return static_cast<int32_t>(u32(field)); }
  double f64(const char* field) {
    const uint64_t bits = u64(field);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  // A finite double; `field` names it in the error.
  double finite(const char* field) {
    const std::size_t where = pos_;
    const double v = f64(field);
    if (!std::isfinite(v)) fail(where, std::string("corrupt: ") + field + " is not finite");
    return v;
  }
  const char* take(std::size_t n, const char* field) {
    need(n, field);
    const char* p = b_.data() + pos_;
    pos_ += n;
    return p;
  }
  [[noreturn]] void fail(std::size_t where, const std::string& what) const { throw ConfigError(file_, at(where), what); }

 private:
  const std::string& b_;
  std::size_t pos_;
  std::size_t end_;
  const std::string& file_;
};

const std::array<uint32_t, 256>& crcTable() {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}
}  // namespace

uint32_t NativeMapFile::crc32(const void* data, std::size_t size, uint32_t crc) {
  const auto& table = crcTable();
  const unsigned char* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

std::string NativeMapFile::encode(const NativeMap& map) {
  const wheelchair_hw::OccupancyGrid& g = map.grid;
  if (g.width() <= 0 || g.height() <= 0) throw std::invalid_argument("NativeMapFile: the map is empty");
  if (g.cells().size() != static_cast<std::size_t>(g.width()) * static_cast<std::size_t>(g.height())) {
    throw std::invalid_argument("NativeMapFile: the grid's cell count does not match its size");
  }
  Writer payload;
  payload.u32(static_cast<uint32_t>(map.backend.size()));
  payload.bytes(map.backend.data(), map.backend.size());
  payload.i32(g.width());
  payload.i32(g.height());
  payload.f64(g.resolution());
  payload.f64(g.originX());
  payload.f64(g.originY());
  payload.bytes(g.cells().data(), g.cells().size());
  payload.u64(map.trajectory.size());
  for (const wheelchair_hw::StampedPose& p : map.trajectory) {
    payload.f64(p.stamp);
    payload.f64(p.pose.x);
    payload.f64(p.pose.y);
    payload.f64(p.pose.theta);
  }

  Writer out;
  out.bytes(kMagic, sizeof kMagic);
  out.u32(kVersion);
  out.u64(payload.str().size());
  out.bytes(payload.str().data(), payload.str().size());
  out.u32(crc32(out.str().data(), out.str().size()));
  return out.str();
}

NativeMap NativeMapFile::decode(const std::string& bytes, const std::string& file) {
  // The frame first: header, size, checksum; only then the fields.
  if (bytes.empty()) throw ConfigError(file, at(0), "truncated: the file is empty");
  const std::size_t prefix = std::min(bytes.size(), sizeof kMagic);
  if (std::memcmp(bytes.data(), kMagic, prefix) != 0) {
    throw ConfigError(file, at(0), "not a native map file (no \"WCSLMAP\" magic number)");
  }
  if (bytes.size() < kHeaderSize) {
    throw ConfigError(file, at(bytes.size()),
                      "truncated: the file ends inside the " + std::to_string(kHeaderSize) + "-byte header");
  }
  Reader header(bytes, sizeof kMagic, kHeaderSize, file);
  const uint32_t version = header.u32("version");
  if (version == 0 || version > kVersion) {
    throw ConfigError(file, at(8),
                      "format version " + std::to_string(version) + " is not supported (this reader knows 1 to " +
                          std::to_string(kVersion) + ")");
  }
  const uint64_t payload_size = header.u64("payload size");
  const uint64_t available = bytes.size() - kHeaderSize;
  if (payload_size > available || available - payload_size < kChecksumSize) {
    throw ConfigError(file, at(bytes.size()),
                      "truncated (or a corrupt header): the header announces " + std::to_string(kHeaderSize + payload_size + kChecksumSize) +
                          " bytes, the file has " + std::to_string(bytes.size()));
  }
  const std::size_t checksum_at = kHeaderSize + static_cast<std::size_t>(payload_size);
  if (bytes.size() > checksum_at + kChecksumSize) {
    throw ConfigError(file, at(checksum_at + kChecksumSize),
                      std::to_string(bytes.size() - checksum_at - kChecksumSize) +
                          " unexpected bytes after the checksum (corrupt header or appended data)");
  }
  Reader tail(bytes, checksum_at, bytes.size(), file);
  const uint32_t stored = tail.u32("checksum");
  const uint32_t computed = crc32(bytes.data(), checksum_at);
  if (stored != computed) {
    throw ConfigError(file, at(checksum_at),
                      "checksum mismatch (stored " + hex(stored) + ", computed " + hex(computed) +
                          "): the file is corrupt");
  }

  Reader r(bytes, kHeaderSize, checksum_at, file);
  NativeMap map;
  const uint32_t name_size = r.u32("backend name length");
  map.backend.assign(r.take(name_size, "backend name"), name_size);
  const std::size_t size_at = r.offset();
  const int32_t width = r.i32("width"), height = r.i32("height");
  if (width <= 0 || height <= 0) {
    r.fail(size_at, "corrupt: grid size " + std::to_string(width) + " x " + std::to_string(height));
  }
  const std::size_t resolution_at = r.offset();
  const double resolution = r.finite("resolution");
  if (!(resolution > 0.0)) r.fail(resolution_at, "corrupt: resolution must be > 0");
  const double origin_x = r.finite("origin x");
  const double origin_y = r.finite("origin y");
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t cells_at = r.offset();
  const char* data = r.take(cells, "cells");
  map.grid = wheelchair_hw::OccupancyGrid(width, height, resolution, origin_x, origin_y);
  for (std::size_t i = 0; i < cells; ++i) {
    const int8_t v = static_cast<int8_t>(data[i]);
    if (v < -1 || v > 100) r.fail(cells_at + i, "corrupt: cell value " + std::to_string(v) + " outside -1..100");
    map.grid.cells()[i] = v;
  }
  const std::size_t count_at = r.offset();
  const uint64_t poses = r.u64("trajectory length");
  if (poses > r.remaining() / 32) {
    r.fail(count_at, "corrupt: " + std::to_string(poses) + " poses do not fit in the " +
                         std::to_string(r.remaining()) + " bytes left");
  }
  map.trajectory.resize(static_cast<std::size_t>(poses));
  for (wheelchair_hw::StampedPose& p : map.trajectory) {
    p.stamp = r.finite("pose stamp");
    p.pose.x = r.finite("pose x");
    p.pose.y = r.finite("pose y");
    p.pose.theta = r.finite("pose theta");
  }
  if (r.remaining() != 0) {
    r.fail(r.offset(), "corrupt: " + std::to_string(r.remaining()) + " bytes left over before the checksum");
  }
  return map;
}

void NativeMapFile::save(const std::string& path, const NativeMap& map) {
  wheelchair_hw::AtomicFile::write(path, encode(map));
}

NativeMap NativeMapFile::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path, "", "read error");
  return decode(text.str(), path);
}

}  // namespace slam_plugins
