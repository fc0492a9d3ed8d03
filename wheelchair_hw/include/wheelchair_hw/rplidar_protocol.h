#pragma once

// The RPLidar serial protocol (Slamtec, "Interface Protocol and Application
// Notes"): request packets, response descriptors and the single answers.
// Pure functions; the scan data streams are decoded by RplidarDecoder.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wheelchair_hw/lidar_driver.h"

namespace wheelchair_hw {

// The formats a scan stream comes in (the response descriptor's data type).
enum class RplidarFormat { kStandard, kExpress, kDense, kUltra };

// A response descriptor: A5 5A, 30-bit length + 2-bit send mode, data type.
struct RplidarDescriptor {
  uint32_t length = 0;
  uint8_t send_mode = 0;  // 0 single answer, 1 a stream of answers
  uint8_t data_type = 0;
};

// One scan mode as GET_LIDAR_CONF reports it.
struct RplidarScanModeInfo {
  uint16_t id = 0;
  double us_per_sample = 0.0;
  double max_distance_m = 0.0;
  uint8_t answer_type = 0;
  std::string name;
};

class RplidarProtocol {
 public:
  static constexpr uint8_t kSync1 = 0xA5;
  static constexpr uint8_t kSync2 = 0x5A;
  static constexpr size_t kDescriptorSize = 7;
  static constexpr size_t kNodeSize = 5;
  static constexpr size_t kExpressCapsuleSize = 84;
  static constexpr size_t kDenseCapsuleSize = 84;
  static constexpr size_t kUltraCapsuleSize = 132;

  // Commands.
  static constexpr uint8_t kStop = 0x25;
  static constexpr uint8_t kReset = 0x40;
  static constexpr uint8_t kScan = 0x20;
  static constexpr uint8_t kForceScan = 0x21;
  static constexpr uint8_t kExpressScan = 0x82;
  static constexpr uint8_t kGetInfo = 0x50;
  static constexpr uint8_t kGetHealth = 0x52;
  static constexpr uint8_t kGetSampleRate = 0x59;
  static constexpr uint8_t kGetLidarConf = 0x84;
  static constexpr uint8_t kMotorSpeedCtrl = 0xA8;
  static constexpr uint8_t kSetMotorPwm = 0xF0;

  // Answer (data) types.
  static constexpr uint8_t kAnsDevInfo = 0x04;
  static constexpr uint8_t kAnsDevHealth = 0x06;
  static constexpr uint8_t kAnsSampleRate = 0x15;
  static constexpr uint8_t kAnsLidarConf = 0x20;
  static constexpr uint8_t kAnsMeasurement = 0x81;
  static constexpr uint8_t kAnsCapsuled = 0x82;
  static constexpr uint8_t kAnsHq = 0x83;
  static constexpr uint8_t kAnsUltraCapsuled = 0x84;
  static constexpr uint8_t kAnsDenseCapsuled = 0x85;

  // GET_LIDAR_CONF entries.
  static constexpr uint32_t kConfScanModeCount = 0x70;
  static constexpr uint32_t kConfUsPerSample = 0x71;
  static constexpr uint32_t kConfMaxDistance = 0x74;
  static constexpr uint32_t kConfAnswerType = 0x75;
  static constexpr uint32_t kConfTypicalMode = 0x7C;
  static constexpr uint32_t kConfModeName = 0x7F;

  // XOR of the bytes.
  static uint8_t checksum(const uint8_t* data, size_t size);

  // A5 cmd, or A5 cmd size payload checksum when there is a payload.
  static std::vector<uint8_t> request(uint8_t cmd, const std::vector<uint8_t>& payload = {});
  static std::vector<uint8_t> stop() { return request(kStop); }
  static std::vector<uint8_t> reset() { return request(kReset); }
  static std::vector<uint8_t> scan() { return request(kScan); }
  static std::vector<uint8_t> getInfo() { return request(kGetInfo); }
  static std::vector<uint8_t> getHealth() { return request(kGetHealth); }
  static std::vector<uint8_t> getSampleRate() { return request(kGetSampleRate); }
  // working_mode 0 is the legacy express scan; others are GET_LIDAR_CONF mode ids.
  static std::vector<uint8_t> expressScan(uint8_t working_mode);
  // `mode` < 0: no mode argument (count and typical mode entries).
  static std::vector<uint8_t> getLidarConf(uint32_t type, int mode = -1);
  static std::vector<uint8_t> setMotorPwm(uint16_t pwm);
  static std::vector<uint8_t> motorSpeedCtrl(uint16_t rpm);

  // Device side (emulators, tests, benchmarks).
  static std::vector<uint8_t> descriptor(uint32_t length, uint8_t send_mode, uint8_t data_type);
  // The descriptor of a scan stream in `format`.
  static RplidarDescriptor scanDescriptor(RplidarFormat format);

  // Parses 7 bytes; false when the sync bytes are wrong.
  static bool parseDescriptor(const uint8_t* data, size_t size, RplidarDescriptor& out);
  // True for a stream descriptor (send mode 1) of a format the decoder knows.
  static bool scanFormat(const RplidarDescriptor& d, RplidarFormat& format);
  // The stream format of a GET_LIDAR_CONF answer type; false when unknown.
  static bool formatForAnswerType(uint8_t answer_type, RplidarFormat& format);

  // Single answers (their payload, after the descriptor).
  static bool parseInfo(const std::vector<uint8_t>& payload, LidarInfo& out);
  static bool parseHealth(const std::vector<uint8_t>& payload, LidarHealth& out);
  // Microseconds per sample in standard and express mode.
  static bool parseSampleRate(const std::vector<uint8_t>& payload, double& standard_us,
                              double& express_us);
  // A GET_LIDAR_CONF answer: echoes `type`, then the value bytes.
  static bool parseConf(const std::vector<uint8_t>& payload, uint32_t type,
                        std::vector<uint8_t>& value);
  // Little-endian unsigned value of up to 4 bytes; false when too short.
  static bool confValue(const std::vector<uint8_t>& value, size_t bytes, uint32_t& out);
  // "A2M8"-style name of the model byte of GET_INFO.
  static std::string modelName(uint8_t model);
};

}  // namespace wheelchair_hw
