// sources: src/can/slcan_parser.cpp src/can/slcan_encoder.cpp
// Fuzzes the SLCAN receive parser with arbitrary bytes in arbitrary chunks;
// every frame it accepts must re-encode and re-parse to the same frame, and
// feeding the bytes in one piece or in chunks must give the same events.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "wheelchair_hw/slcan_encoder.h"
#include "wheelchair_hw/slcan_parser.h"

using wheelchair_hw::CanFrame;
using wheelchair_hw::SlcanEncoder;
using wheelchair_hw::SlcanParser;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  // The first byte picks the chunk size (1..32) for the chunked pass.
  const std::size_t chunk = 1 + (data[0] & 31);
  ++data;
  --size;

  SlcanParser whole, chunked;
  std::vector<SlcanParser::Event> a, b;
  whole.feed(data, size, a);
  for (std::size_t i = 0; i < size; i += chunk) chunked.feed(data + i, std::min(chunk, size - i), b);
  if (a.size() != b.size()) std::abort();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].type != b[i].type) std::abort();
    if (a[i].type != SlcanParser::Event::Type::kFrame) continue;
    if (a[i].frame != b[i].frame) std::abort();
    if (a[i].timestamp_ms != b[i].timestamp_ms) std::abort();
    if (a[i].timestamp_ms < -1 || a[i].timestamp_ms > 0xFFFF) std::abort();
    const CanFrame& f = a[i].frame;
    if (f.dlc > 8) std::abort();
    const std::string text = SlcanEncoder::frame(f);
    if (text.empty() || text.back() != '\r') std::abort();
    CanFrame g;
    if (!SlcanParser::parseFrame(text.data(), text.size() - 1, g) || g != f) std::abort();
  }
  const auto& s = whole.stats();
  if (s.bytes != size) std::abort();
  return 0;
}
