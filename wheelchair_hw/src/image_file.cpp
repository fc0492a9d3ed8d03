#include "wheelchair_hw/gray_image.h"

#include <png.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_error.h"

namespace wheelchair_hw {

using wheelchair_hw::ConfigError;

namespace {
std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open image file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string offsetKey(std::size_t offset) { return "byte " + std::to_string(offset); }

// Reads one header token of a PGM, skipping whitespace and comments.
long pgmNumber(const std::string& data, std::size_t& pos, const std::string& path, const char* what) {
  while (pos < data.size()) {
    if (std::isspace(static_cast<unsigned char>(data[pos]))) {
      ++pos;
    } else if (data[pos] == '#') {
      while (pos < data.size() && data[pos] != '\n') ++pos;
    } else {
      break;
    }
  }
  const std::size_t start = pos;
  long value = 0;
  while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) {
    value = value * 10 + (data[pos] - '0');
    if (value > 100000000) throw ConfigError(path, offsetKey(start), std::string(what) + " is too large");
    ++pos;
  }
  if (pos == start) throw ConfigError(path, offsetKey(start), std::string("expected ") + what);
  return value;
}

struct PngReadState {
  const std::string* data;
  std::size_t pos;
};

void pngRead(png_structp png, png_bytep out, png_size_t length) {
  auto* st = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (st->pos + length > st->data->size()) png_error(png, "truncated PNG data");
  std::memcpy(out, st->data->data() + st->pos, length);
  st->pos += length;
}

void pngWrite(png_structp png, png_bytep in, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(in), length);
}
void pngFlush(png_structp) {}

struct PngError {
  std::string message;
};
void pngErrorHandler(png_structp png, png_const_charp msg) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  err->message = msg;
  longjmp(png_jmpbuf(png), 1);
}
void pngWarningHandler(png_structp, png_const_charp) {}
}  // namespace

GrayImage ImageFile::read(const std::string& path) {
  const std::string data = readAll(path);
  if (data.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, 8) == 0) {
    return readPng(path);
  }
  if (data.size() >= 2 && data[0] == 'P' && (data[1] == '2' || data[1] == '5')) return readPgm(path);
  throw ConfigError(path, offsetKey(0), "not a PGM (P2/P5) or PNG image");
}

GrayImage ImageFile::readPgm(const std::string& path) {
  const std::string data = readAll(path);
  if (data.size() < 2 || data[0] != 'P' || (data[1] != '2' && data[1] != '5')) {
    throw ConfigError(path, offsetKey(0), "not a PGM image (expected magic P2 or P5)");
  }
  const bool binary = data[1] == '5';
  std::size_t pos = 2;
  GrayImage img;
  img.width = static_cast<int>(pgmNumber(data, pos, path, "width"));
  img.height = static_cast<int>(pgmNumber(data, pos, path, "height"));
  const long maxval = pgmNumber(data, pos, path, "maximum grey value");
  if (img.width <= 0 || img.height <= 0) throw ConfigError(path, offsetKey(pos), "image size must be positive");
  if (maxval <= 0 || maxval > 65535) throw ConfigError(path, offsetKey(pos), "maximum grey value must be 1..65535");
  const std::size_t count = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  img.pixels.resize(count);
  auto scale = [maxval](long v) { return static_cast<uint8_t>((v * 255 + maxval / 2) / maxval); };
  if (binary) {
    ++pos;  // the single whitespace after maxval
    const std::size_t bytes = maxval < 256 ? 1 : 2;
    if (data.size() < pos + count * bytes) {
      throw ConfigError(path, offsetKey(data.size()),
                        "truncated pixel data: expected " + std::to_string(count * bytes) + " bytes from byte " +
                            std::to_string(pos));
    }
    for (std::size_t i = 0; i < count; ++i) {
      long v = bytes == 1 ? static_cast<uint8_t>(data[pos + i])
                          : (static_cast<uint8_t>(data[pos + 2 * i]) << 8) | static_cast<uint8_t>(data[pos + 2 * i + 1]);
      if (v > maxval) throw ConfigError(path, offsetKey(pos + i * bytes), "pixel value above maximum");
      img.pixels[i] = scale(v);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t at = pos;
      const long v = pgmNumber(data, pos, path, "pixel value");
      if (v > maxval) throw ConfigError(path, offsetKey(at), "pixel value above maximum");
      img.pixels[i] = scale(v);
    }
  }
  return img;
}

GrayImage ImageFile::readPng(const std::string& path) {
  const std::string data = readAll(path);
  PngError err;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, pngErrorHandler, pngWarningHandler);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw ConfigError(path, "", "out of memory reading PNG");
  PngReadState state{&data, 0};
  GrayImage img;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw ConfigError(path, offsetKey(state.pos), "bad PNG: " + err.message);
  }
  png_set_read_fn(png, &state, pngRead);
  png_read_info(png, info);
  png_set_strip_16(png);
  png_set_palette_to_rgb(png);
  png_set_expand_gray_1_2_4_to_8(png);
  png_set_strip_alpha(png);
  const png_byte colour = png_get_color_type(png, info);
  if (colour & PNG_COLOR_MASK_COLOR) png_set_rgb_to_gray_fixed(png, 1, -1, -1);
  png_read_update_info(png, info);
  img.width = static_cast<int>(png_get_image_width(png, info));
  img.height = static_cast<int>(png_get_image_height(png, info));
  img.pixels.resize(static_cast<std::size_t>(img.width) * img.height);
  rows.resize(img.height);
  for (int y = 0; y < img.height; ++y) rows[y] = img.pixels.data() + static_cast<std::size_t>(y) * img.width;
  png_read_image(png, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

void ImageFile::writePgm(const GrayImage& image, const std::string& path) {
  std::string out = "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size());
  wheelchair_hw::AtomicFile::write(path, out);
}

void ImageFile::writeRgbPng(int width, int height, const std::vector<uint8_t>& rgb, const std::string& path) {
  std::string out;
  PngError err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngErrorHandler, pngWarningHandler);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw std::runtime_error(path + ": out of memory writing PNG");
  std::vector<png_bytep> rows(height);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": PNG encoding failed: " + err.message);
  }
  png_set_write_fn(png, &out, pngWrite, pngFlush);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    rows[y] = const_cast<png_bytep>(rgb.data() + static_cast<std::size_t>(y) * width * 3);
  }
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  wheelchair_hw::AtomicFile::write(path, out);
}

}  // namespace wheelchair_hw
