#pragma once
// PNG files through libpng: 8-bit RGB images (previews, figures) and 16-bit
// grayscale depth images (uint16 millimetres, as RealSense tools store them).
// Every function throws std::runtime_error naming the path on failure.
#include <cstdint>
#include <string>

#include "scenes/camera_model.hpp"

namespace rappids {

/// Writes an 8-bit RGB PNG. `rgb` holds width*height*3 bytes, row-major,
/// top row first, channels R, G, B. Requires width, height > 0.
void write_png_rgb8(const std::string& path, int width, int height, const std::uint8_t* rgb);

/// Writes `image` as a 16-bit grayscale PNG (bit depth 16, big-endian samples
/// as the PNG standard requires); the sample value is the depth in mm.
void write_png_gray16(const std::string& path, const DepthImage& image);

/// Reads a grayscale PNG written by write_png_gray16 (or any 16-bit
/// grayscale PNG without alpha). Other formats are rejected with an error.
DepthImage read_png_gray16(const std::string& path);

}  // namespace rappids
