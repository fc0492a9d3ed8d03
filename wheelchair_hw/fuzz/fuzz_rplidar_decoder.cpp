// sources: src/rplidar/rplidar_decoder.cpp src/rplidar/rplidar_protocol.cpp src/rplidar/rplidar_scan_builder.cpp
// libFuzzer target: arbitrary bytes through RplidarDecoder in every format
// (and behind a descriptor search), chunked as the input says, each
// revolution built into a Scan. Build:
//   clang++-14 -fsanitize=fuzzer,address -std=c++17 -Iinclude fuzz/fuzz_rplidar_decoder.cpp <sources>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "wheelchair_hw/rplidar_decoder.h"
#include "wheelchair_hw/rplidar_scan_builder.h"

using namespace wheelchair_hw;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  // Byte 0: the format (bits 0-1), descriptor search (bit 2), chunk size (bits 3-7).
  const uint8_t ctl = data[0];
  const size_t chunk = 1 + (ctl >> 3) * 9;
  RplidarDecoder::Options o;
  o.format = static_cast<RplidarFormat>(ctl & 3);
  o.expect_descriptor = ctl & 4;
  o.max_samples = 4000;
  RplidarDecoder decoder(o);

  RplidarScanBuilder::Options bo;
  bo.mount.beams = 1 + data[1] % 720;
  bo.mount.fov = (data[1] & 1) ? 2.0 * M_PI : M_PI;
  const RplidarScanBuilder builder(bo);

  std::vector<RplidarRevolution> revs;
  Scan scan;
  for (size_t at = 2; at < size; at += chunk) {
    const size_t n = size - at < chunk ? size - at : chunk;
    decoder.feed(data + at, n, static_cast<double>(at), revs);
    for (const RplidarRevolution& rev : revs) {
      for (const RplidarSample& s : rev.samples)
        if (!(s.angle_deg >= 0.0f && s.angle_deg < 360.0f) || !(s.distance_mm >= 0.0f)) std::abort();
      builder.build(rev, 0.1, scan);
      if (scan.ranges.size() != static_cast<size_t>(bo.mount.beams)) std::abort();
    }
    revs.clear();
  }
  const RplidarDecoder::Stats& st = decoder.stats();
  if (st.bytes != size - 2) std::abort();
  return 0;
}
