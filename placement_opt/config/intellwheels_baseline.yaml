# The Intellwheels chair's own two RPLidars (mission.md): the human-designed
# layout every optimised placement is compared with.
sensors:
  - name: laser_front_right
    x: 0.578
    y: -0.235
    z: 0.24
    yaw_deg: 193.5      # pi + 0.075 pi: facing backwards
    fov_deg: 270
    beams: 720
    rate_hz: 30
    min_range: 0.2
    max_range: 15
    noise_std: 0.01
  - name: laser_back_left
    x: -0.377
    y: 0.245
    z: 0.24
    yaw_deg: 0
    fov_deg: 270
    beams: 720
    rate_hz: 30
    min_range: 0.2
    max_range: 15
    noise_std: 0.01
