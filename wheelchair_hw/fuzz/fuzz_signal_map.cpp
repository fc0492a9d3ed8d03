// sources: src/can/signal_map.cpp src/can/can_signal.cpp src/config_reader.cpp
// libs: -lyaml-cpp
// seeds: config/can_signals.yaml
// Fuzzes the signal-map YAML loader (the bytes as YAML text; ConfigError is
// the expected failure) and frame decoding/encoding: with the map that
// loaded, or with a fixed map, the bytes are also decoded as CAN frames and
// the values encoded back; a decode of the re-encoded frame must agree.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/signal_map.h"

using wheelchair_hw::CanFrame;
using wheelchair_hw::ConfigError;
using wheelchair_hw::SignalMap;

namespace {

const SignalMap& fixedMap() {
  static const SignalMap map = SignalMap::parse(
      "signals:\n"
      "  - {name: a, id: 0x181, byte: 0, bytes: 4, signed: true}\n"
      "  - {name: b, id: 0x181, byte: 4, bytes: 2, signed: true, scale: 0.001}\n"
      "  - {name: c, id: 0x181, byte: 6, bit: 3, bits: 9, byte_order: big}\n"
      "  - {name: d, id: 0x182, byte: 0, bytes: 8, byte_order: big}\n"
      "  - {name: e, id: 0x183, byte: 1, bit: 5, bits: 7, signed: true, scale: -2.5, offset: 3}\n",
      "fixed.yaml");
  return map;
}

// Decodes frames cut from the bytes, re-encodes the values and checks the
// raw fields survive the round trip.
void exerciseFrames(const SignalMap& map, const uint8_t* data, size_t size) {
  for (size_t pos = 0; pos + 10 <= size; pos += 10) {
    CanFrame f;
    uint32_t id = 0;
    std::memcpy(&id, data + pos, 2);
    // Half the time aim at an id the map knows.
    if ((data[pos] & 1) && !map.signals().empty()) {
      const auto& s = map.signals()[data[pos + 1] % map.signals().size()];
      f.id = s.id;
      f.extended = s.extended;
    } else {
      f.id = id & 0x7FF;
    }
    f.dlc = data[pos + 2] % 9;
    for (int i = 0; i < 8; ++i) f.data[i] = data[pos + 2 + i % 8];
    std::map<std::string, double> values;
    map.decode(f, values);
    for (const auto& s : map.signals()) {
      int64_t raw = 0;
      if (!s.matches(f) || !s.decodeRaw(f, raw)) continue;
      CanFrame g = f;
      s.encodeRaw(raw, g);
      int64_t again = 0;
      if (!s.decodeRaw(g, again) || again != raw) std::abort();
      if (g != f) std::abort();  // writing back what was read changes nothing
      double v = 0.0;
      if (!s.decode(f, v)) std::abort();
      CanFrame h = f;
      s.encode(v, h);  // must not crash; exactness is not guaranteed for huge values
      if (raw < s.minRaw() && s.is_signed) std::abort();
    }
    if (!values.empty()) {
      try {
        const auto frames = map.encode(values);
        for (const auto& e : frames) {
          if (e.dlc > 8) std::abort();
        }
      } catch (const std::invalid_argument&) {
        std::abort();  // every decoded name is in the map
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const SignalMap map = SignalMap::parse(text, "fuzz.yaml");
    // A loaded map is consistent: fields inside the payload, no overlaps.
    for (size_t i = 0; i < map.signals().size(); ++i) {
      const auto& s = map.signals()[i];
      if (s.bits < 1 || s.bits > 64 || s.byte < 0 || s.byte + s.byteCount() > 8) std::abort();
      for (size_t j = 0; j < i; ++j) {
        const auto& o = map.signals()[j];
        if (o.id == s.id && o.extended == s.extended && (o.occupancy() & s.occupancy())) std::abort();
      }
    }
    exerciseFrames(map, data, size);
  } catch (const ConfigError&) {
    // Expected for most inputs.
  }
  exerciseFrames(fixedMap(), data, size);
  return 0;
}
