# Two 180-degree LiDARs facing opposite ways, front and back centre of the
# placement perimeter (frames front_link, back_link; topics front/scan, back/scan).
sensors:
  - name: front
    x: 0.545
    y: 0.0
    z: 0.24
    yaw_deg: 0
    fov_deg: 180
    max_range: 18
    beams: 360
    rate_hz: 10
  - name: back
    x: -0.345
    y: 0.0
    z: 0.24
    yaw_deg: 180
    fov_deg: 180
    max_range: 18
    beams: 360
    rate_hz: 10
