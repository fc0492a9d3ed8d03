#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

#include "wheelchair_hw/can_socket_transport.h"

using wheelchair_hw::CanBusState;
using wheelchair_hw::CanFrame;
using wheelchair_hw::SocketCanTransport;

namespace {

// A SocketCanTransport on one end of a SOCK_SEQPACKET socketpair; the test
// plays the kernel on the other end with raw struct can_frame records.
struct Pair {
  int peer = -1;
  double now = 100.0;
  std::unique_ptr<SocketCanTransport> can;

  Pair() {
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) != 0) throw std::runtime_error("socketpair");
    peer = sv[1];
    SocketCanTransport::Options o;
    o.recovery_interval_s = 0.5;
    o.clock = [this] { return now; };
    can = std::make_unique<SocketCanTransport>(sv[0], o);
    can->open();
  }
  ~Pair() { ::close(peer); }

  void inject(canid_t id, uint8_t dlc, std::initializer_list<uint8_t> bytes) {
    struct can_frame cf;
    std::memset(&cf, 0, sizeof(cf));
    cf.can_id = id;
    cf.can_dlc = dlc;
    int i = 0;
    for (uint8_t b : bytes) cf.data[i++] = b;
    ASSERT_EQ(::write(peer, &cf, sizeof(cf)), 16);
  }
  void injectError(canid_t cls, uint8_t d1 = 0) {
    inject(CAN_ERR_FLAG | cls, CAN_ERR_DLC, {0, d1, 0, 0, 0, 0, 0, 0});
  }
};

}  // namespace

TEST(CanSocketTransport, RecordRoundTrip) {
  CanFrame f;
  f.id = 0x1ABCDE12;
  f.extended = true;
  f.dlc = 3;
  f.data = {1, 2, 3};
  uint8_t rec[16];
  SocketCanTransport::toRecord(f, rec);
  struct can_frame cf;
  std::memcpy(&cf, rec, 16);
  EXPECT_EQ(cf.can_id, 0x1ABCDE12u | CAN_EFF_FLAG);
  EXPECT_EQ(cf.can_dlc, 3);
  EXPECT_EQ(SocketCanTransport::fromRecord(rec), f);
}

TEST(CanSocketTransport, ReceivesStandardExtendedAndRtrFrames) {
  Pair p;
  p.inject(0x181, 4, {0x10, 0x20, 0x30, 0x40});
  p.inject(0x12345678 | CAN_EFF_FLAG, 8, {1, 2, 3, 4, 5, 6, 7, 8});
  p.inject(0x7FF | CAN_RTR_FLAG, 2, {});
  CanFrame f;
  ASSERT_TRUE(p.can->receive(f, 1.0));
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.dlc, 4);
  EXPECT_EQ(f.data[3], 0x40);
  ASSERT_TRUE(p.can->receive(f, 1.0));
  EXPECT_EQ(f.id, 0x12345678u);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.data[7], 8);
  ASSERT_TRUE(p.can->receive(f, 1.0));
  EXPECT_EQ(f.id, 0x7FFu);
  EXPECT_TRUE(f.rtr);
  EXPECT_EQ(f.dlc, 2);
  EXPECT_FALSE(p.can->receive(f, 0.02));
}

TEST(CanSocketTransport, SendsRecords) {
  Pair p;
  CanFrame f;
  f.id = 0x201;
  f.dlc = 4;
  f.data = {0xE8, 0x03, 0x18, 0xFC};
  ASSERT_TRUE(p.can->send(f));
  struct can_frame cf;
  ASSERT_EQ(::read(p.peer, &cf, sizeof(cf)), 16);
  EXPECT_EQ(cf.can_id, 0x201u);
  EXPECT_EQ(cf.can_dlc, 4);
  EXPECT_EQ(cf.data[0], 0xE8);
  EXPECT_EQ(cf.data[3], 0xFC);
}

TEST(CanSocketTransport, DecodesControllerErrorFrames) {
  Pair p;
  EXPECT_EQ(p.can->errorState().bus, CanBusState::kErrorActive);
  p.injectError(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING);
  p.inject(0x100, 1, {7});
  CanFrame f;
  ASSERT_TRUE(p.can->receive(f, 1.0));  // the error frame is consumed, the data frame returned
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_EQ(p.can->errorState().bus, CanBusState::kErrorWarning);
  EXPECT_EQ(p.can->errorState().error_frames, 1u);

  p.injectError(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  p.injectError(CAN_ERR_PROT | CAN_ERR_ACK);
  p.injectError(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW);
  EXPECT_FALSE(p.can->receive(f, 0.05));
  const auto s = p.can->errorState();
  EXPECT_EQ(s.bus, CanBusState::kErrorPassive);
  EXPECT_EQ(s.error_frames, 4u);
  EXPECT_EQ(s.protocol_errors, 2u);
  EXPECT_EQ(s.rx_overflows, 1u);
  EXPECT_NE(s.last_error.find("overflow"), std::string::npos) << s.last_error;
}

TEST(CanSocketTransport, BusOffRefusesSendingThenRecoversAfterInterval) {
  Pair p;
  CanFrame f;
  f.id = 0x201;
  f.dlc = 1;
  p.injectError(CAN_ERR_BUSOFF);
  CanFrame in;
  EXPECT_FALSE(p.can->receive(in, 0.05));
  auto s = p.can->errorState();
  EXPECT_EQ(s.bus, CanBusState::kBusOff);
  EXPECT_EQ(s.bus_off_count, 1u);
  EXPECT_NE(s.last_error.find("bus-off"), std::string::npos);
  EXPECT_FALSE(p.can->send(f));
  p.now += 0.4;
  EXPECT_FALSE(p.can->send(f));
  p.now += 0.2;  // past the 0.5 s recovery interval
  EXPECT_TRUE(p.can->send(f));
  s = p.can->errorState();
  EXPECT_EQ(s.bus, CanBusState::kErrorActive);
  EXPECT_EQ(s.recoveries, 1u);
  EXPECT_EQ(s.tx_errors, 2u);
}

TEST(CanSocketTransport, RestartedFrameEndsBusOffAtOnce) {
  Pair p;
  p.injectError(CAN_ERR_BUSOFF);
  p.injectError(CAN_ERR_RESTARTED);
  CanFrame in;
  EXPECT_FALSE(p.can->receive(in, 0.05));
  EXPECT_EQ(p.can->errorState().bus, CanBusState::kErrorActive);
  EXPECT_EQ(p.can->errorState().recoveries, 1u);
}

TEST(CanSocketTransport, DeliversErrorFramesWhenAsked) {
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  SocketCanTransport::Options o;
  o.deliver_error_frames = true;
  SocketCanTransport can(sv[0], o);
  can.open();
  struct can_frame cf;
  std::memset(&cf, 0, sizeof(cf));
  cf.can_id = CAN_ERR_FLAG | CAN_ERR_BUSERROR;
  cf.can_dlc = 8;
  ASSERT_EQ(::write(sv[1], &cf, 16), 16);
  CanFrame f;
  ASSERT_TRUE(can.receive(f, 1.0));
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, static_cast<uint32_t>(CAN_ERR_BUSERROR));
  ::close(sv[1]);
}

TEST(CanSocketTransport, CountsMalformedRecords) {
  Pair p;
  const uint8_t junk[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  ASSERT_EQ(::write(p.peer, junk, sizeof(junk)), 8);
  p.inject(0x181, 1, {9});
  CanFrame f;
  ASSERT_TRUE(p.can->receive(f, 1.0));
  EXPECT_EQ(f.data[0], 9);
  EXPECT_EQ(p.can->errorState().malformed, 1u);
}

TEST(CanSocketTransport, OpeningAnInterfaceFailsClearlyWithoutSocketCan) {
  SocketCanTransport::Options o;
  o.interface = "wcnocan0";
  SocketCanTransport can(o);
  try {
    can.open();
    FAIL() << "opened a CAN interface that should not exist";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("SocketCAN interface 'wcnocan0'"), std::string::npos) << msg;
  }
  EXPECT_FALSE(can.isOpen());
  CanFrame f;
  EXPECT_FALSE(can.send(f));
  EXPECT_FALSE(can.receive(f, 0.0));
}

TEST(CanSocketTransport, PeerHangupEndsReceive) {
  Pair p;
  ::close(p.peer);
  p.peer = -1;
  CanFrame f;
  EXPECT_FALSE(p.can->receive(f, 0.5));
}

TEST(CanSocketTransport, QueuedFramesKeepTheirArrivalTimes) {
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  SocketCanTransport can(sv[0], SocketCanTransport::Options());  // steady clock
  can.open();
  struct can_frame cf;
  std::memset(&cf, 0, sizeof(cf));
  cf.can_id = 0x181;
  cf.can_dlc = 1;
  const double first_sent = wheelchair_hw::steadySeconds();
  ASSERT_EQ(::write(sv[1], &cf, sizeof(cf)), 16);
  ::usleep(150000);
  const double second_sent = wheelchair_hw::steadySeconds();
  ASSERT_EQ(::write(sv[1], &cf, sizeof(cf)), 16);
  ::usleep(150000);  // the reader was busy: both frames wait in the socket
  CanFrame a, b;
  ASSERT_TRUE(can.receive(a, 1.0));
  ASSERT_TRUE(can.receive(b, 1.0));
  EXPECT_NEAR(a.stamp, first_sent, 0.01);
  EXPECT_NEAR(b.stamp, second_sent, 0.01);
  EXPECT_NEAR(b.stamp - a.stamp, 0.15, 0.01);
  ::close(sv[1]);
}
