#include "wheelchair_hw/json_object.h"

#include <cmath>
#include <cstdio>

namespace wheelchair_hw {

std::string JsonObject::quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string JsonObject::number(double value, const char* format) {
  if (!std::isfinite(value)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, value);
  return buf;
}

void JsonObject::key(const std::string& name) {
  if (!body_.empty()) body_ += ", ";
  body_ += quote(name) + ": ";
}

JsonObject& JsonObject::add(const std::string& name, double value, const char* format) {
  key(name);
  body_ += number(value, format);
  return *this;
}

JsonObject& JsonObject::add(const std::string& name, int64_t value) {
  key(name);
  body_ += std::to_string(value);
  return *this;
}

JsonObject& JsonObject::add(const std::string& name, uint64_t value) {
  key(name);
  body_ += std::to_string(value);
  return *this;
}

JsonObject& JsonObject::add(const std::string& name, bool value) {
  key(name);
  body_ += value ? "true" : "false";
  return *this;
}

JsonObject& JsonObject::add(const std::string& name, const std::string& value) {
  key(name);
  body_ += quote(value);
  return *this;
}

JsonObject& JsonObject::add(const std::string& name, const std::vector<double>& values, const char* format) {
  key(name);
  body_ += "[";
  for (std::size_t i = 0; i < values.size(); ++i) body_ += (i ? ", " : "") + number(values[i], format);
  body_ += "]";
  return *this;
}

JsonObject& JsonObject::addRaw(const std::string& name, const std::string& json) {
  key(name);
  body_ += json;
  return *this;
}

}  // namespace wheelchair_hw
