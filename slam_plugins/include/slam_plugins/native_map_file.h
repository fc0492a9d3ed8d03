#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/stamped_pose.h"

namespace slam_plugins {

// What a saved SLAM session holds: the map and the trajectory that built it.
struct NativeMap {
  wheelchair_hw::OccupancyGrid grid;
  std::vector<wheelchair_hw::StampedPose> trajectory;  // map poses of base_link, by stamp
  std::string backend;                                 // the plugin that wrote it (may be empty)
};

// The project's own map file (".wcmap"): unlike map_server's YAML + PGM it
// keeps every cell value (0..100, -1) and the trajectory, and says which
// version of the format wrote it. Little-endian, byte by byte:
//
//   offset  size  field
//   0       8     magic "WCSLMAP\0"
//   8       4     uint32 version (kVersion)
//   12      8     uint64 payload size: the bytes from offset 20 up to the checksum
//   20      4     uint32 length of the backend name, then its bytes
//   .       4+4   int32 width, int32 height (cells, both > 0)
//   .       8*3   float64 resolution (m), origin x, origin y (m)
//   .       w*h   int8 cells, row-major from the lowest y (nav_msgs conventions)
//   .       8     uint64 trajectory length n, then n x 4 float64 (stamp, x, y, theta)
//   end-4   4     uint32 CRC-32 (IEEE 802.3, as zlib's crc32) of every byte before it
//
// A reader of version N refuses files of a later version.
class NativeMapFile {
 public:
  static constexpr char kMagic[8] = {'W', 'C', 'S', 'L', 'M', 'A', 'P', '\0'};
  static constexpr uint32_t kVersion = 1;
  static constexpr const char* kExtension = ".wcmap";

  // Writes atomically (wheelchair_hw::AtomicFile); std::runtime_error on I/O
  // errors, std::invalid_argument for an empty grid.
  static void save(const std::string& path, const NativeMap& map);
  // Throws wheelchair_hw::ConfigError naming the file and the byte offset
  // ("byte N") on a missing, truncated, corrupt or newer-version file.
  static NativeMap load(const std::string& path);

  // The same without files; `file` names the source in errors.
  static std::string encode(const NativeMap& map);
  static NativeMap decode(const std::string& bytes, const std::string& file);

  // CRC-32 (IEEE) of `size` bytes, continuing from `crc` (0 to start).
  static uint32_t crc32(const void* data, std::size_t size, uint32_t crc = 0);
};

}  // namespace slam_plugins
