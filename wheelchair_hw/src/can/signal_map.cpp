#include "wheelchair_hw/signal_map.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "wheelchair_hw/config_reader.h"

namespace wheelchair_hw {
namespace {

std::string hexId(uint32_t id) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%X", id);
  return text;
}

// A required non-negative integer.
int needInteger(const ConfigReader& r, const std::string& key, int lo, int hi) {
  if (!r.has(key)) r.fail(key, "missing required key");
  const int v = r.integer(key, 0);
  if (v < lo || v > hi) r.fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
  return v;
}

CanSignal readSignal(const ConfigReader& r) {
  r.allowOnly({"name", "id", "extended", "byte", "bytes", "bits", "bit", "byte_order", "signed", "scale",
               "offset", "unit", "comment"});
  CanSignal s;
  s.name = r.text("name");
  if (s.name.empty()) r.fail("name", "must not be empty");
  s.extended = r.boolean("extended", false);
  if (!r.has("id")) r.fail("id", "missing required key");
  const int id = r.integer("id", 0);
  const uint32_t max_id = s.extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId;
  if (id < 0 || static_cast<uint32_t>(id) > max_id) {
    r.fail("id", hexId(static_cast<uint32_t>(id)) + " out of range for a " +
                     (s.extended ? "29-bit extended" : "11-bit standard (set extended: true?)") + " id");
  }
  s.id = static_cast<uint32_t>(id);
  s.byte = needInteger(r, "byte", 0, 7);
  const bool has_bytes = r.has("bytes"), has_bits = r.has("bits");
  if (has_bytes == has_bits) r.fail(has_bytes ? "bits" : "bytes", "give exactly one of bytes (1..8) or bits (1..64)");
  s.bit = r.has("bit") ? needInteger(r, "bit", 0, 7) : 0;
  std::string size_key = has_bytes ? "bytes" : "bits";
  s.bits = has_bytes ? 8 * needInteger(r, "bytes", 1, 8) : needInteger(r, "bits", 1, 64);
  if (s.bit + s.bits > 64 || s.byte + s.byteCount() > 8) {
    r.fail(size_key, "field (byte " + std::to_string(s.byte) + ", bit " + std::to_string(s.bit) + ", " +
                         std::to_string(s.bits) + " bits) ends beyond the 8-byte payload");
  }
  const std::string order = r.text("byte_order", "little");
  if (order == "little" || order == "intel") {
    s.big_endian = false;
  } else if (order == "big" || order == "motorola") {
    s.big_endian = true;
  } else {
    r.fail("byte_order", "expected little or big, got '" + order + "'");
  }
  s.is_signed = r.boolean("signed", false);
  s.scale = r.number("scale", 1.0);
  if (s.scale == 0.0) r.fail("scale", "must not be 0");
  s.offset = r.number("offset", 0.0);
  s.unit = r.text("unit", "");
  r.text("comment", "");
  return s;
}

}  // namespace

SignalMap SignalMap::load(const std::string& file) { return parse(ConfigReader::readText(file), file); }

SignalMap SignalMap::parse(const std::string& yaml_text, const std::string& file) {
  SignalMap map;
  try {
    const ConfigReader top(file, ConfigReader::parse(yaml_text, file));
    top.allowOnly({"version", "signals"});
    const int version = top.integer("version", 1);
    if (version != 1) top.fail("version", "unsupported version " + std::to_string(version) + " (expected 1)");
    const std::vector<ConfigReader> list = top.list("signals");
    if (list.empty()) top.fail("signals", "expected at least one signal");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const CanSignal s = readSignal(list[i]);
      for (std::size_t j = 0; j < map.signals_.size(); ++j) {
        const CanSignal& o = map.signals_[j];
        const std::string other = "signals[" + std::to_string(j) + "] '" + o.name + "'";
        if (o.name == s.name) list[i].fail("name", "duplicate of " + other);
        if (o.id == s.id && o.extended == s.extended && (o.occupancy() & s.occupancy()) != 0) {
          list[i].fail(list[i].has("bytes") ? "bytes" : "bits",
                       "overlaps " + other + " in frame " + hexId(s.id));
        }
      }
      map.signals_.push_back(s);
    }
  } catch (const YAML::Exception& e) {
    // yaml-cpp conversions ConfigReader did not catch (odd keys, ...).
    throw ConfigError(file, "", std::string("YAML error: ") + e.what());
  }
  return map;
}

const CanSignal* SignalMap::find(const std::string& name) const {
  for (const auto& s : signals_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::size_t SignalMap::decode(const CanFrame& frame, std::map<std::string, double>& values) const {
  std::size_t n = 0;
  for (const auto& s : signals_) {
    double v = 0.0;
    if (s.matches(frame) && s.decode(frame, v)) {
      values[s.name] = v;
      ++n;
    }
  }
  return n;
}

int SignalMap::frameLength(uint32_t id, bool extended) const {
  int len = 0;
  for (const auto& s : signals_) {
    if (s.id == id && s.extended == extended) len = std::max(len, s.byte + s.byteCount());
  }
  return len;
}

std::vector<CanFrame> SignalMap::encode(const std::map<std::string, double>& values) const {
  std::vector<CanFrame> frames;
  for (const auto& item : values) {
    const CanSignal* s = find(item.first);
    if (!s) throw std::invalid_argument("SignalMap: no signal named '" + item.first + "'");
    CanFrame* frame = nullptr;
    for (auto& f : frames) {
      if (f.id == s->id && f.extended == s->extended) frame = &f;
    }
    if (!frame) {
      CanFrame f;
      f.id = s->id;
      f.extended = s->extended;
      f.dlc = static_cast<uint8_t>(frameLength(s->id, s->extended));
      frames.push_back(f);
      frame = &frames.back();
    }
    s->encode(item.second, *frame);
  }
  return frames;
}

}  // namespace wheelchair_hw
