#include "wheelchair_hw/sensor_config.h"

#include <cctype>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "wheelchair_hw/config_reader.h"

namespace wheelchair_hw {

namespace {
constexpr double kDeg = M_PI / 180.0;

bool validName(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])))) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

SensorMount readMount(const ConfigReader& r, const WheelchairModel& model, int index) {
  r.allowOnly({"name", "s", "x", "y", "z", "yaw_deg", "fov_deg", "min_range", "max_range", "beams",
               "rate_hz", "noise_std"});
  SensorMount m = SensorConfig::defaultSensor(model);
  m.name = r.text("name", index == 0 ? "laser" : "laser" + std::to_string(index));
  if (!validName(m.name)) {
    r.fail("name", "'" + m.name + "' is not a valid frame name (letters, digits, '_'; starts with a letter)");
  }
  const bool by_s = r.has("s");
  const bool by_xy = r.has("x") || r.has("y");
  if (by_s && by_xy) r.fail("s", "give either s or x, y, not both");
  if (by_s) {
    const double s = r.number("s");
    if (s < 0.0 || s > model.perimeter.length() + 1e-9) {
      std::ostringstream msg;
      msg << "perimeter coordinate " << s << " is outside [0, " << model.perimeter.length() << "]";
      r.fail("s", msg.str());
    }
    const PerimeterPoint p = model.perimeter.at(s);
    m.x = p.x;
    m.y = p.y;
  } else if (by_xy) {
    if (!r.has("x")) r.fail("x", "missing (y is given)");
    if (!r.has("y")) r.fail("y", "missing (x is given)");
    m.x = r.number("x");
    m.y = r.number("y");
  } else {
    r.fail("s", "missing: give the mount as s or as x, y");
  }
  m.z = r.number("z", m.z);
  m.yaw = normalizeAngle(r.number("yaw_deg", m.yaw / kDeg) * kDeg);
  const double fov_deg = r.number("fov_deg", m.fov / kDeg);
  if (!(fov_deg > 0.0 && fov_deg <= 360.0)) {
    std::ostringstream msg;
    msg << "field of view " << fov_deg << " deg is outside (0, 360]";
    r.fail("fov_deg", msg.str());
  }
  m.fov = fov_deg * kDeg;
  m.min_range = r.number("min_range", m.min_range);
  m.max_range = r.number("max_range", m.max_range);
  if (m.min_range < 0.0) r.fail("min_range", "must be >= 0");
  if (!(m.min_range < m.max_range)) {
    std::ostringstream msg;
    msg << "min_range " << m.min_range << " must be below max_range " << m.max_range;
    r.fail(r.has("min_range") ? "min_range" : "max_range", msg.str());
  }
  m.beams = r.integer("beams", m.beams);
  m.rate_hz = r.number("rate_hz", m.rate_hz);
  m.noise_std = r.number("noise_std", m.noise_std);
  return m;
}
}  // namespace

SensorMount SensorConfig::defaultSensor(const WheelchairModel& model) {
  SensorMount m;
  m.name = "laser";
  // Front centre of the perimeter: half way along the front edge.
  const PerimeterPoint p = model.perimeter.at(0.5 * model.perimeter.edgeEnd(0));
  m.x = p.x;
  m.y = p.y;
  m.z = 0.24;
  m.yaw = 0.0;
  m.fov = M_PI;
  m.min_range = 0.15;
  m.max_range = 18.0;
  m.beams = 360;
  m.rate_hz = 10.0;
  m.noise_std = 0.03;
  return m;
}

std::vector<SensorMount> SensorConfig::defaults(const WheelchairModel& model) {
  return {defaultSensor(model)};
}

void SensorConfig::validate(const SensorMount& m, const WheelchairModel& model,
                            const std::string& file, const std::string& where) {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw ConfigError(file, where.empty() ? key : where + "." + key, what);
  };
  if (!(m.fov > 0.0 && m.fov <= 2.0 * M_PI + 1e-9)) bad("fov_deg", "must be in (0, 360]");
  if (!(m.min_range >= 0.0 && m.min_range < m.max_range)) bad("min_range", "must be in [0, max_range)");
  if (!std::isfinite(m.max_range)) bad("max_range", "must be finite");
  const int min_beams = m.fullCircle() ? 1 : 2;
  if (m.beams < min_beams || m.beams > 100000) {
    bad("beams", "must be in [" + std::to_string(min_beams) + ", 100000]");
  }
  if (!(m.rate_hz > 0.0 && m.rate_hz <= 1000.0)) bad("rate_hz", "must be in (0, 1000]");
  if (!(m.noise_std >= 0.0 && std::isfinite(m.noise_std))) bad("noise_std", "must be >= 0");
  if (!(m.z >= 0.0 && m.z <= 5.0)) bad("z", "must be in [0, 5] m above the floor");
  if (!model.onChair(m.x, m.y)) {
    std::ostringstream msg;
    msg << "mount (" << m.x << ", " << m.y << ") is off the chair's footprint and placement perimeter";
    bad("x", msg.str());
  }
}

std::vector<SensorMount> SensorConfig::parse(const std::string& text, const std::string& file,
                                             const WheelchairModel& model) {
  ConfigReader top(file, ConfigReader::parse(text, file));
  top.allowOnly({"sensors"});
  std::vector<ConfigReader> items = top.list("sensors");
  if (items.empty()) top.fail("sensors", "the list is empty: give at least one sensor");
  std::vector<SensorMount> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < items.size(); ++i) {
    SensorMount m = readMount(items[i], model, static_cast<int>(i));
    validate(m, model, file, items[i].path());
    if (!names.insert(m.name).second) items[i].fail("name", "duplicate sensor name '" + m.name + "'");
    out.push_back(m);
  }
  return out;
}

std::vector<SensorMount> SensorConfig::load(const std::string& file, const WheelchairModel& model) {
  return parse(ConfigReader::readText(file), file, model);
}

std::string SensorConfig::toYaml(const std::vector<SensorMount>& mounts) {
  std::ostringstream out;
  out << std::setprecision(10) << "sensors:\n";
  for (const SensorMount& m : mounts) {
    out << "  - name: " << m.name << "\n"
        << "    x: " << m.x << "\n"
        << "    y: " << m.y << "\n"
        << "    z: " << m.z << "\n"
        << "    yaw_deg: " << m.yaw / kDeg << "\n"
        << "    fov_deg: " << m.fov / kDeg << "\n"
        << "    min_range: " << m.min_range << "\n"
        << "    max_range: " << m.max_range << "\n"
        << "    beams: " << m.beams << "\n"
        << "    rate_hz: " << m.rate_hz << "\n"
        << "    noise_std: " << m.noise_std << "\n";
  }
  return out.str();
}

}  // namespace wheelchair_hw
