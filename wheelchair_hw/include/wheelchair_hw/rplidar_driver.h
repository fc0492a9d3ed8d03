#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wheelchair_hw/lidar_driver.h"
#include "wheelchair_hw/rplidar_decoder.h"
#include "wheelchair_hw/rplidar_scan_builder.h"
#include "wheelchair_hw/serial_port.h"

namespace wheelchair_hw {

// An RPLidar (A1/A2/A3) on a serial port. A reader thread decodes the scan
// stream into a queue of Scans; a health error resets the device and scanning
// restarts; a lost port (unplug) is reopened with exponential backoff.
class RplidarDriver : public LidarDriver {
 public:
  struct Options {
    std::string device = "/dev/ttyUSB0";
    std::string model = "A2M8";  // picks the baud when `baud` is 0
    int baud = 0;                // 115200 (A1, A2M8), 256000 (A2M7, A3)
    // standard, express, dense, ultra, or auto: the device's typical mode.
    std::string scan_mode = "auto";
    // dtr (A1: DTR cleared = motor on), pwm (A2/A3 SET_MOTOR_PWM), none.
    std::string motor = "dtr";
    int motor_pwm = 660;
    SensorMount mount;          // stamped into every scan
    int beams = 0;              // 0: mount.beams; -1: one per sample
    double angle_offset = 0.0;  // rad, CCW: the device's 0° in the mount frame
    double reconnect_min_s = 0.1;
    double reconnect_max_s = 1.0;
    double command_timeout_s = 0.5;
    double stall_timeout_s = 2.0;  // no revolution for this long: restart scanning
    double stop_wait_s = 0.02;     // after STOP, before dropping the input
    double reset_wait_s = 1.0;     // after RESET (the device reboots)
    double motor_spinup_s = 0.0;   // after starting the motor
    size_t queue_size = 8;         // revolutions kept; the oldest goes first
    std::function<double()> clock;  // stamps (s); default: the system clock
    // Sees every byte chunk read from (transmit false) or written to the
    // device, with its stamp: what LcmTraffic records for replay.
    std::function<void(bool transmit, const uint8_t* data, size_t size, double stamp)> traffic;
  };

  struct Counters {
    uint64_t revolutions = 0;
    uint64_t dropped_packets = 0;
    uint64_t dropped_bytes = 0;
    uint64_t disconnects = 0;  // the port was lost
    uint64_t reconnects = 0;   // and opened again
    uint64_t restarts = 0;     // scanning restarted after a stall
    uint64_t resets = 0;       // RESET after a health error
    uint64_t queue_overflows = 0;
  };

  explicit RplidarDriver(const Options& options);
  ~RplidarDriver() override;

  // Opens the port, stops any scan, reads GET_INFO and GET_HEALTH (a health
  // error: RESET, then asks again). False with lastError() on failure.
  bool open() override;
  // Picks the scan mode, starts the motor and scanning and the reader thread.
  bool start() override;
  // Stops the reader thread, scanning and the motor (the port stays open).
  void stop() override;
  bool nextRevolution(Scan& scan, double timeout_s) override;
  // Also hands out the raw samples of the revolution when `raw` is set.
  bool nextRevolution(Scan& scan, double timeout_s, RplidarRevolution* raw);
  LidarHealth health() override;
  LidarInfo info() override;

  Counters counters() const;
  std::string lastError() const;
  RplidarFormat format() const;
  // The modes GET_LIDAR_CONF reported (empty when not asked or unsupported).
  std::vector<RplidarScanModeInfo> scanModes() const;

  // 115200 or 256000 for a model name (A1.., A2M8, A2M7, A3..); 0 if unknown.
  static int baudForModel(const std::string& model);

 private:
  struct Queued {
    Scan scan;
    RplidarRevolution revolution;
  };

  double now() const;
  void setError(const std::string& message);
  bool openPort();
  // Sends `request` and waits for an answer of `type`; its payload in `payload`.
  bool command(const std::vector<uint8_t>& request, uint8_t type, std::vector<uint8_t>& payload);
  // The port's writeAll and read, shown to options_.traffic.
  bool send(const std::vector<uint8_t>& bytes);
  long receive(uint8_t* buf, size_t size, double timeout_s);
  void stopScan();
  bool checkHealth();
  bool queryModes(int& typical);
  bool chooseScanRequest();
  bool startScan();
  void motor(bool on);
  void run();
  void deliver(std::vector<RplidarRevolution>& revolutions);

  Options options_;
  int baud_ = 0;
  SerialPort port_;
  RplidarDecoder decoder_;
  RplidarScanBuilder builder_;
  std::vector<uint8_t> scan_request_;
  RplidarFormat format_ = RplidarFormat::kStandard;
  double last_stamp_ = 0.0;

  std::thread thread_;
  std::atomic<bool> quit_{false};
  bool running_ = false;

  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Queued> queue_;
  Counters counters_;
  LidarHealth health_;
  LidarInfo info_;
  std::vector<RplidarScanModeInfo> modes_;
  std::string error_;
};

}  // namespace wheelchair_hw
