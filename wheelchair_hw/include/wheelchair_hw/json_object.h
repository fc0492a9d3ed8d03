#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wheelchair_hw {

// Builds one JSON object, key by key in the order given: what every tool
// prints as its last stdout line. Non-finite numbers become null.
class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value, const char* format = "%.6g");
  JsonObject& add(const std::string& key, int value) { return add(key, static_cast<int64_t>(value)); }
  JsonObject& add(const std::string& key, int64_t value);
  JsonObject& add(const std::string& key, uint64_t value);
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonObject& add(const std::string& key, const std::vector<double>& values, const char* format = "%.6g");
  // A value that is already JSON (e.g. a nested object's str()).
  JsonObject& addRaw(const std::string& key, const std::string& json);

  std::string str() const { return "{" + body_ + "}"; }

  static std::string quote(const std::string& text);
  static std::string number(double value, const char* format = "%.6g");

 private:
  void key(const std::string& name);
  std::string body_;
};

}  // namespace wheelchair_hw
