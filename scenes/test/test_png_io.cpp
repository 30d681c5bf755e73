// PNG I/O: exact 16-bit round trip, standard-conformant encoding (checked by
// parsing the file's bytes independently of libpng), and errors naming the path.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>
#include <zlib.h>

#include "scenes/png_io.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("rappids_test_png_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// Decodes an unfiltered-or-filtered non-interlaced PNG by hand: returns IHDR
// fields and the inflated, unfiltered scanlines. Independent of libpng.
struct RawPng {
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  std::vector<std::uint8_t> pixels;  // unfiltered sample bytes, row-major
};

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

RawPng decode_by_hand(const std::vector<std::uint8_t>& file) {
  RawPng out;
  EXPECT_GE(file.size(), 8u);
  const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  for (int k = 0; k < 8; ++k) EXPECT_EQ(file[k], sig[k]);
  std::vector<std::uint8_t> idat;
  std::size_t pos = 8;
  while (pos + 8 <= file.size()) {
    const std::uint32_t len = be32(&file[pos]);
    const std::string type(file.begin() + pos + 4, file.begin() + pos + 8);
    const std::uint8_t* data = &file[pos + 8];
    if (type == "IHDR") {
      out.width = be32(data);
      out.height = be32(data + 4);
      out.bit_depth = data[8];
      out.color_type = data[9];
      EXPECT_EQ(data[12], 0) << "interlaced";
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + len);
    }
    pos += 12 + len;
  }
  const int channels = out.color_type == 2 ? 3 : 1;
  const std::size_t bpp = static_cast<std::size_t>(channels) * out.bit_depth / 8;
  const std::size_t stride = bpp * out.width;
  std::vector<std::uint8_t> inflated((stride + 1) * out.height);
  uLongf n = inflated.size();
  EXPECT_EQ(uncompress(inflated.data(), &n, idat.data(), idat.size()), Z_OK);
  EXPECT_EQ(n, inflated.size());
  out.pixels.assign(stride * out.height, 0);
  for (std::uint32_t r = 0; r < out.height; ++r) {
    const int filter = inflated[r * (stride + 1)];
    const std::uint8_t* in = &inflated[r * (stride + 1) + 1];
    std::uint8_t* cur = &out.pixels[r * stride];
    const std::uint8_t* prev = r > 0 ? &out.pixels[(r - 1) * stride] : nullptr;
    for (std::size_t k = 0; k < stride; ++k) {
      const int a = k >= bpp ? cur[k - bpp] : 0, b = prev ? prev[k] : 0, c = (prev && k >= bpp) ? prev[k - bpp] : 0;
      int pred = 0;
      switch (filter) {
        case 0: pred = 0; break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: pred = paeth(a, b, c); break;
        default: ADD_FAILURE() << "bad filter " << filter;
      }
      cur[k] = static_cast<std::uint8_t>(in[k] + pred);
    }
  }
  return out;
}

DepthImage random_depth(int w, int h, std::uint64_t seed) {
  DepthImage img(w, h);
  Rng rng(seed);
  for (auto& v : img.mm) v = static_cast<std::uint16_t>(rng.next_u64() & 0xFFFF);
  img.mm[0] = 0;
  img.mm[1] = 0xFFFF;
  img.mm[2] = 0x0100;  // distinguishes byte orders
  return img;
}

TEST(PngIo, Gray16RoundTripIsExact) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {7, 3}, {640, 480}}) {
    DepthImage img = random_depth(std::max(w, 3), h, 42 + w);
    const std::string path = temp_path("roundtrip.png");
    write_png_gray16(path, img);
    const DepthImage back = read_png_gray16(path);
    ASSERT_EQ(back.width, img.width);
    ASSERT_EQ(back.height, img.height);
    EXPECT_EQ(back.mm, img.mm);
  }
}

TEST(PngIo, Gray16IsStandard16BitBigEndian) {
  const DepthImage img = random_depth(13, 5, 7);
  const std::string path = temp_path("standard16.png");
  write_png_gray16(path, img);
  const RawPng raw = decode_by_hand(read_bytes(path));
  EXPECT_EQ(raw.width, 13u);
  EXPECT_EQ(raw.height, 5u);
  EXPECT_EQ(raw.bit_depth, 16);
  EXPECT_EQ(raw.color_type, 0);  // grayscale
  ASSERT_EQ(raw.pixels.size(), img.mm.size() * 2);
  for (std::size_t k = 0; k < img.mm.size(); ++k) {
    const int value = (raw.pixels[2 * k] << 8) | raw.pixels[2 * k + 1];  // big-endian
    ASSERT_EQ(value, img.mm[k]) << "sample " << k;
  }
}

TEST(PngIo, Rgb8MatchesInput) {
  const int w = 9, h = 4;
  std::vector<std::uint8_t> rgb(w * h * 3);
  Rng rng(3);
  for (auto& b : rgb) b = static_cast<std::uint8_t>(rng.next_u64());
  const std::string path = temp_path("rgb.png");
  write_png_rgb8(path, w, h, rgb.data());
  const RawPng raw = decode_by_hand(read_bytes(path));
  EXPECT_EQ(raw.width, 9u);
  EXPECT_EQ(raw.height, 4u);
  EXPECT_EQ(raw.bit_depth, 8);
  EXPECT_EQ(raw.color_type, 2);
  EXPECT_EQ(raw.pixels, rgb);
}

TEST(PngIo, ReadingRgbAsGray16IsRejected) {
  std::vector<std::uint8_t> rgb(2 * 2 * 3, 100);
  const std::string path = temp_path("rgb_not_gray.png");
  write_png_rgb8(path, 2, 2, rgb.data());
  try {
    read_png_gray16(path);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(PngIo, ErrorsNameThePath) {
  const std::string missing = temp_path("does_not_exist_dir") + "/x/missing.png";
  try {
    read_png_gray16(missing);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  try {
    write_png_gray16(missing, DepthImage(2, 2));
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  // A file that is not a PNG, and a truncated PNG.
  const std::string junk = temp_path("junk.png");
  { std::ofstream(junk) << "definitely not a png"; }
  EXPECT_THROW(read_png_gray16(junk), std::runtime_error);
  const std::string good = temp_path("to_truncate.png");
  write_png_gray16(good, random_depth(64, 64, 1));
  auto bytes = read_bytes(good);
  bytes.resize(bytes.size() / 2);
  const std::string truncated = temp_path("truncated.png");
  { std::ofstream f(truncated, std::ios::binary); f.write(reinterpret_cast<const char*>(bytes.data()), bytes.size()); }
  try {
    read_png_gray16(truncated);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(truncated), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_png_gray16(temp_path("empty.png"), DepthImage()), std::runtime_error);
}

}  // namespace
}  // namespace rappids
