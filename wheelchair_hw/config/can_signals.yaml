# CAN signal map of the drive base (in the spirit of a DBC file); loaded by
# wheelchair_hw::SignalMap. Per signal: id, byte (offset), bytes or bits,
# byte_order (little|big), signed, scale, offset, unit.
version: 1
signals:
  # Motor controller -> host, every 10 ms: encoder count and wheel speed.
  - {name: left_encoder_ticks, id: 0x181, byte: 0, bytes: 4, byte_order: little, signed: true, unit: ticks}
  - {name: left_wheel_velocity, id: 0x181, byte: 4, bytes: 2, byte_order: little, signed: true, scale: 0.001, unit: rad/s}
  - {name: right_encoder_ticks, id: 0x182, byte: 0, bytes: 4, byte_order: little, signed: true, unit: ticks}
  - {name: right_wheel_velocity, id: 0x182, byte: 4, bytes: 2, byte_order: little, signed: true, scale: 0.001, unit: rad/s}
  # Host -> motor controller: wheel velocity command, int16 in mrad/s.
  - {name: left_wheel_velocity_command, id: 0x201, byte: 0, bytes: 2, byte_order: little, signed: true, scale: 0.001, unit: rad/s}
  - {name: right_wheel_velocity_command, id: 0x201, byte: 2, bytes: 2, byte_order: little, signed: true, scale: 0.001, unit: rad/s}
