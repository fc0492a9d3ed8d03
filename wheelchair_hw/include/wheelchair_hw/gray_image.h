#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wheelchair_hw {

// An 8-bit grey image, row 0 at the top (as stored in image files).
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;
};

// Reads and writes PGM (P2/P5) and PNG images. Errors are ConfigErrors naming
// the file and the byte offset or field.
class ImageFile {
 public:
  static GrayImage read(const std::string& path);
  static GrayImage readPgm(const std::string& path);
  static GrayImage readPng(const std::string& path);
  // Binary P5 PGM, written atomically.
  static void writePgm(const GrayImage& image, const std::string& path);
  // 8-bit RGB PNG, written atomically; rgb has 3 bytes per pixel.
  static void writeRgbPng(int width, int height, const std::vector<uint8_t>& rgb, const std::string& path);
};

}  // namespace wheelchair_hw
