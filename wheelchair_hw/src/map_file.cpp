#include "wheelchair_hw/map_file.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_reader.h"
#include "wheelchair_hw/gray_image.h"

namespace wheelchair_hw {

using wheelchair_hw::ConfigError;
using wheelchair_hw::ConfigReader;

namespace {
std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string baseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::vector<double> numberList(const ConfigReader& r, const std::string& key, std::size_t size) {
  if (!r.has(key)) r.fail(key, "missing required key");
  const YAML::Node node = r.node()[key];
  if (!node.IsSequence() || node.size() != size) {
    r.fail(key, "expected a list of " + std::to_string(size) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < size; ++i) {
    double v = 0.0;
    try {
      v = node[i].as<double>();
    } catch (const YAML::Exception&) {
      r.fail(key, "expected a list of numbers");
    }
    if (!std::isfinite(v)) r.fail(key, "values must be finite");
    out.push_back(v);
  }
  return out;
}
}  // namespace

OccupancyGrid MapFile::load(const std::string& yaml_path, MapMetadata* metadata) {
  ConfigReader r(yaml_path, ConfigReader::loadFile(yaml_path));
  r.allowOnly({"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode", "start"});
  MapMetadata m;
  m.image = r.text("image");
  m.resolution = r.number("resolution");
  if (!(m.resolution > 0.0)) r.fail("resolution", "must be > 0");
  const auto origin = numberList(r, "origin", 3);
  m.origin_x = origin[0];
  m.origin_y = origin[1];
  m.origin_yaw = origin[2];
  if (std::fabs(m.origin_yaw) > 1e-9) r.fail("origin", "a rotated map origin (yaw != 0) is not supported");
  if (r.has("negate")) {
    const YAML::Node n = r.node()["negate"];
    // map_server writes negate as 0/1.
    try {
      m.negate = n.as<int>() != 0;
    } catch (const YAML::Exception&) {
      m.negate = r.boolean("negate", false);
    }
  }
  m.occupied_thresh = r.number("occupied_thresh", m.occupied_thresh);
  m.free_thresh = r.number("free_thresh", m.free_thresh);
  if (!(m.free_thresh >= 0.0 && m.free_thresh < m.occupied_thresh && m.occupied_thresh <= 1.0)) {
    r.fail("occupied_thresh", "need 0 <= free_thresh < occupied_thresh <= 1");
  }
  m.mode = r.text("mode", m.mode);
  if (m.mode != "trinary" && m.mode != "scale" && m.mode != "raw") {
    r.fail("mode", "must be trinary, scale or raw, got '" + m.mode + "'");
  }
  if (r.has("start")) {
    const auto s = numberList(r, "start", 3);
    m.has_start = true;
    m.start = {s[0], s[1], s[2]};
  }

  const std::string image_path = m.image.size() && m.image[0] == '/' ? m.image : directoryOf(yaml_path) + "/" + m.image;
  const GrayImage img = ImageFile::read(image_path);
  OccupancyGrid grid(img.width, img.height, m.resolution, m.origin_x, m.origin_y);
  for (int row = 0; row < img.height; ++row) {
    const int cy = img.height - 1 - row;  // image rows run top-down
    for (int cx = 0; cx < img.width; ++cx) {
      int p = img.pixels[static_cast<std::size_t>(row) * img.width + cx];
      if (m.mode == "raw") {
        grid.set(cx, cy, static_cast<int8_t>(p > 100 ? OccupancyGrid::kUnknown : p));
        continue;
      }
      if (m.negate) p = 255 - p;
      const double occ = (255.0 - p) / 255.0;
      int8_t v = OccupancyGrid::kUnknown;
      if (occ > m.occupied_thresh) {
        v = OccupancyGrid::kOccupied;
      } else if (occ < m.free_thresh) {
        v = OccupancyGrid::kFree;
      } else if (m.mode == "scale") {
        v = static_cast<int8_t>(99.0 * (occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh));
      }
      grid.set(cx, cy, v);
    }
  }
  if (metadata) *metadata = m;
  return grid;
}

void MapFile::save(const OccupancyGrid& grid, const std::string& base_path, const MapMetadata* extra) {
  GrayImage img;
  img.width = grid.width();
  img.height = grid.height();
  img.pixels.resize(static_cast<std::size_t>(img.width) * img.height);
  for (int cy = 0; cy < grid.height(); ++cy) {
    const int row = grid.height() - 1 - cy;
    for (int cx = 0; cx < grid.width(); ++cx) {
      const int8_t v = grid.at(cx, cy);
      uint8_t p = 205;
      if (v >= 65) {
        p = 0;
      } else if (v >= 0 && v <= 19) {
        p = 254;
      }
      img.pixels[static_cast<std::size_t>(row) * img.width + cx] = p;
    }
  }
  const std::string pgm = base_path + ".pgm";
  std::ostringstream yaml;
  yaml << std::setprecision(12);
  yaml << "image: " << baseName(pgm) << "\n"
       << "resolution: " << grid.resolution() << "\n"
       << "origin: [" << grid.originX() << ", " << grid.originY() << ", 0.0]\n"
       << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (extra && extra->has_start) {
    yaml << "start: [" << extra->start.x << ", " << extra->start.y << ", " << extra->start.theta << "]\n";
  }
  ImageFile::writePgm(img, pgm);
  wheelchair_hw::AtomicFile::write(base_path + ".yaml", yaml.str());
}

}  // namespace wheelchair_hw
