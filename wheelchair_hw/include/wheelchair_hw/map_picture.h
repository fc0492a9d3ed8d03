#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/stamped_pose.h"
#include "wheelchair_hw/occupancy_grid.h"

namespace wheelchair_hw {

// A picture of a run: an occupancy grid (free white, occupied black, unknown
// grey, values in between shaded) with coloured trajectories, the chair's
// footprint and its sensors' fields of view drawn on top, written as an RGB
// PNG. The map is scaled so that its longer side is `max_pixels`; when that
// shrinks it, a pixel shows the most occupied of the cells it covers, so thin
// walls do not vanish. North (+y) is up.
class MapPicture {
 public:
  struct Colour {
    uint8_t r, g, b;
  };
  static constexpr Colour kGroundTruth{0, 150, 0};
  static constexpr Colour kOdometry{220, 30, 30};
  static constexpr Colour kSlam{30, 80, 255};
  static constexpr Colour kChair{20, 40, 160};
  static constexpr Colour kFieldOfView{255, 150, 0};

  struct Options {
    int max_pixels = 1200;    // longer side of the picture (pixels)
    int line_width = 2;       // trajectories and outlines (pixels)
    double fov_radius = 2.0;  // m of each field-of-view wedge drawn; 0: the sensor's max range
    double fov_alpha = 0.3;   // opacity of the wedge's fill
  };

  // Throws std::invalid_argument for an empty grid or bad options.
  explicit MapPicture(const OccupancyGrid& map);
  MapPicture(const OccupancyGrid& map, const Options& options);

  // A polyline through the poses' positions.
  void drawPath(const std::vector<wheelchair_hw::Pose2D>& path, Colour colour);
  void drawPath(const std::vector<wheelchair_hw::StampedPose>& path, Colour colour);
  // The footprint outline at `pose` and a line from base_link to its front.
  void drawChair(const wheelchair_hw::Pose2D& pose, const wheelchair_hw::Polygon& footprint, Colour colour);
  // Each sensor's field of view as a translucent wedge with an outline, from
  // its mount on the chair at `chair_pose`.
  void drawSensors(const wheelchair_hw::Pose2D& chair_pose, const std::vector<wheelchair_hw::SensorMount>& sensors,
                   Colour colour);
  // A line between two world points (m), clipped to the picture.
  void drawLine(double x0, double y0, double x1, double y1, Colour colour);
  // The axis-aligned world rectangle [x0, x1] x [y0, y1] (m) tinted with `colour` at `alpha`.
  void tintRect(double x0, double y0, double x1, double y1, Colour colour, double alpha);

  // Writes an RGB PNG atomically; throws std::runtime_error on I/O errors.
  void write(const std::string& path) const;

  int width() const { return width_; }
  int height() const { return height_; }
  // Pixels per metre.
  double scale() const { return pixels_per_cell_ / resolution_; }
  // 3 bytes per pixel, row 0 at the top.
  const std::vector<uint8_t>& rgb() const { return rgb_; }
  Colour pixel(int px, int py) const;
  // Picture coordinates (pixels, may lie outside) of a world point.
  void toPixel(double x, double y, double& px, double& py) const;

 private:
  void renderMap(const OccupancyGrid& map);
  void plot(int px, int py, Colour colour);
  void blend(int px, int py, Colour colour, double alpha);
  void drawPixelLine(double px0, double py0, double px1, double py1, Colour colour);

  Options options_;
  int width_ = 0;
  int height_ = 0;
  double pixels_per_cell_ = 1.0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<uint8_t> rgb_;
};

}  // namespace wheelchair_hw
