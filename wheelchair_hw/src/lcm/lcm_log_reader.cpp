#include "wheelchair_hw/lcm_log_reader.h"

#include <lcm/eventlog.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace wheelchair_hw {
namespace {

uint64_t be(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

std::string hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

}  // namespace

LcmLogReader::LcmLogReader(const std::string& path) : path_(path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw LcmLogError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw LcmLogError(path, 0, "not a regular file");
  size_ = static_cast<uint64_t>(st.st_size);
  errno = 0;
  log_ = lcm_eventlog_create(path.c_str(), "r");
  if (!log_) throw LcmLogError(path, 0, std::string("cannot open: ") + std::strerror(errno));
}

LcmLogReader::~LcmLogReader() {
  if (log_) lcm_eventlog_destroy(log_);
}

bool LcmLogReader::next(LcmLogEvent& event) {
  FILE* f = log_->f;
  if (offset_ >= size_) return false;
  // Check the header where lcm_eventlog would look, then let it read.
  if (fseeko(f, static_cast<off_t>(offset_), SEEK_SET) != 0) {
    throw LcmLogError(path_, offset_, std::string("seek error: ") + std::strerror(errno));
  }
  uint8_t h[kHeaderSize];
  const size_t got = std::fread(h, 1, kHeaderSize, f);
  if (got < 4) throw LcmLogError(path_, offset_, "truncated event header (" + std::to_string(got) + " of 28 bytes)");
  const uint32_t magic = static_cast<uint32_t>(be(h, 4));
  if (magic != kMagic) {
    throw LcmLogError(path_, offset_, "no event here (magic " + hex32(magic) + ", expected " + hex32(kMagic) +
                                          (events_ == 0 ? "): not an LCM log" : "): corrupt log"));
  }
  if (got < kHeaderSize) {
    throw LcmLogError(path_, offset_, "truncated event header (" + std::to_string(got) + " of 28 bytes)");
  }
  const int32_t channellen = static_cast<int32_t>(be(h + 20, 4));
  const int32_t datalen = static_cast<int32_t>(be(h + 24, 4));
  if (channellen <= 0 || channellen >= kMaxChannel) {
    throw LcmLogError(path_, offset_ + 20, "impossible channel length " + std::to_string(channellen));
  }
  if (datalen < 0) throw LcmLogError(path_, offset_ + 24, "impossible data length " + std::to_string(datalen));
  const uint64_t end = offset_ + kHeaderSize + static_cast<uint64_t>(channellen) + static_cast<uint64_t>(datalen);
  if (end > size_) {
    throw LcmLogError(path_, offset_, "truncated event: needs " + std::to_string(end - offset_) + " bytes, the file has " +
                                          std::to_string(size_ - offset_) + " left");
  }
  // lcm_eventlog rejects an event followed by 4+ bytes that are not a magic.
  if (size_ - end >= 4) {
    uint8_t m[4];
    if (fseeko(f, static_cast<off_t>(end), SEEK_SET) != 0 || std::fread(m, 1, 4, f) != 4) {
      throw LcmLogError(path_, end, std::string("read error: ") + std::strerror(errno));
    }
    const uint32_t next_magic = static_cast<uint32_t>(be(m, 4));
    if (next_magic != kMagic) {
      throw LcmLogError(path_, end, "no event here (magic " + hex32(next_magic) + ", expected " + hex32(kMagic) +
                                        "): corrupt log after event " + std::to_string(events_));
    }
  }
  if (fseeko(f, static_cast<off_t>(offset_), SEEK_SET) != 0) {
    throw LcmLogError(path_, offset_, std::string("seek error: ") + std::strerror(errno));
  }
  std::unique_ptr<lcm_eventlog_event_t, void (*)(lcm_eventlog_event_t*)> ev(lcm_eventlog_read_next_event(log_),
                                                                             lcm_eventlog_free_event);
  if (!ev) throw LcmLogError(path_, offset_, "lcm_eventlog could not read the event");
  event.eventnum = ev->eventnum;
  event.timestamp_us = ev->timestamp;
  event.channel.assign(ev->channel, static_cast<size_t>(ev->channellen));
  const uint8_t* d = static_cast<const uint8_t*>(ev->data);
  event.data.assign(d, d + ev->datalen);
  event.offset = offset_;
  offset_ = end;
  ++events_;
  return true;
}

}  // namespace wheelchair_hw
