#include <gtest/gtest.h>
#include <linux/can.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include "wheelchair_hw/can_base_driver.h"
#include "wheelchair_hw/can_socket_transport.h"
#include "wheelchair_hw/diff_drive_odometry.h"
#include "wheelchair_hw/slcan_encoder.h"
#include "wheelchair_hw/slcan_parser.h"
#include "wheelchair_hw/slcan_transport.h"

using namespace wheelchair_hw;

namespace {

constexpr double kTicksPerRev = 4096;

double now() { return steadySeconds(); }

// An SLCAN adapter with a motor controller behind it, on the master side of a
// pty: ACKs the adapter commands, takes wheel velocity commands (0x201) and,
// every 10 ms, sends each wheel's encoder count and speed (0x181, 0x182) as
// the wheels turn at the commanded speeds.
class FakeMotorController {
 public:
  explicit FakeMotorController(SignalMap map) : map_(std::move(map)) {
    if (openpty(&master_, &slave_, nullptr, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    thread_ = std::thread([this] { run(); });
  }
  ~FakeMotorController() {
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
  int commands() const { return commands_; }
  void start(double left_angle, double right_angle) {
    std::lock_guard<std::mutex> lock(mutex_);
    angle_[0] = left_angle;
    angle_[1] = right_angle;
  }

 private:
  void handleLine(const std::string& line) {
    std::string answer = "\r";
    if (line == "O") {
      open_ = true;
    } else if (line == "C") {
      open_ = false;
    } else if (!line.empty() && line[0] == 't') {
      CanFrame f;
      if (!open_ || !SlcanParser::parseFrame(line.data(), line.size(), f)) {
        answer = "\a";
      } else {
        std::map<std::string, double> v;
        map_.decode(f, v);
        std::lock_guard<std::mutex> lock(mutex_);
        if (v.count("left_wheel_velocity_command")) velocity_[0] = v["left_wheel_velocity_command"];
        if (v.count("right_wheel_velocity_command")) velocity_[1] = v["right_wheel_velocity_command"];
        ++commands_;
        answer = "z\r";
      }
    } else if (!line.empty() && line[0] != 'S') {
      answer = "\a";
    }
    (void)!::write(master_, answer.data(), answer.size());
  }

  void emit(double dt) {
    std::string out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (int i = 0; i < 2; ++i) angle_[i] += velocity_[i] * dt;
      const char* side[2] = {"left", "right"};
      for (int i = 0; i < 2; ++i) {
        // Counters are as wide as their signal: they wrap.
        const std::string name = std::string(side[i]) + "_encoder_ticks";
        const CanSignal* sig = map_.find(name);
        const int64_t count = std::llround(angle_[i] / (2 * M_PI) * kTicksPerRev);
        const uint64_t mask = sig->bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << sig->bits) - 1;
        uint64_t u = static_cast<uint64_t>(count) & mask;
        if (sig->is_signed && sig->bits < 64 && (u >> (sig->bits - 1))) u |= ~mask;
        const double ticks = sig->is_signed ? static_cast<double>(static_cast<int64_t>(u)) : static_cast<double>(u);
        for (const CanFrame& f : map_.encode({{name, ticks},
                                              {std::string(side[i]) + "_wheel_velocity", velocity_[i]}})) {
          out += SlcanEncoder::frame(f);
        }
      }
    }
    (void)!::write(master_, out.data(), out.size());
  }

  void run() {
    std::string line;
    double last_emit = now();
    while (!stop_) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 2) > 0 && (p.revents & POLLIN)) {
        char buf[256];
        const ssize_t n = ::read(master_, buf, sizeof(buf));
        for (ssize_t i = 0; i < n; ++i) {
          if (buf[i] == '\r') {
            handleLine(line);
            line.clear();
          } else {
            line.push_back(buf[i]);
          }
        }
      }
      const double t = now();
      if (open_ && t - last_emit >= 0.01) {
        emit(t - last_emit);
        last_emit = t;
      }
      if (!open_) last_emit = t;
    }
  }

  SignalMap map_;
  int master_ = -1, slave_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<bool> open_{false};
  std::atomic<int> commands_{0};
  std::thread thread_;
  std::mutex mutex_;
  double velocity_[2] = {0, 0};
  double angle_[2] = {0, 0};
};

// Reads until a state arrives; fails the test after 1 s.
WheelState readOne(CanBaseDriver& d) {
  WheelState s;
  EXPECT_TRUE(d.read(s, 1.0));
  return s;
}

}  // namespace

TEST(CanBaseDriver, OverSlcanPtyWheelsFollowTheCommand) {
  const SignalMap map = SignalMap::load(CAN_SIGNALS_YAML);
  FakeMotorController fake(map);
  fake.start(1000.0, -1000.0);  // an arbitrary starting count
  auto can = std::make_unique<SlcanTransport>(fake.takeSlave(), SlcanTransport::Options());
  CanBaseDriver driver(std::move(can), map);
  ASSERT_TRUE(driver.open()) << driver.lastError();

  const WheelCommand cmd{1.0, 2.0};  // rad/s
  ASSERT_TRUE(driver.write(cmd));
  // Let the command take effect, then measure the tick rate over ~0.5 s.
  WheelState s;
  const double settle = now() + 0.1;
  while (now() < settle) s = readOne(driver);
  EXPECT_GE(fake.commands(), 1);
  EXPECT_TRUE(s.has_ticks);
  EXPECT_TRUE(s.has_velocities);
  EXPECT_NEAR(s.left_velocity, 1.0, 1e-9);
  EXPECT_NEAR(s.right_velocity, 2.0, 1e-9);

  DiffDriveOdometry::Options oo;
  oo.ticks_per_revolution = kTicksPerRev;
  DiffDriveOdometry odo(oo);
  odo.update(s);
  const WheelState a = s;
  const double end = now() + 0.5;
  int reads = 0;
  while (now() < end) {
    s = readOne(driver);
    odo.update(s);
    ++reads;
  }
  const WheelState b = s;
  const double dt = b.stamp - a.stamp;
  const double rate_l = (b.left_ticks - a.left_ticks) / dt, rate_r = (b.right_ticks - a.right_ticks) / dt;
  const double want_l = cmd.left_velocity / (2 * M_PI) * kTicksPerRev;  // ~652 ticks/s
  EXPECT_NEAR(rate_l, want_l, 0.1 * want_l);
  EXPECT_NEAR(rate_r, 2 * want_l, 0.2 * want_l);
  // Both wheels turned for the same time: the ratio is tight.
  EXPECT_NEAR(static_cast<double>(b.right_ticks - a.right_ticks) / (b.left_ticks - a.left_ticks), 2.0, 0.03);
  EXPECT_GT(reads, 20);
  // Right faster than left: turning left (counter-clockwise) while going forward.
  EXPECT_GT(odo.angularVelocity(), 0.0);
  EXPECT_GT(odo.linearVelocity(), 0.0);

  // Stop: the counts stand still.
  ASSERT_TRUE(driver.write({0.0, 0.0}));
  const double stop_settle = now() + 0.1;
  while (now() < stop_settle) s = readOne(driver);
  const WheelState c = readOne(driver);
  const WheelState d = readOne(driver);
  EXPECT_EQ(c.left_ticks, d.left_ticks);
  EXPECT_EQ(c.right_ticks, d.right_ticks);
  EXPECT_EQ(d.left_velocity, 0.0);
  driver.close();
  EXPECT_FALSE(driver.read(s, 0.01));
}

TEST(CanBaseDriver, SixteenBitCountersUnwrapOverSlcan) {
  const SignalMap map = SignalMap::parse(
      "signals:\n"
      "  - {name: left_encoder_ticks, id: 0x181, byte: 0, bytes: 2, signed: true}\n"
      "  - {name: left_wheel_velocity, id: 0x181, byte: 2, bytes: 2, signed: true, scale: 0.001}\n"
      "  - {name: right_encoder_ticks, id: 0x182, byte: 0, bytes: 2, byte_order: big}\n"
      "  - {name: right_wheel_velocity, id: 0x182, byte: 2, bytes: 2, signed: true, scale: 0.001}\n"
      "  - {name: left_wheel_velocity_command, id: 0x201, byte: 0, bytes: 2, signed: true, scale: 0.001}\n"
      "  - {name: right_wheel_velocity_command, id: 0x201, byte: 2, bytes: 2, signed: true, scale: 0.001}\n",
      "wrap.yaml");
  FakeMotorController fake(map);
  // Just below the wrap of each counter (int16 left, uint16 right), going forward fast.
  fake.start((32767 - 300) * 2 * M_PI / kTicksPerRev, (65535 - 300) * 2 * M_PI / kTicksPerRev);
  CanBaseDriver driver(std::make_unique<SlcanTransport>(fake.takeSlave(), SlcanTransport::Options()), map);
  ASSERT_TRUE(driver.open()) << driver.lastError();
  ASSERT_TRUE(driver.write({20.0, 20.0}));  // ~13000 ticks/s: wraps within 50 ms
  WheelState first = readOne(driver), s;
  const double end = now() + 0.3;
  while (now() < end) s = readOne(driver);
  EXPECT_GT(s.left_ticks, 32767 + 1000);   // ran on past the int16 limit
  EXPECT_GT(s.right_ticks, 65535 + 1000);  // and past the uint16 limit
  EXPECT_GT(s.left_ticks, first.left_ticks);
  EXPECT_NEAR(static_cast<double>(s.right_ticks - first.right_ticks), s.left_ticks - first.left_ticks, 50.0);
}

TEST(CanBaseDriver, OverSocketCanSocketpair) {
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  const SignalMap map = SignalMap::load(CAN_SIGNALS_YAML);
  CanBaseDriver driver(std::make_unique<SocketCanTransport>(sv[0], SocketCanTransport::Options()), map);
  ASSERT_TRUE(driver.open()) << driver.lastError();

  ASSERT_TRUE(driver.write({1.5, -0.25}));
  struct can_frame cf;
  ASSERT_EQ(::read(sv[1], &cf, sizeof(cf)), 16);
  EXPECT_EQ(cf.can_id, 0x201u);
  EXPECT_EQ(cf.can_dlc, 4);
  EXPECT_EQ(cf.data[0] | (cf.data[1] << 8), 1500);
  EXPECT_EQ(static_cast<int16_t>(cf.data[2] | (cf.data[3] << 8)), -250);

  auto send = [&](canid_t id, int32_t ticks, int16_t mrad) {
    struct can_frame f;
    std::memset(&f, 0, sizeof(f));
    f.can_id = id;
    f.can_dlc = 6;
    std::memcpy(f.data, &ticks, 4);  // little-endian host
    std::memcpy(f.data + 4, &mrad, 2);
    ASSERT_EQ(::write(sv[1], &f, 16), 16);
  };
  send(0x181, INT32_MAX - 5, 100);
  send(0x300, 0, 0);  // not ours
  send(0x182, 7, -200);
  WheelState s;
  ASSERT_TRUE(driver.read(s, 1.0));
  EXPECT_EQ(s.left_ticks, INT32_MAX - 5);
  EXPECT_EQ(s.right_ticks, 7);
  EXPECT_NEAR(s.left_velocity, 0.1, 1e-12);
  EXPECT_NEAR(s.right_velocity, -0.2, 1e-12);
  EXPECT_EQ(driver.framesIgnored(), 1u);
  // The 32-bit counter wraps: the driver's count runs on.
  send(0x181, INT32_MIN + 4, 100);
  send(0x182, 17, -200);
  ASSERT_TRUE(driver.read(s, 1.0));
  EXPECT_EQ(s.left_ticks, static_cast<int64_t>(INT32_MAX) + 5);
  EXPECT_EQ(s.right_ticks, 17);
  // Only one wheel reports: still a state at the timeout, then nothing.
  send(0x181, INT32_MIN + 5, 100);
  ASSERT_TRUE(driver.read(s, 0.05));
  EXPECT_EQ(s.left_ticks, static_cast<int64_t>(INT32_MAX) + 6);
  EXPECT_FALSE(driver.read(s, 0.02));
  ::close(sv[1]);
}

TEST(CanBaseDriver, OpenFailsWithReason) {
  const SignalMap map = SignalMap::load(CAN_SIGNALS_YAML);
  SocketCanTransport::Options o;
  o.interface = "wcnocan0";
  CanBaseDriver driver(std::make_unique<SocketCanTransport>(o), map);
  EXPECT_FALSE(driver.open());
  EXPECT_NE(driver.lastError().find("wcnocan0"), std::string::npos) << driver.lastError();

  const SignalMap other = SignalMap::parse("signals: [{name: x, id: 1, byte: 0, bytes: 1}]", "x.yaml");
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  CanBaseDriver bad(std::make_unique<SocketCanTransport>(sv[0], SocketCanTransport::Options()), other);
  EXPECT_FALSE(bad.open());
  EXPECT_NE(bad.lastError().find("left_encoder_ticks"), std::string::npos) << bad.lastError();
  ::close(sv[1]);
}

TEST(CanBaseDriver, FramesThatQueuedUpStillGiveTheWheelSpeed) {
  const SignalMap map = SignalMap::load(CAN_SIGNALS_YAML);
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  CanBaseDriver driver(std::make_unique<SocketCanTransport>(sv[0], SocketCanTransport::Options()), map);
  ASSERT_TRUE(driver.open()) << driver.lastError();
  // Both wheels at 1 rad/s, a frame pair every 10 ms for 0.3 s, while the
  // reader is busy elsewhere: all of it waits in the socket.
  const double ticks_per_s = kTicksPerRev / (2 * M_PI);
  const double start = now();
  for (int i = 0; i < 30; ++i) {
    const double t = now() - start;
    const double ticks = std::round(t * ticks_per_s);
    for (const CanFrame& f : map.encode({{"left_encoder_ticks", ticks}, {"left_wheel_velocity", 1.0},
                                         {"right_encoder_ticks", ticks}, {"right_wheel_velocity", 1.0}})) {
      uint8_t record[16];
      SocketCanTransport::toRecord(f, record);
      ASSERT_EQ(::write(sv[1], record, sizeof(record)), 16);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  DiffDriveOdometry::Options oo;
  oo.ticks_per_revolution = kTicksPerRev;
  oo.velocity_smoothing = 0.0;
  DiffDriveOdometry odo(oo);
  const double want = 0.5 * oo.wheel_diameter;  // m/s at 1 rad/s
  WheelState s;
  int states = 0;
  double worst = 0.0;
  while (driver.read(s, 0.05)) {
    ASSERT_TRUE(odo.update(s));
    if (++states > 1) worst = std::max(worst, std::abs(odo.linearVelocity() - want));
  }
  EXPECT_EQ(states, 30);
  // Read-time stamps would put the 30 states microseconds apart: speeds of
  // hundreds of m/s. Arrival stamps leave only the sleep's jitter.
  EXPECT_LT(worst, 0.3 * want);
  ::close(sv[1]);
}
