#pragma once

#include <string>

namespace wheelchair_hw {

// mkdir -p: creates `dir` and its missing parents. Throws std::runtime_error
// naming the path when one cannot be created or `dir` is not a directory.
void makeDirectories(const std::string& dir);

}  // namespace wheelchair_hw
