#include "wheelchair_hw/lcm_log_writer.h"

#include <lcm/eventlog.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace wheelchair_hw {

LcmLogWriter::LcmLogWriter(const std::string& path) : path_(path) {
  errno = 0;
  log_ = lcm_eventlog_create(path.c_str(), "w");
  if (!log_) {
    throw std::runtime_error("LCM log " + path + ": cannot create (" +
                             (errno ? std::strerror(errno) : "unknown error") + ")");
  }
}

LcmLogWriter::~LcmLogWriter() { close(); }

void LcmLogWriter::write(const std::string& channel, int64_t timestamp_us, const uint8_t* data,
                         size_t size) {
  if (!log_) throw std::runtime_error("LCM log " + path_ + ": write after close");
  if (channel.empty() || channel.size() >= 1000) {
    throw std::runtime_error("LCM log " + path_ + ": channel name must be 1..999 bytes, got " +
                             std::to_string(channel.size()));
  }
  if (size > 0x7FFFFFFFu) throw std::runtime_error("LCM log " + path_ + ": event larger than 2 GiB");
  lcm_eventlog_event_t ev{};
  ev.timestamp = timestamp_us;
  ev.channellen = static_cast<int32_t>(channel.size());
  ev.datalen = static_cast<int32_t>(size);
  ev.channel = const_cast<char*>(channel.c_str());
  ev.data = const_cast<uint8_t*>(data);
  if (lcm_eventlog_write_event(log_, &ev) != 0) {
    throw std::runtime_error("LCM log " + path_ + ": cannot write event " + std::to_string(events_) + " (" +
                             std::strerror(errno) + ")");
  }
  ++events_;
}

void LcmLogWriter::write(const LcmLogEvent& event) {
  write(event.channel, event.timestamp_us, event.data.data(), event.data.size());
}

void LcmLogWriter::close() {
  if (log_) {
    lcm_eventlog_destroy(log_);
    log_ = nullptr;
  }
}

}  // namespace wheelchair_hw
