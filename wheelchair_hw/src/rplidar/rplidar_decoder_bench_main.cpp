// rplidar_decoder_bench: decodes a long synthetic stream of each scan format
// (A3-like: 1600 samples per revolution) into Scans and prints one JSON line:
// samples per second per format, the ratio to the A3's 16 kHz, and the
// latency from the last byte of the packet that completes a revolution to
// its Scan being ready (median, microseconds).
//
// Usage: rplidar_decoder_bench [revolutions]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/rplidar_decoder.h"
#include "wheelchair_hw/rplidar_scan_builder.h"
#include "wheelchair_hw/rplidar_stream_encoder.h"

using namespace wheelchair_hw;
using Clock = std::chrono::steady_clock;

namespace {

struct Result {
  double samples_per_s = 0.0;
  double latency_us = 0.0;
  uint64_t revolutions = 0;
};

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

Result run(RplidarFormat format, int revolutions) {
  constexpr int kSamplesPerRevolution = 1600;
  const std::vector<uint8_t> stream =
      RplidarStreamEncoder::synthetic(format, revolutions, kSamplesPerRevolution, true);
  RplidarScanBuilder::Options bo;
  bo.mount.fov = 2.0 * M_PI;
  bo.mount.beams = 1600;
  const RplidarScanBuilder builder(bo);
  Result r;

  // Throughput: 4 KiB reads, decode and build every Scan.
  {
    RplidarDecoder decoder(RplidarDecoder::Options{format, true});
    std::vector<RplidarRevolution> revs;
    Scan scan;
    const auto t0 = Clock::now();
    for (size_t at = 0; at < stream.size(); at += 4096) {
      const size_t n = std::min<size_t>(4096, stream.size() - at);
      decoder.feed(stream.data() + at, n, 0.0, revs);
      for (const RplidarRevolution& rev : revs) builder.build(rev, 0.1, scan);
      revs.clear();
    }
    const double dt = seconds(t0, Clock::now());
    r.samples_per_s = decoder.stats().samples / std::max(dt, 1e-9);
    r.revolutions = decoder.stats().revolutions;
  }

  // Latency: one packet per read, as a serial port delivers them; time the
  // read that completes a revolution until its Scan is built.
  {
    RplidarDecoder decoder(RplidarDecoder::Options{format, true});
    const size_t packet = static_cast<size_t>(RplidarProtocol::scanDescriptor(format).length);
    std::vector<RplidarRevolution> revs;
    std::vector<double> latencies;
    Scan scan;
    decoder.feed(stream.data(), RplidarProtocol::kDescriptorSize, 0.0, revs);
    for (size_t at = RplidarProtocol::kDescriptorSize; at < stream.size(); at += packet) {
      const size_t n = std::min(packet, stream.size() - at);
      const auto t0 = Clock::now();
      decoder.feed(stream.data() + at, n, 0.0, revs);
      if (revs.empty()) continue;
      for (const RplidarRevolution& rev : revs) builder.build(rev, 0.1, scan);
      latencies.push_back(seconds(t0, Clock::now()) * 1e6);
      revs.clear();
    }
    if (!latencies.empty()) {
      std::nth_element(latencies.begin(), latencies.begin() + latencies.size() / 2, latencies.end());
      r.latency_us = latencies[latencies.size() / 2];
    }
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int revolutions = argc > 1 ? std::max(10, std::atoi(argv[1])) : 300;
  const std::pair<const char*, RplidarFormat> formats[] = {
      {"standard", RplidarFormat::kStandard},
      {"express", RplidarFormat::kExpress},
      {"dense", RplidarFormat::kDense},
      {"ultra", RplidarFormat::kUltra}};
  JsonObject rate, ratio, latency;
  double min_ratio = 1e300, max_latency = 0.0;
  for (const auto& f : formats) {
    const Result r = run(f.second, revolutions);
    rate.add(f.first, r.samples_per_s, "%.0f");
    ratio.add(f.first, r.samples_per_s / 16000.0, "%.1f");
    latency.add(f.first, r.latency_us, "%.1f");
    min_ratio = std::min(min_ratio, r.samples_per_s / 16000.0);
    max_latency = std::max(max_latency, r.latency_us);
  }
  JsonObject out;
  out.add("bench", "rplidar_decoder")
      .add("revolutions", revolutions)
      .add("samples_per_revolution", 1600)
      .addRaw("samples_per_s", rate.str())
      .addRaw("ratio_to_a3_16khz", ratio.str())
      .add("min_ratio", min_ratio, "%.1f")
      .add("goal_ratio", 100)
      .addRaw("latency_us_median", latency.str())
      .add("max_latency_us", max_latency, "%.1f")
      .add("goal_latency_us", 2000)
      .add("pass", min_ratio >= 100.0 && max_latency <= 2000.0);
  std::printf("%s\n", out.str().c_str());
  return 0;
}
