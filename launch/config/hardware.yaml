# The Intellwheels chair's hardware for the Hw nodelet (keys: wheelchair_hw/src/ros/hw_config.h):
# two RPLidar A2M8 on USB serial adapters and the motor controllers on a USB SLCAN adapter.
# The device names are the udev links of config/99-wheelchair.rules; mounts come from the
# sensor YAML given to onboard.launch (by default the Intellwheels layout).
lidars: [laser_front_right, laser_back_left]
laser_front_right:
  backend: rplidar
  device: /dev/rplidar_front
  model: A2M8
  scan_mode: auto
  beams: 720
laser_back_left:
  backend: rplidar
  device: /dev/rplidar_back
  model: A2M8
  scan_mode: auto
  beams: 720
base:
  backend: can
  transport: slcan
  device: /dev/wheelchair_can
  bitrate: 500000
  adapter_timestamps: true   # Z1: frames stamped by the adapter, not at read time
  ticks_per_rev: 4096
  watchdog_timeout: 0.25
