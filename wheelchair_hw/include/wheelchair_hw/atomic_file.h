#pragma once

#include <string>

namespace wheelchair_hw {

// Writes a file so that readers see either the old or the complete new
// content: data goes to "<path>.tmp.<pid>", is flushed, then renamed.
class AtomicFile {
 public:
  // Throws std::runtime_error naming the path on any I/O error.
  static void write(const std::string& path, const std::string& content);
};

}  // namespace wheelchair_hw
