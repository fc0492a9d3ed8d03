#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wheelchair_hw/slcan_encoder.h"
#include "wheelchair_hw/slcan_parser.h"
#include "wheelchair_hw/slcan_transport.h"

using wheelchair_hw::CanFrame;
using wheelchair_hw::SlcanEncoder;
using wheelchair_hw::SlcanParser;
using wheelchair_hw::SlcanTransport;
using wheelchair_hw::steadySeconds;
using Type = SlcanParser::Event::Type;

namespace {

std::vector<SlcanParser::Event> parseAll(SlcanParser& p, const std::string& s) {
  std::vector<SlcanParser::Event> out;
  p.feed(reinterpret_cast<const uint8_t*>(s.data()), s.size(), out);
  return out;
}

CanFrame frame(uint32_t id, bool ext, std::vector<uint8_t> bytes, bool rtr = false) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  f.rtr = rtr;
  f.dlc = static_cast<uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

// The adapter end of a pseudo-terminal: answers each \r-terminated line with
// what `reply` returns; `extra` is written out as is (unsolicited frames).
class PtyAdapter {
 public:
  explicit PtyAdapter(std::function<std::string(const std::string&)> reply) : reply_(std::move(reply)) {
    if (openpty(&master_, &slave_, nullptr, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    thread_ = std::thread([this] { run(); });
  }
  ~PtyAdapter() {
    stop_ = true;
    thread_.join();
    ::close(master_);
    if (slave_ >= 0) ::close(slave_);
  }
  int takeSlave() {
    const int fd = slave_;
    slave_ = -1;
    return fd;
  }
  void write(const std::string& s) { ASSERT_EQ(::write(master_, s.data(), s.size()), (ssize_t)s.size()); }
  std::vector<std::string> lines() {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }

 private:
  void run() {
    std::string line;
    while (!stop_) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0 || !(p.revents & POLLIN)) continue;
      char buf[256];
      const ssize_t n = ::read(master_, buf, sizeof(buf));
      if (n <= 0) continue;
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] != '\r') {
          line.push_back(buf[i]);
          continue;
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          lines_.push_back(line);
        }
        const std::string answer = reply_(line);
        if (!answer.empty()) (void)!::write(master_, answer.data(), answer.size());
        line.clear();
      }
    }
  }
  std::function<std::string(const std::string&)> reply_;
  int master_ = -1, slave_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> lines_;
};

}  // namespace

TEST(SlcanEncoder, EncodesStandardExtendedAndRtr) {
  EXPECT_EQ(SlcanEncoder::frame(frame(0x123, false, {0x11, 0x22, 0xAB})), "t123311" "22AB\r");
  EXPECT_EQ(SlcanEncoder::frame(frame(0x1ABCDEF0, true, {0x01})), "T1ABCDEF0101\r");
  EXPECT_EQ(SlcanEncoder::frame(frame(0x7FF, false, {})), "t7FF0\r");
  CanFrame r = frame(0x100, false, {});
  r.rtr = true;
  r.dlc = 4;
  EXPECT_EQ(SlcanEncoder::frame(r), "r1004\r");
  r.extended = true;
  EXPECT_EQ(SlcanEncoder::frame(r), "R000001004\r");
  EXPECT_EQ(SlcanEncoder::frame(frame(0x800, false, {})), "");  // not an 11-bit id
  EXPECT_EQ(SlcanEncoder::bitrate(500000), "S6\r");
  EXPECT_EQ(SlcanEncoder::bitrate(1000000), "S8\r");
  EXPECT_EQ(SlcanEncoder::bitrate(10000), "S0\r");
  EXPECT_EQ(SlcanEncoder::bitrate(33333), "");
}

TEST(SlcanParser, ParsesFramesAckNackAndTimestamps) {
  SlcanParser p;
  const auto ev = parseAll(p, "t1812AABB\rT1ABCDEF08" "0102030405060708\rr1230\rR000000013\r\r\az\rt0011FF1234\rF24\rV1013\r");
  ASSERT_EQ(ev.size(), 10u);
  EXPECT_EQ(ev[0].type, Type::kFrame);
  EXPECT_EQ(ev[0].frame, frame(0x181, false, {0xAA, 0xBB}));
  EXPECT_EQ(ev[1].frame, frame(0x1ABCDEF0, true, {1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_TRUE(ev[2].frame.rtr);
  EXPECT_EQ(ev[2].frame.id, 0x123u);
  EXPECT_TRUE(ev[3].frame.rtr);
  EXPECT_TRUE(ev[3].frame.extended);
  EXPECT_EQ(ev[3].frame.dlc, 3);
  EXPECT_EQ(ev[4].type, Type::kAck);
  EXPECT_EQ(ev[5].type, Type::kNack);
  EXPECT_EQ(ev[6].type, Type::kTransmitAck);
  EXPECT_EQ(ev[7].frame, frame(0x001, false, {0xFF}));  // with timestamp 1234
  EXPECT_EQ(ev[8].type, Type::kStatus);
  EXPECT_EQ(ev[8].status, 0x24);
  EXPECT_EQ(ev[9].type, Type::kInfo);
  EXPECT_EQ(ev[9].text, "V1013");
  EXPECT_EQ(p.stats().frames, 5u);
  EXPECT_EQ(p.stats().acks, 2u);
  EXPECT_EQ(p.stats().nacks, 1u);
  EXPECT_EQ(p.stats().errors, 0u);
}

TEST(SlcanParser, ByteByByteEqualsAllAtOnce) {
  const std::string s = "t1812AABB\rT1ABCDEF0100\r\r";
  SlcanParser p;
  std::vector<SlcanParser::Event> out;
  for (char c : s) {
    const uint8_t b = static_cast<uint8_t>(c);
    p.feed(&b, 1, out);
  }
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].frame, frame(0x1ABCDEF0, true, {0}));
  EXPECT_EQ(out[2].type, Type::kAck);
}

TEST(SlcanParser, ResynchronisesOnGarbage) {
  SlcanParser p;
  std::string s = "xx\x01garbage";
  s += "t1811AA\r";               // frame after garbage on the same line
  s += "t18";                     // truncated frame ...
  s += "\rt1822BBCC\r";           // ... then a good one
  s += "t12G1AA\rt1819" "001122334455667788\r";  // bad hex, dlc 9
  s += std::string(100, 'q');     // a long run with no terminator
  s += "t1830\r";
  const auto ev = parseAll(p, s);
  std::vector<CanFrame> frames;
  for (const auto& e : ev) {
    if (e.type == Type::kFrame) frames.push_back(e.frame);
  }
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0], frame(0x181, false, {0xAA}));
  EXPECT_EQ(frames[1], frame(0x182, false, {0xBB, 0xCC}));
  EXPECT_EQ(frames[2], frame(0x183, false, {}));
  EXPECT_GE(p.stats().errors, 5u);
  EXPECT_EQ(p.stats().acks, 0u);  // no line was empty
}

TEST(SlcanParser, RejectsMalformedFrames) {
  CanFrame f;
  auto parse = [&f](const std::string& s) { return SlcanParser::parseFrame(s.data(), s.size(), f); };
  EXPECT_TRUE(parse("t1230"));
  EXPECT_FALSE(parse("t"));
  EXPECT_FALSE(parse("t123"));
  EXPECT_FALSE(parse("t1231A"));        // one nibble short
  EXPECT_FALSE(parse("t1231AAB"));      // one nibble long
  EXPECT_FALSE(parse("t8001AA"));       // id beyond 11 bits
  EXPECT_FALSE(parse("T200000000"));    // id beyond 29 bits
  EXPECT_FALSE(parse("r12390"));        // dlc 9
  EXPECT_TRUE(parse("r1238"));
  EXPECT_FALSE(parse("x1230"));
}

TEST(SlcanTransport, OpenSequenceSendAndReceiveOnPty) {
  PtyAdapter adapter([](const std::string& line) -> std::string {
    if (line.empty()) return "\r";
    if (line == "C" || line == "S6" || line == "Z1" || line == "O") return "\r";
    if (line[0] == 't') return "z\r";
    return "\a";
  });
  SlcanTransport::Options o;
  o.bitrate = 500000;
  SlcanTransport can(adapter.takeSlave(), o);
  can.open();
  EXPECT_TRUE(can.isOpen());
  ASSERT_TRUE(can.send(frame(0x201, false, {0xE8, 0x03, 0x00, 0x00})));
  adapter.write("t181401000000\rT1234567820102\r");
  CanFrame f;
  ASSERT_TRUE(can.receive(f, 1.0));
  EXPECT_EQ(f, frame(0x181, false, {0x01, 0, 0, 0}));
  ASSERT_TRUE(can.receive(f, 1.0));
  EXPECT_EQ(f, frame(0x12345678, true, {0x01, 0x02}));
  EXPECT_FALSE(can.receive(f, 0.05));
  const auto lines = adapter.lines();
  ASSERT_GE(lines.size(), 7u);
  // Three empty lines flush the adapter, then close, bitrate, stamps on, open, frame.
  const std::vector<std::string> tail(lines.end() - 5, lines.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"C", "S6", "Z1", "O", "t2014E8030000"}));
  EXPECT_EQ(can.parserStats().frames, 2u);
  can.close();
  EXPECT_FALSE(can.isOpen());
}

TEST(SlcanTransport, NackOfBitrateFailsOpen) {
  PtyAdapter adapter([](const std::string& line) -> std::string {
    return line.rfind("S", 0) == 0 ? "\a" : "\r";
  });
  SlcanTransport can(adapter.takeSlave(), SlcanTransport::Options());
  try {
    can.open();
    FAIL() << "open succeeded despite NACK";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("S6"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(can.isOpen());
}

TEST(SlcanTransport, SilentAdapterTimesOut) {
  PtyAdapter adapter([](const std::string&) { return std::string(); });
  SlcanTransport::Options o;
  o.command_timeout_s = 0.1;
  SlcanTransport can(adapter.takeSlave(), o);
  EXPECT_THROW(can.open(), std::runtime_error);
}

TEST(SlcanTransport, NackOfFrameCountsTxError) {
  PtyAdapter adapter([](const std::string& line) -> std::string { return line.rfind("t", 0) == 0 ? "\a" : "\r"; });
  SlcanTransport can(adapter.takeSlave(), SlcanTransport::Options());
  can.open();
  ASSERT_TRUE(can.send(frame(0x201, false, {1})));
  CanFrame f;
  EXPECT_FALSE(can.receive(f, 0.1));
  EXPECT_EQ(can.errorState().tx_errors, 1u);
  EXPECT_NE(can.errorState().last_error.find("NACK"), std::string::npos);
}

TEST(SlcanTransport, MissingDeviceFailsClearly) {
  SlcanTransport::Options o;
  o.device = "/nonexistent/ttyACM9";
  SlcanTransport can(o);
  try {
    can.open();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyACM9"), std::string::npos) << e.what();
  }
}

TEST(SlcanTransport, FramesCarryTheAdaptersStamps) {
  PtyAdapter adapter([](const std::string& line) -> std::string { return line.empty() || line[0] != 't' ? "\r" : "z\r"; });
  SlcanTransport can(adapter.takeSlave(), SlcanTransport::Options());
  can.open();
  // Three frames sent 10 ms and then 260 ms apart by the adapter's clock
  // (0xEA56 = 59990 ms: the counter wraps between the first two); the last
  // two are read together, 0.3 s after the first.
  adapter.write("t18110AEA56\r");
  CanFrame a, b, c;
  ASSERT_TRUE(can.receive(a, 1.0));
  ::usleep(300000);
  adapter.write("t1811100000\rt1811120104\r");
  ASSERT_TRUE(can.receive(b, 1.0));
  ASSERT_TRUE(can.receive(c, 1.0));
  EXPECT_EQ(c.data[0], 0x12);
  // To within the drift allowance of the clock mapping (2e-4 s/s over the gap).
  EXPECT_NEAR(b.stamp - a.stamp, 0.010, 1e-4);
  EXPECT_NEAR(c.stamp - b.stamp, 0.260, 1e-9);
  EXPECT_LE(c.stamp, steadySeconds());
}

TEST(SlcanTransport, AnAdapterWithoutStampsGivesReadTimes) {
  PtyAdapter adapter([](const std::string& line) -> std::string {
    if (line == "Z1") return "\a";  // no timestamp option
    return line.empty() || line[0] != 't' ? "\r" : "z\r";
  });
  SlcanTransport can(adapter.takeSlave(), SlcanTransport::Options());
  can.open();
  EXPECT_TRUE(can.isOpen());
  const double before = steadySeconds();
  adapter.write("t18110A\r");
  CanFrame f;
  ASSERT_TRUE(can.receive(f, 1.0));
  EXPECT_GE(f.stamp, before);
  EXPECT_LE(f.stamp, steadySeconds());
  EXPECT_EQ(can.errorState().tx_errors, 0u);
}
