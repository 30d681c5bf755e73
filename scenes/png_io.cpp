#include "scenes/png_io.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

namespace rappids {
namespace {

// libpng reports errors through a callback that must not return. We never
// throw through libpng's C frames: the callback stores the message and
// longjmps back to the setjmp point in the calling function, which throws.
struct PngErrorState {
  std::string message;
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  if (state != nullptr) state->message = msg != nullptr ? msg : "unknown libpng error";
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr open_file(const std::string& path, const char* mode) {
  FilePtr f(std::fopen(path.c_str(), mode));
  if (!f) {
    throw std::runtime_error("cannot open '" + path + "' (" + (mode[0] == 'w' ? "write" : "read") +
                             "): " + std::strerror(errno));
  }
  return f;
}

// Writes rows (each `row_bytes` long) with the given colour type / bit depth.
// Kept free of C++ objects with destructors between setjmp and longjmp.
void write_png(const std::string& path, int width, int height, int color_type, int bit_depth,
               const std::vector<png_bytep>& rows) {
  FilePtr file = open_file(path, "wb");
  PngErrorState err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  if (png == nullptr) throw std::runtime_error("cannot write '" + path + "': png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("cannot write '" + path + "': png_create_info_struct failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot write '" + path + "': " + err.message);
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);  // fast; depth images compress well anyway
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::FILE* raw = file.release();
  if (std::fclose(raw) != 0) throw std::runtime_error("cannot write '" + path + "': close failed");
}

}  // namespace

void write_png_rgb8(const std::string& path, int width, int height, const std::uint8_t* rgb) {
  if (width <= 0 || height <= 0)
    throw std::runtime_error("cannot write '" + path + "': bad size " + std::to_string(width) + "x" +
                             std::to_string(height));
  if (rgb == nullptr) throw std::runtime_error("cannot write '" + path + "': null pixel data");
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int r = 0; r < height; ++r)
    rows[r] = const_cast<png_bytep>(rgb + static_cast<std::size_t>(r) * width * 3);
  write_png(path, width, height, PNG_COLOR_TYPE_RGB, 8, rows);
}

void write_png_gray16(const std::string& path, const DepthImage& image) {
  if (image.width <= 0 || image.height <= 0)
    throw std::runtime_error("cannot write '" + path + "': bad size " + std::to_string(image.width) + "x" +
                             std::to_string(image.height));
  if (image.mm.size() != static_cast<std::size_t>(image.width) * image.height)
    throw std::runtime_error("cannot write '" + path + "': DepthImage.mm has " + std::to_string(image.mm.size()) +
                             " values, expected width*height");
  // PNG stores 16-bit samples big-endian; convert explicitly (portable).
  std::vector<std::uint8_t> bytes(image.mm.size() * 2);
  for (std::size_t k = 0; k < image.mm.size(); ++k) {
    bytes[2 * k] = static_cast<std::uint8_t>(image.mm[k] >> 8);
    bytes[2 * k + 1] = static_cast<std::uint8_t>(image.mm[k] & 0xFF);
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int r = 0; r < image.height; ++r) rows[r] = bytes.data() + static_cast<std::size_t>(r) * image.width * 2;
  write_png(path, image.width, image.height, PNG_COLOR_TYPE_GRAY, 16, rows);
}

DepthImage read_png_gray16(const std::string& path) {
  FilePtr file = open_file(path, "rb");
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw std::runtime_error("cannot read '" + path + "': not a PNG file");
  PngErrorState err;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  if (png == nullptr) throw std::runtime_error("cannot read '" + path + "': png_create_read_struct failed");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error("cannot read '" + path + "': png_create_info_struct failed");
  }
  // Locals are not modified between setjmp and a possible longjmp (their
  // values would be indeterminate): everything the reading fills in lives in
  // a heap block reached through an unmodified pointer.
  struct ReadState {
    png_uint_32 w = 0, h = 0;
    std::vector<std::uint8_t> bytes;
    std::vector<png_bytep> rows;
    std::string format_error;
  };
  const auto st = std::make_unique<ReadState>();
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("cannot read '" + path + "': " + err.message);
  }
  png_init_io(png, file.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  st->w = png_get_image_width(png, info);
  st->h = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  if (color_type != PNG_COLOR_TYPE_GRAY || bit_depth != 16) {
    st->format_error = "expected 16-bit grayscale, got colour type " + std::to_string(color_type) +
                       " with bit depth " + std::to_string(bit_depth);
  } else if (st->w == 0 || st->h == 0 || st->w > (1u << 15) || st->h > (1u << 15)) {
    st->format_error = "unsupported size " + std::to_string(st->w) + "x" + std::to_string(st->h);
  } else {
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    st->bytes.resize(static_cast<std::size_t>(st->w) * st->h * 2);
    st->rows.resize(st->h);
    for (png_uint_32 r = 0; r < st->h; ++r) st->rows[r] = st->bytes.data() + static_cast<std::size_t>(r) * st->w * 2;
    png_read_image(png, st->rows.data());
    png_read_end(png, nullptr);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!st->format_error.empty()) throw std::runtime_error("cannot read '" + path + "': " + st->format_error);
  DepthImage image(static_cast<int>(st->w), static_cast<int>(st->h));
  for (std::size_t k = 0; k < image.mm.size(); ++k)
    image.mm[k] = static_cast<std::uint16_t>((st->bytes[2 * k] << 8) | st->bytes[2 * k + 1]);
  return image;
}

}  // namespace rappids
