// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "image.hpp"

#include <png.h>
#include <surfel_nav/errors.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_map>

namespace surfel_nav::tools {

Image::Image(int width, int height, Rgb fill) : w_(std::max(1, width)), h_(std::max(1, height)) {
  px_.resize(static_cast<std::size_t>(w_) * h_ * 3);
  for (std::size_t i = 0; i < px_.size(); i += 3) {
    px_[i] = fill.r;
    px_[i + 1] = fill.g;
    px_[i + 2] = fill.b;
  }
}

Rgb Image::get(int x, int y) const {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return {};
  const std::size_t i = (static_cast<std::size_t>(y) * w_ + x) * 3;
  return {px_[i], px_[i + 1], px_[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  const std::size_t i = (static_cast<std::size_t>(y) * w_ + x) * 3;
  px_[i] = c.r;
  px_[i + 1] = c.g;
  px_[i + 2] = c.b;
}

void Image::blend(int x, int y, Rgb c, double a) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_ || a <= 0.0) return;
  a = std::min(1.0, a);
  const Rgb o = get(x, y);
  const auto mix = [a](std::uint8_t from, std::uint8_t to) {
    return static_cast<std::uint8_t>(std::lround(from + (to - from) * a));
  };
  set(x, y, {mix(o.r, c.r), mix(o.g, c.g), mix(o.b, c.b)});
}

void Image::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  for (int y = std::max(0, y0); y <= std::min(h_ - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(w_ - 1, x1); ++x) set(x, y, c);
}

void Image::rect(int x0, int y0, int x1, int y1, Rgb c) {
  fillRect(x0, y0, x1, y0, c);
  fillRect(x0, y1, x1, y1, c);
  fillRect(x0, y0, x0, y1, c);
  fillRect(x1, y0, x1, y1, c);
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c, double width) {
  // Anti-aliased thick segment: coverage from the distance of each pixel centre to the segment.
  const double r = 0.5 * width;
  const int bx0 = static_cast<int>(std::floor(std::min(x0, x1) - r - 1)),
            bx1 = static_cast<int>(std::ceil(std::max(x0, x1) + r + 1));
  const int by0 = static_cast<int>(std::floor(std::min(y0, y1) - r - 1)),
            by1 = static_cast<int>(std::ceil(std::max(y0, y1) + r + 1));
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (int y = std::max(0, by0); y <= std::min(h_ - 1, by1); ++y) {
    for (int x = std::max(0, bx0); x <= std::min(w_ - 1, bx1); ++x) {
      const double px = x + 0.5, py = y + 0.5;
      double t = len2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double d = std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
      blend(x, y, c, std::clamp(r + 0.5 - d, 0.0, 1.0));
    }
  }
}

void Image::disc(double cx, double cy, double radius, Rgb c) {
  for (int y = static_cast<int>(std::floor(cy - radius - 1)); y <= static_cast<int>(std::ceil(cy + radius + 1)); ++y)
    for (int x = static_cast<int>(std::floor(cx - radius - 1)); x <= static_cast<int>(std::ceil(cx + radius + 1));
         ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      blend(x, y, c, std::clamp(radius + 0.5 - d, 0.0, 1.0));
    }
}

void Image::ring(double cx, double cy, double radius, double width, Rgb c) {
  for (int y = static_cast<int>(std::floor(cy - radius - width)); y <= static_cast<int>(std::ceil(cy + radius + width));
       ++y)
    for (int x = static_cast<int>(std::floor(cx - radius - width));
         x <= static_cast<int>(std::ceil(cx + radius + width)); ++x) {
      const double d = std::abs(std::hypot(x + 0.5 - cx, y + 0.5 - cy) - radius);
      blend(x, y, c, std::clamp(0.5 * width + 0.5 - d, 0.0, 1.0));
    }
}

void Image::text(int x, int y, const std::string& s, Rgb c, int scale) {
  int cx = x;
  for (char ch : s) {
    const std::uint8_t* g = glyph(ch);
    for (int r = 0; r < 7; ++r)
      for (int col = 0; col < 5; ++col)
        if (g[r] & (1u << (4 - col)))
          fillRect(cx + col * scale, y + r * scale, cx + (col + 1) * scale - 1, y + (r + 1) * scale - 1, c);
    cx += 6 * scale;
  }
}

int Image::textWidth(const std::string& s, int scale) {
  return s.empty() ? 0 : static_cast<int>(s.size()) * 6 * scale - scale;
}

void Image::savePng(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) throw IoError("cannot write '" + path + "': " + std::strerror(errno));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + path + "': libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + path + "': libpng error");
  }
  // An indexed (palette) PNG when the picture has at most 256 colours: a third of the size or less.
  std::vector<png_color> palette;
  std::vector<std::uint8_t> indices;
  {
    std::unordered_map<std::uint32_t, std::uint8_t> index;
    indices.resize(static_cast<std::size_t>(w_) * h_);
    std::uint32_t last_key = ~0u;  // runs of one colour are the rule: look each run up once
    std::uint8_t last_index = 0;
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const std::uint32_t key = (px_[3 * i] << 16) | (px_[3 * i + 1] << 8) | px_[3 * i + 2];
      if (key != last_key) {
        auto it = index.find(key);
        if (it == index.end()) {
          if (palette.size() == 256) {
            palette.clear();
            break;
          }
          it = index.emplace(key, static_cast<std::uint8_t>(palette.size())).first;
          palette.push_back({px_[3 * i], px_[3 * i + 1], px_[3 * i + 2]});
        }
        last_key = key;
        last_index = it->second;
      }
      indices[i] = last_index;
    }
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w_), static_cast<png_uint_32>(h_), 8,
               palette.empty() ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  // Flat colours: no row filter, and zlib's fastest level. Measured on the bridge demo's plan.png (1106 x 1222
  // RGB): 0.04 s and 222 kB at level 4, against 0.13 s and 204 kB with libpng's adaptive filters at level 6;
  // then, on a map picture of the bridge scene (best of 15), 0.025-0.029 s and 195 kB at level 4 against
  // 0.017 s and 266 kB at level 1 (isprs_samp11_slope_als: 0.018-0.023 s against 0.012-0.013 s), where the
  // picture of a sparse cloud took longer to write than its map to build.
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_compression_level(png, 1);
  png_write_info(png, info);
  for (int y = 0; y < h_; ++y) {
    if (palette.empty())
      png_write_row(png, const_cast<png_bytep>(px_.data() + static_cast<std::size_t>(y) * w_ * 3));
    else
      png_write_row(png, indices.data() + static_cast<std::size_t>(y) * w_);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool ok = std::fflush(fp) == 0;
  if (std::fclose(fp) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + path + "': " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + path + "': " + std::strerror(errno));
  }
}

}  // namespace surfel_nav::tools
