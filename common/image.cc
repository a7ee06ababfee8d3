#include "common/image.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace barn {
namespace {

void AppendU32(std::string& out, uint32_t v) {
  out.push_back(static_cast<char>(v >> 24));
  out.push_back(static_cast<char>(v >> 16));
  out.push_back(static_cast<char>(v >> 8));
  out.push_back(static_cast<char>(v));
}

void AppendChunk(std::string& out, const char* type, const std::string& data) {
  AppendU32(out, static_cast<uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  AppendU32(out, static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()),
                                             static_cast<uInt>(body.size()))));
}

}  // namespace

Image::Image(int width, int height, Rgb background)
    : width_(width), height_(height), pixels_(static_cast<size_t>(width) * height, background) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
}

void Image::Set(int x, int y, Rgb color) {
  if (x >= 0 && x < width_ && y >= 0 && y < height_)
    pixels_[static_cast<size_t>(y) * width_ + x] = color;
}

void Image::FillCircle(double cx, double cy, double radius, Rgb color) {
  const int x0 = static_cast<int>(std::floor(cx - radius)),
            x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius)),
            y1 = static_cast<int>(std::ceil(cy + radius));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= radius * radius) Set(x, y, color);
    }
  }
}

void Image::DrawLine(double x0, double y0, double x1, double y1, double width, Rgb color) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    FillCircle(x0 + t * (x1 - x0), y0 + t * (y1 - y0), std::max(0.5, width / 2), color);
  }
}

void Image::FillRect(double x0, double y0, double x1, double y1, Rgb color) {
  for (int y = static_cast<int>(std::floor(std::min(y0, y1))); y < std::ceil(std::max(y0, y1));
       ++y) {
    for (int x = static_cast<int>(std::floor(std::min(x0, x1))); x < std::ceil(std::max(x0, x1));
         ++x) {
      Set(x, y, color);
    }
  }
}

std::string Image::RgbBytes() const {
  std::string bytes;
  bytes.reserve(pixels_.size() * 3);
  for (const Rgb& p : pixels_) {
    bytes.push_back(static_cast<char>(p.r));
    bytes.push_back(static_cast<char>(p.g));
    bytes.push_back(static_cast<char>(p.b));
  }
  return bytes;
}

std::string Image::EncodePng() const {
  std::string raw;
  raw.reserve(static_cast<size_t>(height_) * (1 + 3 * width_));
  for (int y = 0; y < height_; ++y) {
    raw.push_back(0);  // filter type: none
    for (int x = 0; x < width_; ++x) {
      const Rgb p = At(x, y);
      raw.push_back(static_cast<char>(p.r));
      raw.push_back(static_cast<char>(p.g));
      raw.push_back(static_cast<char>(p.b));
    }
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(compressed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(compressed.data()), &compressed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                6) != Z_OK) {
    throw std::runtime_error("PNG compression failed");
  }
  compressed.resize(compressed_size);
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  AppendU32(header, static_cast<uint32_t>(width_));
  AppendU32(header, static_cast<uint32_t>(height_));
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB, no interlace
  AppendChunk(png, "IHDR", header);
  AppendChunk(png, "IDAT", compressed);
  AppendChunk(png, "IEND", "");
  return png;
}

void Image::WritePng(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const std::string png = EncodePng();
  out.write(png.data(), static_cast<std::streamsize>(png.size()));
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace barn
