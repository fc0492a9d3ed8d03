#include <gtest/gtest.h>

#include <deque>

#include "wheelchair_hw/lcm_base_driver.h"
#include "wheelchair_hw/lcm_can_transport.h"
#include "wheelchair_hw/lcm_log_reader.h"
#include "wheelchair_hw/lcm_traffic.h"
#include "wheelchair_hw/test_scratch_dir.h"

using namespace wheelchair_hw;

namespace {

// A loopback bus: what is sent is received.
class LoopbackTransport : public CanTransport {
 public:
  void open() override { open_ = true; }
  void close() override { open_ = false; }
  bool isOpen() const override { return open_; }
  bool send(const CanFrame& f) override {
    frames_.push_back(f);
    return open_;
  }
  bool receive(CanFrame& f, double) override {
    if (frames_.empty()) return false;
    f = frames_.front();
    frames_.pop_front();
    return true;
  }
  CanErrorState errorState() const override { return {}; }

 private:
  bool open_ = false;
  std::deque<CanFrame> frames_;
};

class NullBase : public BaseDriver {
 public:
  bool open() override { return true; }
  void close() override {}
  bool read(WheelState&, double) override { return false; }
  bool write(const WheelCommand&) override { return ++writes > 0; }
  int writes = 0;
};

}  // namespace

// LCM's file provider writes what would go out on the wire into a log, as
// lcm-logger would record it.
TEST(LcmTraffic, PublishesEachKindOnItsChannel) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/traffic.lcmlog";
  {
    LcmTraffic::Options o;
    o.provider_url = "file://" + path + "?mode=w";
    LcmTraffic traffic(o);
    ASSERT_TRUE(traffic.ok()) << traffic.error();
    const uint8_t bytes[] = {0xA5, 0x5A, 0x05};
    EXPECT_TRUE(traffic.publishSerial("front", 1.25, LcmDirection::kRx, bytes, sizeof bytes));
    CanFrame f;
    f.id = 0x181;
    f.dlc = 2;
    f.data[0] = 7;
    auto transport = std::make_unique<LcmCanTransport>(std::make_unique<LoopbackTransport>(), traffic, "can0",
                                                       [] { return 2.5; });
    transport->open();
    EXPECT_TRUE(transport->send(f));
    CanFrame got;
    EXPECT_TRUE(transport->receive(got, 0.0));
    LcmBaseDriver base(std::make_unique<NullBase>(), traffic, [] { return 3.0; });
    EXPECT_TRUE(base.write({0.5, -0.5}));
    EXPECT_EQ(traffic.counters().published, 4u);
    EXPECT_EQ(traffic.counters().not_published, 0u);
  }
  LcmLogReader r(path);
  LcmLogEvent ev;
  ASSERT_TRUE(r.next(ev));
  EXPECT_EQ(ev.channel, "HW_SERIAL_front");
  const LcmSerialChunk s = decodeLcmSerialChunk(ev.data.data(), ev.data.size());
  EXPECT_EQ(s.stamp_ns, 1250000000);
  EXPECT_EQ(s.bytes.size(), 3u);
  ASSERT_TRUE(r.next(ev));
  EXPECT_EQ(ev.channel, "HW_CAN_can0");
  LcmCanFrame c = decodeLcmCanFrame(ev.data.data(), ev.data.size());
  EXPECT_EQ(c.direction, LcmDirection::kTx);
  EXPECT_EQ(c.stamp_ns, 2500000000);
  ASSERT_TRUE(r.next(ev));
  c = decodeLcmCanFrame(ev.data.data(), ev.data.size());
  EXPECT_EQ(c.direction, LcmDirection::kRx);
  EXPECT_EQ(c.frame.data[0], 7);
  ASSERT_TRUE(r.next(ev));
  EXPECT_EQ(ev.channel, "HW_MOTOR_CMD");
  const LcmMotorCommand m = decodeLcmMotorCommand(ev.data.data(), ev.data.size());
  EXPECT_EQ(m.left, 0.5);
  EXPECT_EQ(m.right, -0.5);
  EXPECT_FALSE(r.next(ev));
}

TEST(LcmTraffic, WithoutLcmItIsACountedNoOp) {
  LcmTraffic::Options o;
  o.provider_url = "nosuchprovider://nowhere";
  LcmTraffic traffic(o);
  EXPECT_FALSE(traffic.ok());
  EXPECT_NE(traffic.error().find("nosuchprovider://nowhere"), std::string::npos) << traffic.error();
  const uint8_t b = 1;
  EXPECT_FALSE(traffic.publishSerial("front", 0.0, LcmDirection::kRx, &b, 1));
  EXPECT_FALSE(traffic.publishCan("can0", 0.0, LcmDirection::kRx, CanFrame()));
  EXPECT_FALSE(traffic.publishMotorCommand(0.0, WheelCommand()));
  EXPECT_EQ(traffic.counters().not_published, 3u);
  EXPECT_EQ(traffic.counters().published, 0u);
}

// The default (udpm, TTL 0) may lack a multicast route in a sandbox: either
// way nothing crashes and every publish is accounted for.
TEST(LcmTraffic, DefaultUdpmWorksOrReportsClearly) {
  LcmTraffic traffic;
  if (!traffic.ok()) {
    EXPECT_FALSE(traffic.error().empty());
  }
  const uint8_t b = 1;
  traffic.publishSerial("front", 0.0, LcmDirection::kRx, &b, 1);
  const LcmTraffic::Counters c = traffic.counters();
  EXPECT_EQ(c.published + c.failed + c.not_published, 1u);
}
