// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "image.hpp"

#include <zlib.h>
#include <surfel_nav/errors.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <unordered_map>

namespace surfel_nav::tools {

Image::Image(int width, int height, Rgb fill) : w_(std::max(1, width)), h_(std::max(1, height)) {
  // Filled by every core, a band each: a fresh page's first touch costs microseconds on a virtual machine, and a
  // picture of 1000 x 1000 pixels has 730 of them.
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  px_.reset(new std::uint8_t[3 * n]);
  const auto band = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      px_[3 * i] = fill.r;
      px_[3 * i + 1] = fill.g;
      px_[3 * i + 2] = fill.b;
    }
  };
  const std::size_t bands = std::clamp<std::size_t>(3 * n >> 20, 1, 8);  // a band a MiB
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < bands;) band(n * k / bands, n * (k + 1) / bands);
  };
  std::vector<std::thread> workers;
  try {
    for (std::size_t t = 1; t < std::min<std::size_t>(bands, std::thread::hardware_concurrency()); ++t)
      workers.emplace_back(work);
  } catch (const std::system_error&) {  // no thread to be had: this one fills the rest
  }
  work();
  for (std::thread& w : workers) w.join();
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
  std::uint8_t* const o = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
  const auto mix = [a](std::uint8_t from, std::uint8_t to) {  // rounded half up: the values are >= 0
    return static_cast<std::uint8_t>(from + (to - from) * a + 0.5);
  };
  o[0] = mix(o[0], c.r);
  o[1] = mix(o[1], c.g);
  o[2] = mix(o[2], c.b);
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
  const double reach2 = (r + 0.5) * (r + 0.5);  // pixels farther than r + 0.5 are not covered
  for (int y = std::max(0, by0); y <= std::min(h_ - 1, by1); ++y) {
    for (int x = std::max(0, bx0); x <= std::min(w_ - 1, bx1); ++x) {
      const double px = x + 0.5, py = y + 0.5;
      double t = len2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = px - (x0 + t * dx), ey = py - (y0 + t * dy), d2 = ex * ex + ey * ey;
      if (d2 < reach2) blend(x, y, c, std::min(1.0, r + 0.5 - std::sqrt(d2)));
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

namespace {

void putBigEndian32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xff));
}

void putChunk(std::string& out, const char type[4], const std::string& data) {
  putBigEndian32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t at = out.size();
  out.append(type, 4);
  out += data;
  putBigEndian32(out, static_cast<std::uint32_t>(
                          crc32(0, reinterpret_cast<const Bytef*>(out.data() + at), static_cast<uInt>(out.size() - at))));
}

/// A raw deflate stream at zlib's fastest level, reset for each part it deflates (its 270 kB of state are
/// allocated once a thread, not once a part).
class Deflater {
public:
  Deflater() {
    if (deflateInit2(&z_, 1, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw std::runtime_error("zlib initialisation failed");
  }
  ~Deflater() { deflateEnd(&z_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  /// Rows [y0, y1) of `row_bytes` bytes each, every row after its filter byte (0: none). Ends on a byte boundary
  /// (a sync flush) unless `last`, which ends the stream. `adler`: the Adler-32 of the bytes deflated.
  std::string rows(const std::uint8_t* rows, std::size_t row_bytes, int y0, int y1, bool last, uLong& adler) {
    if (deflateReset(&z_) != Z_OK) throw std::runtime_error("zlib stream error");
    std::string out;
    adler = adler32(0, nullptr, 0);
    const Bytef filter_none = 0;
    for (int y = y0; y < y1; ++y) {
      const Bytef* row = rows + static_cast<std::size_t>(y) * row_bytes;
      put(out, &filter_none, 1, Z_NO_FLUSH);
      put(out, row, row_bytes, Z_NO_FLUSH);
      adler = adler32(adler, &filter_none, 1);
      adler = adler32_z(adler, row, row_bytes);
    }
    put(out, nullptr, 0, last ? Z_FINISH : Z_SYNC_FLUSH);
    return out;
  }

private:
  void put(std::string& out, const Bytef* in, std::size_t n, int flush) {
    z_.next_in = const_cast<Bytef*>(in);
    z_.avail_in = static_cast<uInt>(n);
    do {
      z_.next_out = buf_;
      z_.avail_out = sizeof buf_;
      if (deflate(&z_, flush) == Z_STREAM_ERROR) throw std::runtime_error("zlib stream error");
      out.append(reinterpret_cast<const char*>(buf_), sizeof buf_ - z_.avail_out);
    } while (z_.avail_out == 0 || z_.avail_in > 0);
  }

  z_stream z_{};
  Bytef buf_[1 << 16];
};

/// The zlib stream of a PNG's image data: the rows in parts of about 256 kB (their number set by the picture's
/// size alone, so the file does not depend on the machine), deflated on every core and joined as one stream
/// (each part but the last ends on a byte boundary; the Adler-32 of the whole from the parts'), as pigz does.
std::string zlibRows(const std::uint8_t* rows, std::size_t row_bytes, int h) {
  constexpr std::size_t kBytesPerPart = 256 * 1024;
  const int parts = static_cast<int>(std::clamp<std::size_t>(row_bytes * h / kBytesPerPart, 1, std::max(1, h)));
  const auto first_row = [&](int k) { return static_cast<int>(static_cast<std::int64_t>(h) * k / parts); };
  std::vector<std::string> deflated(static_cast<std::size_t>(parts));
  std::vector<uLong> adlers(static_cast<std::size_t>(parts));
  std::atomic<int> next{0};
  const int threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, parts);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  const auto work = [&](int t) {
    try {
      Deflater deflater;
      for (int k; (k = next.fetch_add(1)) < parts;)
        deflated[k] = deflater.rows(rows, row_bytes, first_row(k), first_row(k + 1), k + 1 == parts, adlers[k]);
    } catch (...) {
      errors[t] = std::current_exception();
      next = parts;  // the others stop too
    }
  };
  std::vector<std::thread> workers;
  try {
    for (int t = 1; t < threads; ++t) workers.emplace_back(work, t);
  } catch (const std::system_error&) {  // no thread to be had: this one deflates the rest
  }
  work(0);
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  std::string z = {static_cast<char>(0x78), static_cast<char>(0x01)};  // deflate, 32 KiB window, fastest level
  uLong adler = adlers[0];
  for (int k = 0; k < parts; ++k) {
    z += deflated[k];
    const std::size_t part_rows = static_cast<std::size_t>(first_row(k + 1) - first_row(k));
    if (k > 0) adler = adler32_combine(adler, adlers[k], static_cast<z_off_t>(part_rows * (row_bytes + 1)));
  }
  putBigEndian32(z, static_cast<std::uint32_t>(adler));
  return z;
}

}  // namespace

void Image::savePng(const std::string& path) const {
  std::vector<std::uint8_t> palette;  // r, g, b of each entry
  std::unordered_map<std::uint32_t, std::uint8_t> index;
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  const auto key = [&](std::size_t i) {
    return static_cast<std::uint32_t>(px_[3 * i] << 16 | px_[3 * i + 1] << 8 | px_[3 * i + 2]);
  };
  for (std::size_t i = 0, last = ~std::size_t{0}; i < n; ++i) {  // runs of one colour are the rule
    if (last != ~std::size_t{0} && key(i) == key(last)) continue;
    last = i;
    if (index.count(key(i))) continue;
    if (palette.size() == 3 * 256) {
      palette.clear();
      break;
    }
    index.emplace(key(i), static_cast<std::uint8_t>(palette.size() / 3));
    palette.insert(palette.end(), &px_[3 * i], &px_[3 * i] + 3);
  }
  std::unique_ptr<std::uint8_t[]> indices;  // written only for an indexed picture (fresh memory costs)
  if (!palette.empty()) {
    indices.reset(new std::uint8_t[n]);
    std::uint8_t at = 0;
    for (std::size_t i = 0; i < n; ++i) indices[i] = i > 0 && key(i) == key(i - 1) ? at : (at = index.at(key(i)));
  }
  const bool indexed = !palette.empty();
  // Flat colours: no row filter, and zlib's fastest level. Measured on the bridge demo's plan.png (1106 x 1222
  // RGB): 0.04 s and 222 kB at level 4, against 0.13 s and 204 kB with libpng's adaptive filters at level 6;
  // then, on a map picture of the bridge scene (best of 15), 0.025-0.029 s and 195 kB at level 4 against
  // 0.017 s and 266 kB at level 1 (isprs_samp11_slope_als: 0.018-0.023 s against 0.012-0.013 s), where the
  // picture of a sparse cloud took longer to write than its map to build. The container is written here
  // (signature, IHDR, PLTE, one IDAT, IEND: PNG 1.2, sections 3 and 4) so that the deflating runs on every core.
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  putBigEndian32(ihdr, static_cast<std::uint32_t>(w_));
  putBigEndian32(ihdr, static_cast<std::uint32_t>(h_));
  ihdr += {8, static_cast<char>(indexed ? 3 : 2), 0, 0, 0};  // bit depth, colour type, deflate, filter 0, no interlace
  putChunk(png, "IHDR", ihdr);
  if (indexed) putChunk(png, "PLTE", std::string(palette.begin(), palette.end()));
  try {
    putChunk(png, "IDAT",
             indexed ? zlibRows(indices.get(), static_cast<std::size_t>(w_), h_)
                     : zlibRows(px_.get(), static_cast<std::size_t>(w_) * 3, h_));
  } catch (const std::exception& e) {
    throw IoError("cannot write '" + path + "': " + e.what());
  }
  putChunk(png, "IEND", "");

  const std::string tmp = path + ".tmp";
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) throw IoError("cannot write '" + path + "': " + std::strerror(errno));
  const bool ok = std::fwrite(png.data(), 1, png.size(), fp) == png.size() && std::fflush(fp) == 0;
  if (std::fclose(fp) != 0 || !ok) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + path + "': " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + path + "': " + std::strerror(err));
  }
}

}  // namespace surfel_nav::tools
