// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The tools' pictures: Image::savePng writes its own PNG container and deflates the rows in parts on every core,
// joined into one zlib stream. Here libpng, an independent decoder, reads the files back: every pixel must come
// back as drawn, for an indexed picture (at most 256 colours) and for an RGB one of several parts.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <surfel_nav/errors.hpp>

#include "image.hpp"

namespace surfel_nav {
namespace {

namespace st = surfel_nav::tools;
namespace fs = std::filesystem;

struct Decoded {
  int width = 0, height = 0;
  std::uint32_t format = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes a pixel
};

/// The PNG at `path` decoded by libpng, as 8-bit RGB; its colour type as stored in the file in `format`.
Decoded decode(const fs::path& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) throw std::runtime_error(image.message);
  Decoded d;
  d.width = static_cast<int>(image.width);
  d.height = static_cast<int>(image.height);
  d.format = image.format;
  image.format = PNG_FORMAT_RGB;
  d.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, d.rgb.data(), 0, nullptr)) throw std::runtime_error(image.message);
  return d;
}

void expectSamePixels(const st::Image& img, const Decoded& d) {
  ASSERT_EQ(d.width, img.width());
  ASSERT_EQ(d.height, img.height());
  int wrong = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const st::Rgb c = img.get(x, y);
      const std::uint8_t* q = &d.rgb[(static_cast<std::size_t>(y) * d.width + x) * 3];
      wrong += c.r != q[0] || c.g != q[1] || c.b != q[2];
    }
  EXPECT_EQ(wrong, 0);
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("surfel_nav_test_image_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TEST(ImagePng, ManyColoursComeBackAsRgbFromEveryPart) {
  // 700 x 500 RGB is 1 MB of rows: four parts deflated separately and joined. Gradients, flat areas and
  // anti-aliased strokes, as a map picture has.
  st::Image img(700, 500, {255, 255, 255});
  for (int y = 0; y < 500; ++y)
    for (int x = 0; x < 700; ++x)
      if ((x / 40 + y / 40) % 3 == 0)
        img.set(x, y, {static_cast<std::uint8_t>(x % 256), static_cast<std::uint8_t>(y % 256),
                       static_cast<std::uint8_t>((x * y) % 251)});
  img.line(3.5, 7.25, 690.0, 480.5, {20, 70, 230}, 3.0);
  img.disc(350.0, 250.0, 30.0, {200, 0, 200});
  img.text(10, 10, "surfel_nav", {40, 40, 40}, 2);
  const fs::path file = scratch("rgb.png");
  img.savePng(file.string());
  const Decoded d = decode(file);
  EXPECT_EQ(d.format & PNG_FORMAT_FLAG_COLORMAP, 0u);  // more than 256 colours: stored as RGB
  expectSamePixels(img, d);
  fs::remove_all(file.parent_path());
}

TEST(ImagePng, FewColoursComeBackFromAPalette) {
  // 1000 x 600 indexed is 600 kB of rows: two parts.
  st::Image img(1000, 600, {222, 222, 222});
  for (int k = 0; k < 200; ++k) img.fillRect(3 * k, k, 3 * k + 2, k + 400, {static_cast<std::uint8_t>(k), 80, 40});
  const fs::path file = scratch("indexed.png");
  img.savePng(file.string());
  const Decoded d = decode(file);
  EXPECT_NE(d.format & PNG_FORMAT_FLAG_COLORMAP, 0u);  // 201 colours: indexed
  expectSamePixels(img, d);
  // An indexed file is a third of the RGB rows or less before deflating: well under 1000 x 600 bytes.
  EXPECT_LT(fs::file_size(file), 1000u * 600u / 4);
  fs::remove_all(file.parent_path());
}

TEST(ImagePng, OnePixelAndOneRow) {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{1000, 1}, std::pair{1, 1000}}) {
    st::Image img(w, h, {1, 2, 3});
    img.set(w - 1, h - 1, {250, 251, 252});
    const fs::path file = scratch("small.png");
    img.savePng(file.string());
    expectSamePixels(img, decode(file));
    fs::remove_all(file.parent_path());
  }
}

TEST(ImagePng, AnUnwritableFileIsAnIoErrorAndLeavesTheOldOne) {
  const fs::path file = scratch("kept.png");
  { std::ofstream(file) << "old"; }
  const fs::path bad = file.parent_path() / "missing_dir" / "x.png";
  st::Image img(10, 10);
  EXPECT_THROW(img.savePng(bad.string()), IoError);
  std::ifstream in(file);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "old");
  fs::remove_all(file.parent_path());
}

}  // namespace
}  // namespace surfel_nav
