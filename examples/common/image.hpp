// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file A small RGB raster with the drawing the pictures need (lines, discs, rectangles, text in a built-in
/// 5x7 bitmap font) and PNG output (deflated by zlib on every core).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace surfel_nav::tools {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Image {
public:
  Image(int width, int height, Rgb fill = {255, 255, 255});

  int width() const { return w_; }
  int height() const { return h_; }
  Rgb get(int x, int y) const;
  void set(int x, int y, Rgb c);                         ///< ignores pixels outside
  void blend(int x, int y, Rgb c, double alpha);         ///< alpha in [0, 1]
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);  ///< inclusive corners
  void rect(int x0, int y0, int x1, int y1, Rgb c);      ///< outline
  void line(double x0, double y0, double x1, double y1, Rgb c, double width = 1.0);
  void disc(double cx, double cy, double radius, Rgb c);
  void ring(double cx, double cy, double radius, double width, Rgb c);

  /// Draws `text` with its top-left corner at (x, y), each font pixel `scale` x `scale`.
  void text(int x, int y, const std::string& text, Rgb c, int scale = 1);
  static int textWidth(const std::string& text, int scale = 1);
  static int textHeight(int scale = 1) { return 7 * scale; }

  /// Writes an 8-bit PNG, indexed when the picture has at most 256 colours, else RGB (through a temporary file,
  /// renamed). The file depends on the pixels alone, not on the number of cores. @throws surfel_nav::IoError.
  void savePng(const std::string& path) const;

private:
  int w_, h_;
  std::unique_ptr<std::uint8_t[]> px_;  // r, g, b of each pixel, row by row
};

/// The 5x7 glyph of `c` (rows top to bottom, bit 4 = leftmost column); '?' for characters it lacks.
const std::uint8_t* glyph(char c);

}  // namespace surfel_nav::tools
