#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>

#include "slam_plugins/native_map_file.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"

using slam_plugins::NativeMap;
using slam_plugins::NativeMapFile;
using wheelchair_hw::ConfigError;
using wheelchair_hw::OccupancyGrid;

namespace {
NativeMap sample() {
  NativeMap m;
  m.backend = "likelihood_field";
  m.grid = OccupancyGrid(7, 5, 0.05, -1.25, 2.5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) m.grid.set(x, y, static_cast<int8_t>((x * 17 + y * 31) % 102 - 1));
  }
  m.trajectory = {{1000.0, {0.0, 0.0, 0.0}}, {1000.1, {0.04, -0.01, 0.02}}, {1000.2, {0.09, -0.02, -3.1}}};
  return m;
}

std::string write(const std::string& bytes) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/map.wcmap";
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The error of loading `bytes` from a file; fails when it loads.
std::string loadError(const std::string& bytes, std::string* path_out = nullptr) {
  const std::string path = write(bytes);
  if (path_out) *path_out = path;
  try {
    NativeMapFile::load(path);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  ADD_FAILURE() << "loaded";
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST(NativeMapFile, RoundTripsGridTrajectoryAndBackend) {
  const NativeMap m = sample();
  const std::string path = wheelchair_hw::testing::scratchDir() + "/a.wcmap";
  NativeMapFile::save(path, m);
  const NativeMap back = NativeMapFile::load(path);
  EXPECT_EQ(back.backend, m.backend);
  EXPECT_EQ(back.grid.width(), 7);
  EXPECT_EQ(back.grid.height(), 5);
  EXPECT_DOUBLE_EQ(back.grid.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(back.grid.originX(), -1.25);
  EXPECT_DOUBLE_EQ(back.grid.originY(), 2.5);
  EXPECT_EQ(back.grid.cells(), m.grid.cells());
  ASSERT_EQ(back.trajectory.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(back.trajectory[i].stamp, m.trajectory[i].stamp);
    EXPECT_DOUBLE_EQ(back.trajectory[i].pose.x, m.trajectory[i].pose.x);
    EXPECT_DOUBLE_EQ(back.trajectory[i].pose.y, m.trajectory[i].pose.y);
    EXPECT_DOUBLE_EQ(back.trajectory[i].pose.theta, m.trajectory[i].pose.theta);
  }
}

TEST(NativeMapFile, EmptyMapIsRefused) {
  EXPECT_THROW(NativeMapFile::encode(NativeMap()), std::invalid_argument);
}

TEST(NativeMapFile, NoTrajectoryRoundTrips) {
  NativeMap m = sample();
  m.trajectory.clear();
  m.backend.clear();
  const NativeMap back = NativeMapFile::decode(NativeMapFile::encode(m), "mem");
  EXPECT_EQ(back.grid.cells(), m.grid.cells());
  EXPECT_TRUE(back.trajectory.empty());
  EXPECT_TRUE(back.backend.empty());
}

TEST(NativeMapFile, HeaderIsMagicVersionAndSize) {
  const std::string bytes = NativeMapFile::encode(sample());
  ASSERT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("WCSLMAP\0", 8));
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), NativeMapFile::kVersion);  // little-endian
  EXPECT_EQ(bytes[9], 0);
  // 20 header bytes + payload + 4 checksum bytes.
  const std::size_t payload = 4 + 16 + 8 + 24 + 35 + 8 + 3 * 32;
  EXPECT_EQ(bytes.size(), 20 + payload + 4);
  EXPECT_EQ(static_cast<unsigned char>(bytes[12]), payload);
  // The checksum is zlib's CRC-32 ("123456789" -> 0xcbf43926, the standard check value).
  EXPECT_EQ(NativeMapFile::crc32("123456789", 9), 0xcbf43926u);
}

TEST(NativeMapFile, TruncatedFileNamesFileAndOffset) {
  const std::string bytes = NativeMapFile::encode(sample());
  for (std::size_t keep : {std::size_t(0), std::size_t(5), std::size_t(12), std::size_t(19), std::size_t(20),
                           std::size_t(60), bytes.size() - 1}) {
    std::string path;
    const std::string what = loadError(bytes.substr(0, keep), &path);
    EXPECT_TRUE(contains(what, path)) << what;
    EXPECT_TRUE(contains(what, "byte " + std::to_string(keep))) << keep << ": " << what;
    EXPECT_TRUE(contains(what, "truncated")) << what;
  }
}

TEST(NativeMapFile, CorruptByteIsACheckSumError) {
  const std::string good = NativeMapFile::encode(sample());
  // A flipped bit in a cell, in the trajectory, in the checksum itself.
  for (std::size_t at : {std::size_t(70), good.size() - 20, good.size() - 2}) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    const std::string what = loadError(bad);
    EXPECT_TRUE(contains(what, "checksum mismatch")) << what;
    EXPECT_TRUE(contains(what, "byte " + std::to_string(good.size() - 4))) << what;
  }
}

TEST(NativeMapFile, WrongMagicNewerVersionAndTrailingBytes) {
  const std::string good = NativeMapFile::encode(sample());
  std::string other = good;
  other[0] = 'P';
  std::string what = loadError(other);
  EXPECT_TRUE(contains(what, "byte 0")) << what;
  EXPECT_TRUE(contains(what, "magic")) << what;
  EXPECT_TRUE(contains(loadError("P5\n3 3\n255\n"), "magic"));

  std::string newer = good;
  newer[8] = static_cast<char>(NativeMapFile::kVersion + 1);
  what = loadError(newer);
  EXPECT_TRUE(contains(what, "byte 8")) << what;
  EXPECT_TRUE(contains(what, "version 2")) << what;

  what = loadError(good + "xx");
  EXPECT_TRUE(contains(what, "byte " + std::to_string(good.size()))) << what;
}

TEST(NativeMapFile, ValidChecksumOverBadFieldsIsStillRefused) {
  // A writer bug (cell value 101) under a correct checksum: the field is named.
  std::string bytes = NativeMapFile::encode(sample());
  const std::size_t cell0 = 20 + 4 + 16 + 8 + 24;  // name "likelihood_field" is 16 bytes
  bytes[cell0] = 101;
  const std::size_t body = bytes.size() - 4;
  const uint32_t crc = NativeMapFile::crc32(bytes.data(), body);
  for (int i = 0; i < 4; ++i) bytes[body + i] = static_cast<char>((crc >> (8 * i)) & 0xff);
  try {
    NativeMapFile::decode(bytes, "x.wcmap");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "byte " + std::to_string(cell0))) << e.what();
    EXPECT_TRUE(contains(e.what(), "cell value 101")) << e.what();
  }
}

TEST(NativeMapFile, MissingFileIsAConfigError) {
  EXPECT_THROW(NativeMapFile::load("/nonexistent/dir/map.wcmap"), ConfigError);
}
