#include "wheelchair_hw/slcan_encoder.h"

namespace wheelchair_hw {
namespace {

void appendHex(std::string& s, uint32_t value, int digits) {
  static const char kHex[] = "0123456789ABCDEF";
  for (int i = digits - 1; i >= 0; --i) s.push_back(kHex[(value >> (4 * i)) & 0xF]);
}

}  // namespace

std::string SlcanEncoder::frame(const CanFrame& f) {
  if (f.error || f.dlc > 8) return "";
  if (f.id > (f.extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId)) return "";
  std::string s;
  s.reserve(32);
  s.push_back(f.extended ? (f.rtr ? 'R' : 'T') : (f.rtr ? 'r' : 't'));
  appendHex(s, f.id, f.extended ? 8 : 3);
  appendHex(s, f.dlc, 1);
  if (!f.rtr) {
    for (int i = 0; i < f.dlc; ++i) appendHex(s, f.data[i], 2);
  }
  s.push_back('\r');
  return s;
}

std::string SlcanEncoder::bitrate(int bps) {
  static const int kRates[] = {10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};
  for (int i = 0; i < 9; ++i) {
    if (kRates[i] == bps) return "S" + std::to_string(i) + "\r";
  }
  return "";
}

}  // namespace wheelchair_hw
