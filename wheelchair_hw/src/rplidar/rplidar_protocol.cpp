#include "wheelchair_hw/rplidar_protocol.h"

#include <cstdio>

namespace wheelchair_hw {

uint8_t RplidarProtocol::checksum(const uint8_t* data, size_t size) {
  uint8_t c = 0;
  for (size_t i = 0; i < size; ++i) c ^= data[i];
  return c;
}

std::vector<uint8_t> RplidarProtocol::request(uint8_t cmd, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out{kSync1, cmd};
  if (payload.empty()) return out;
  out.push_back(static_cast<uint8_t>(payload.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  out.push_back(checksum(out.data(), out.size()));
  return out;
}

std::vector<uint8_t> RplidarProtocol::expressScan(uint8_t working_mode) {
  // working_mode, then 4 reserved bytes (working flags, parameter).
  return request(kExpressScan, {working_mode, 0, 0, 0, 0});
}

std::vector<uint8_t> RplidarProtocol::getLidarConf(uint32_t type, int mode) {
  std::vector<uint8_t> p{static_cast<uint8_t>(type), static_cast<uint8_t>(type >> 8),
                         static_cast<uint8_t>(type >> 16), static_cast<uint8_t>(type >> 24)};
  if (mode >= 0) {
    p.push_back(static_cast<uint8_t>(mode));
    p.push_back(static_cast<uint8_t>(mode >> 8));
  }
  return request(kGetLidarConf, p);
}

std::vector<uint8_t> RplidarProtocol::setMotorPwm(uint16_t pwm) {
  return request(kSetMotorPwm, {static_cast<uint8_t>(pwm), static_cast<uint8_t>(pwm >> 8)});
}

std::vector<uint8_t> RplidarProtocol::motorSpeedCtrl(uint16_t rpm) {
  return request(kMotorSpeedCtrl, {static_cast<uint8_t>(rpm), static_cast<uint8_t>(rpm >> 8)});
}

std::vector<uint8_t> RplidarProtocol::descriptor(uint32_t length, uint8_t send_mode,
                                                 uint8_t data_type) {
  const uint32_t word = (length & 0x3FFFFFFFu) | (static_cast<uint32_t>(send_mode & 3u) << 30);
  return {kSync1,
          kSync2,
          static_cast<uint8_t>(word),
          static_cast<uint8_t>(word >> 8),
          static_cast<uint8_t>(word >> 16),
          static_cast<uint8_t>(word >> 24),
          data_type};
}

RplidarDescriptor RplidarProtocol::scanDescriptor(RplidarFormat format) {
  RplidarDescriptor d;
  d.send_mode = 1;
  switch (format) {
    case RplidarFormat::kStandard: d.length = kNodeSize; d.data_type = kAnsMeasurement; break;
    case RplidarFormat::kExpress: d.length = kExpressCapsuleSize; d.data_type = kAnsCapsuled; break;
    case RplidarFormat::kDense: d.length = kDenseCapsuleSize; d.data_type = kAnsDenseCapsuled; break;
    case RplidarFormat::kUltra: d.length = kUltraCapsuleSize; d.data_type = kAnsUltraCapsuled; break;
  }
  return d;
}

bool RplidarProtocol::parseDescriptor(const uint8_t* data, size_t size, RplidarDescriptor& out) {
  if (size < kDescriptorSize || data[0] != kSync1 || data[1] != kSync2) return false;
  const uint32_t word = static_cast<uint32_t>(data[2]) | static_cast<uint32_t>(data[3]) << 8 |
                        static_cast<uint32_t>(data[4]) << 16 | static_cast<uint32_t>(data[5]) << 24;
  out.length = word & 0x3FFFFFFFu;
  out.send_mode = static_cast<uint8_t>(word >> 30);
  out.data_type = data[6];
  return true;
}

bool RplidarProtocol::scanFormat(const RplidarDescriptor& d, RplidarFormat& format) {
  if (d.send_mode != 1) return false;
  for (RplidarFormat f : {RplidarFormat::kStandard, RplidarFormat::kExpress, RplidarFormat::kDense,
                          RplidarFormat::kUltra}) {
    const RplidarDescriptor e = scanDescriptor(f);
    if (d.data_type == e.data_type && d.length == e.length) {
      format = f;
      return true;
    }
  }
  return false;
}

bool RplidarProtocol::formatForAnswerType(uint8_t answer_type, RplidarFormat& format) {
  switch (answer_type) {
    case kAnsMeasurement: format = RplidarFormat::kStandard; return true;
    case kAnsCapsuled: format = RplidarFormat::kExpress; return true;
    // The protocol document lists 0x83 for the ultra capsuled modes of
    // GET_LIDAR_CONF; the stream itself is announced as 0x84.
    case kAnsHq:
    case kAnsUltraCapsuled: format = RplidarFormat::kUltra; return true;
    case kAnsDenseCapsuled: format = RplidarFormat::kDense; return true;
    default: return false;
  }
}

bool RplidarProtocol::parseInfo(const std::vector<uint8_t>& p, LidarInfo& out) {
  if (p.size() < 20) return false;
  out.model = modelName(p[0]);
  out.firmware = std::to_string(p[2]) + "." + (p[1] < 10 ? "0" : "") + std::to_string(p[1]);
  out.hardware = std::to_string(p[3]);
  out.serial_number.clear();
  char hex[3];
  for (size_t i = 4; i < 20; ++i) {
    std::snprintf(hex, sizeof hex, "%02X", p[i]);
    out.serial_number += hex;
  }
  return true;
}

bool RplidarProtocol::parseHealth(const std::vector<uint8_t>& p, LidarHealth& out) {
  if (p.size() < 3) return false;
  switch (p[0]) {
    case 0: out.status = LidarHealth::Status::kGood; break;
    case 1: out.status = LidarHealth::Status::kWarning; break;
    default: out.status = LidarHealth::Status::kError; break;
  }
  out.error_code = p[1] | (p[2] << 8);
  return true;
}

bool RplidarProtocol::parseSampleRate(const std::vector<uint8_t>& p, double& standard_us,
                                      double& express_us) {
  if (p.size() < 4) return false;
  standard_us = p[0] | (p[1] << 8);
  express_us = p[2] | (p[3] << 8);
  return true;
}

bool RplidarProtocol::parseConf(const std::vector<uint8_t>& p, uint32_t type,
                                std::vector<uint8_t>& value) {
  uint32_t echoed = 0;
  if (!confValue(p, 4, echoed) || echoed != type) return false;
  value.assign(p.begin() + 4, p.end());
  return true;
}

bool RplidarProtocol::confValue(const std::vector<uint8_t>& v, size_t bytes, uint32_t& out) {
  if (bytes > 4 || v.size() < bytes) return false;
  out = 0;
  for (size_t i = 0; i < bytes; ++i) out |= static_cast<uint32_t>(v[i]) << (8 * i);
  return true;
}

std::string RplidarProtocol::modelName(uint8_t model) {
  const int major = model >> 4, minor = model & 0xF;
  if (major >= 1 && major <= 3) return "A" + std::to_string(major) + "M" + std::to_string(minor);
  if (major >= 6 && major <= 9) return "S" + std::to_string(major - 5) + "M" + std::to_string(minor);
  char buf[16];
  std::snprintf(buf, sizeof buf, "model 0x%02X", model);
  return buf;
}

}  // namespace wheelchair_hw
