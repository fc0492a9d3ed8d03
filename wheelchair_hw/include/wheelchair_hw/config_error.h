#pragma once

#include <stdexcept>
#include <string>

namespace wheelchair_hw {

// A bad configuration or data file: names the file and the key (or byte
// offset / line) so the user can find what to fix.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& what)
      : std::runtime_error(format(file, key, what)), file_(file), key_(key) {}

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  static std::string format(const std::string& file, const std::string& key,
                            const std::string& what) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (!key.empty()) s += ": " + key;
    return s + ": " + what;
  }
  std::string file_;
  std::string key_;
};

}  // namespace wheelchair_hw
