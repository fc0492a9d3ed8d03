#include "wheelchair_hw/slcan_parser.h"

#include <cstring>

namespace wheelchair_hw {
namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool parseHex(const char* s, std::size_t n, uint32_t& out) {
  uint32_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int h = hexValue(s[i]);
    if (h < 0) return false;
    v = (v << 4) | static_cast<uint32_t>(h);
  }
  out = v;
  return true;
}

bool isFrameStart(char c) { return c == 't' || c == 'T' || c == 'r' || c == 'R'; }

}  // namespace

bool SlcanParser::parseFrame(const char* line, std::size_t size, CanFrame& frame, int* timestamp_ms) {
  if (size < 1 || !isFrameStart(line[0])) return false;
  CanFrame f;
  f.extended = line[0] == 'T' || line[0] == 'R';
  f.rtr = line[0] == 'r' || line[0] == 'R';
  const std::size_t id_len = f.extended ? 8 : 3;
  if (size < 1 + id_len + 1) return false;
  uint32_t id = 0;
  if (!parseHex(line + 1, id_len, id)) return false;
  if (id > (f.extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId)) return false;
  f.id = id;
  const int dlc = hexValue(line[1 + id_len]);
  if (dlc < 0 || dlc > 8) return false;
  f.dlc = static_cast<uint8_t>(dlc);
  std::size_t pos = 2 + id_len;
  if (!f.rtr) {
    if (size < pos + 2 * f.dlc) return false;
    for (int i = 0; i < f.dlc; ++i) {
      uint32_t b = 0;
      if (!parseHex(line + pos, 2, b)) return false;
      f.data[i] = static_cast<uint8_t>(b);
      pos += 2;
    }
  }
  // Optional 4-digit timestamp (adapter option Z1): milliseconds, 0..59999.
  int stamp_ms = -1;
  if (size == pos + 4) {
    uint32_t stamp = 0;
    if (!parseHex(line + pos, 4, stamp)) return false;
    stamp_ms = static_cast<int>(stamp);
  } else if (size != pos) {
    return false;
  }
  frame = f;
  if (timestamp_ms) *timestamp_ms = stamp_ms;
  return true;
}

bool SlcanParser::parseLine(const char* line, std::size_t size, Event& event) const {
  const char c = line[0];
  if (isFrameStart(c)) {
    event.type = Event::Type::kFrame;
    return parseFrame(line, size, event.frame, &event.timestamp_ms);
  }
  if ((c == 'z' || c == 'Z') && size == 1) {
    event.type = Event::Type::kTransmitAck;
    return true;
  }
  if (c == 'F' && size == 3) {
    uint32_t flags = 0;
    if (!parseHex(line + 1, 2, flags)) return false;
    event.type = Event::Type::kStatus;
    event.status = static_cast<uint8_t>(flags);
    return true;
  }
  if ((c == 'V' || c == 'v' || c == 'N') && size >= 2 && size <= 16) {
    for (std::size_t i = 1; i < size; ++i) {
      if (line[i] < 0x20 || line[i] > 0x7e) return false;
    }
    event.type = Event::Type::kInfo;
    event.text.assign(line, size);
    return true;
  }
  return false;
}

void SlcanParser::finishLine(std::vector<Event>& out) {
  if (line_.empty()) {
    if (!overflow_) {
      Event e;
      e.type = Event::Type::kAck;
      ++stats_.acks;
      out.push_back(e);
    }
    overflow_ = false;
    return;
  }
  overflow_ = false;
  Event e;
  if (parseLine(line_.data(), line_.size(), e)) {
    if (e.type == Event::Type::kFrame) ++stats_.frames;
    if (e.type == Event::Type::kTransmitAck) ++stats_.acks;
    out.push_back(std::move(e));
    line_.clear();
    return;
  }
  // Garbage: count it, and recover a frame that starts later on the line.
  ++stats_.errors;
  for (std::size_t i = 1; i < line_.size(); ++i) {
    if (!isFrameStart(line_[i])) continue;
    Event f;
    f.type = Event::Type::kFrame;
    if (parseFrame(line_.data() + i, line_.size() - i, f.frame, &f.timestamp_ms)) {
      ++stats_.frames;
      out.push_back(f);
      break;
    }
  }
  line_.clear();
}

void SlcanParser::feed(const uint8_t* data, std::size_t size, std::vector<Event>& out) {
  stats_.bytes += size;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\r') {
      finishLine(out);
    } else if (c == '\a') {
      if (!line_.empty()) ++stats_.errors;
      line_.clear();
      overflow_ = false;
      Event e;
      e.type = Event::Type::kNack;
      ++stats_.nacks;
      out.push_back(e);
    } else if (c == '\n' && line_.empty()) {
      // Some adapters end lines with \r\n: the \n is ignored.
    } else {
      line_.push_back(c);
      if (line_.size() > kMaxLine) {
        // Too long for any reply: keep only from the next frame start on.
        ++stats_.errors;
        std::size_t j = 1;
        while (j < line_.size() && !isFrameStart(line_[j])) ++j;
        line_.erase(0, j);
        overflow_ = line_.empty();
      }
    }
  }
}

void SlcanParser::reset() {
  line_.clear();
  overflow_ = false;
}

}  // namespace wheelchair_hw
