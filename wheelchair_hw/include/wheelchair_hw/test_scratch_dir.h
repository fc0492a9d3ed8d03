#pragma once

// For tests: one scratch folder per test process under /tmp, removed when the
// tests end (kept when KEEP_TEST_OUTPUT is set, for a look afterwards).

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace wheelchair_hw {
namespace testing {

class ScratchCleanup : public ::testing::Environment {
 public:
  explicit ScratchCleanup(std::string root) : root_(std::move(root)) {}
  void TearDown() override {
    if (std::getenv("KEEP_TEST_OUTPUT") == nullptr) {
      std::error_code ignored;
      std::filesystem::remove_all(root_, ignored);
    }
  }

 private:
  std::string root_;
};

// The process's scratch folder.
inline const std::string& scratchRoot() {
  static const std::string root = [] {
    char tmpl[] = "/tmp/wheelchair_testXXXXXX";
    const char* dir = mkdtemp(tmpl);
    if (!dir) std::abort();
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup(dir));
    return std::string(dir);
  }();
  return root;
}

// A fresh, empty folder inside it.
inline std::string scratchDir() {
  static int n = 0;
  const std::string dir = scratchRoot() + "/" + std::to_string(n++);
  ::mkdir(dir.c_str(), 0755);
  return dir;
}

}  // namespace testing
}  // namespace wheelchair_hw
