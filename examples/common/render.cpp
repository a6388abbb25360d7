// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "render.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <system_error>
#include <thread>
#include <vector>

#include <surfel_nav/io/map_io.hpp>

namespace surfel_nav::tools {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{40, 40, 40};
constexpr Rgb kFrame{120, 120, 120};
constexpr Rgb kNoSurface{222, 222, 222};
constexpr Rgb kNoHeadroomRgb{140, 80, 200};  // ceilings: non-traversable for want of headroom (violet)
constexpr Rgb kPath{20, 70, 230};
constexpr Rgb kStart{0, 150, 255};
constexpr Rgb kGoal{200, 0, 200};
constexpr Rgb kOtherLayer{150, 150, 150};

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s == "-0" || s == "-0.0") s = s.substr(1);
  return s;
}

/// The largest "nice" length (1, 2 or 5 x 10^k) not above `v`.
double niceFloor(double v) {
  if (!(v > 0.0)) return 1.0;
  const double mag = std::pow(10.0, std::floor(std::log10(v)));
  for (const double m : {5.0, 2.0, 1.0})
    if (m * mag <= v * (1 + 1e-9)) return m * mag;
  return mag;
}

/// A "nice" step (1, 2 or 5 x 10^k) giving about `target` steps over `span`.
double niceStep(double span, double target) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

int decimalsFor(double step) { return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9)); }

Rgb scale(Rgb c, double f) {
  const auto s = [f](std::uint8_t v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v * f), 0L, 255L)); };
  return {s(c.r), s(c.g), s(c.b)};
}

Rgb mix(Rgb a, Rgb b, double t) {
  const auto m = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * t));
  };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

/// The top-down grid of the map: which surfel is the lowest and the highest surface at each pixel.
struct Raster {
  double x0 = 0, y1 = 0, m_per_px = 1;  // world x of the left edge, y of the top edge, metres per pixel
  int w = 1, h = 1;
  // SurfacePoint::kNone where none. Not vectors: each row is first written by the core that queries it, so that
  // the fresh pages are faulted in on every core (a page's first touch costs microseconds on a virtual machine).
  std::unique_ptr<std::uint32_t[]> ground, upper;
  bool has_upper = false;

  std::size_t cells() const { return static_cast<std::size_t>(w) * h; }

  double worldX(double px) const { return x0 + px * m_per_px; }
  double worldY(double py) const { return y1 - py * m_per_px; }
  double pixelX(double x) const { return (x - x0) / m_per_px; }
  double pixelY(double y) const { return (y1 - y) / m_per_px; }
};

/// Whether the upper surfaces hold a real second layer (a deck, a floor above a floor): some traversable upper
/// surface at least 1 m across, not just the thin tops of walls and cliff edges over the ground.
bool hasWideUpperSurface(const Raster& r, const std::function<bool(std::uint32_t)>& traversable) {
  const int k = std::max(1, static_cast<int>(std::lround(0.5 / r.m_per_px)));
  std::vector<std::uint8_t> mask(r.cells(), 0), rows(r.cells(), 0);
  for (std::size_t i = 0; i < r.cells(); ++i)
    mask[i] = r.upper[i] != SurfacePoint::kNone && (!traversable || traversable(r.upper[i]));
  // Erosion by a (2k+1)^2 square, separably: a pixel survives if its whole row window, then column window, is set.
  for (int y = 0; y < r.h; ++y) {
    int run = 0;
    for (int x = 0; x < r.w; ++x) {
      run = mask[static_cast<std::size_t>(y) * r.w + x] ? run + 1 : 0;
      if (run >= 2 * k + 1) rows[static_cast<std::size_t>(y) * r.w + x - k] = 1;
    }
  }
  for (int x = 0; x < r.w; ++x) {
    int run = 0;
    for (int y = 0; y < r.h; ++y) {
      run = rows[static_cast<std::size_t>(y) * r.w + x] ? run + 1 : 0;
      if (run >= 2 * k + 1) return true;
    }
  }
  return false;
}

Raster rasterise(const SurfelMap& map, int max_panel_px) {
  Raster r;
  const Eigen::AlignedBox3d box = map.bounds();
  const double reach = map.params().surfaceReach();
  double xmin = box.min().x() - reach, xmax = box.max().x() + reach;
  double ymin = box.min().y() - reach, ymax = box.max().y() + reach;
  if (map.empty()) xmin = ymin = 0, xmax = ymax = 1;
  const double span = std::max(xmax - xmin, ymax - ymin);
  r.m_per_px = std::max(span / std::max(50, max_panel_px),
                        0.5 * map.params().sampling_voxel_m);  // no finer than half the surfel spacing
  r.w = std::max(1, static_cast<int>(std::ceil((xmax - xmin) / r.m_per_px)));
  r.h = std::max(1, static_cast<int>(std::ceil((ymax - ymin) / r.m_per_px)));
  r.x0 = 0.5 * (xmin + xmax) - 0.5 * r.w * r.m_per_px;
  r.y1 = 0.5 * (ymin + ymax) + 0.5 * r.h * r.m_per_px;
  r.ground.reset(new std::uint32_t[r.cells()]);  // uninitialised: every cell is written below
  r.upper.reset(new std::uint32_t[r.cells()]);
  // One surface query per pixel, the rows handed out one at a time to the cores (the map's const queries are
  // thread-safe; every pixel is its own, so the picture does not depend on the thread count).
  std::atomic<int> next_row{0};
  const auto rows = [&] {
    std::vector<SurfacePoint> layers;  // one per thread, reused for every pixel
    for (int j; (j = next_row.fetch_add(1, std::memory_order_relaxed)) < r.h;)
      for (int i = 0; i < r.w; ++i) {
        map.layersAt(r.worldX(i + 0.5), r.worldY(j + 0.5), layers);
        const std::size_t k = static_cast<std::size_t>(j) * r.w + i;
        r.ground[k] = layers.empty() ? SurfacePoint::kNone : layers.front().surfel;
        r.upper[k] = layers.size() >= 2 ? layers.back().surfel : SurfacePoint::kNone;
      }
  };
  const int threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  const auto guarded = [&](int t) {
    try {
      rows();
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();  // rethrown on this thread below
    }
  };
  std::vector<std::thread> workers;
  try {
    for (int t = 1; t < threads; ++t) workers.emplace_back(guarded, t);
  } catch (const std::system_error&) {  // no thread to be had: fewer draw the rows
  }
  guarded(0);
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  r.has_upper = std::any_of(r.upper.get(), r.upper.get() + r.cells(),
                            [](std::uint32_t u) { return u != SurfacePoint::kNone; });
  return r;
}

struct Panel {
  int x = 0, y = 0;  // top-left pixel of the raster inside the image
  std::string title;
  bool upper = false;
};

void drawAxes(Image& img, const Panel& p, const Raster& r) {
  img.rect(p.x - 1, p.y - 1, p.x + r.w, p.y + r.h, kFrame);
  const double step = niceStep(std::max(r.w, r.h) * r.m_per_px, 8.0);
  const int dec = decimalsFor(step);
  // x ticks below, y ticks to the left; world coordinates in metres.
  for (double x = std::ceil(r.worldX(0) / step) * step; x <= r.worldX(r.w); x += step) {
    const int px = p.x + static_cast<int>(std::lround(r.pixelX(x)));
    img.fillRect(px, p.y + r.h, px, p.y + r.h + 3, kFrame);
    const std::string s = fmt(x, dec);
    img.text(px - Image::textWidth(s) / 2, p.y + r.h + 6, s, kInk);
  }
  for (double y = std::ceil(r.worldY(r.h) / step) * step; y <= r.worldY(0); y += step) {
    const int py = p.y + static_cast<int>(std::lround(r.pixelY(y)));
    img.fillRect(p.x - 4, py, p.x - 1, py, kFrame);
    const std::string s = fmt(y, dec);
    img.text(p.x - 7 - Image::textWidth(s), py - 3, s, kInk);
  }
  img.text(p.x + r.w - Image::textWidth("x [m]"), p.y + r.h + 16, "x [m]", kInk);
  img.text(p.x - 40, p.y - 11, "y [m]", kInk);
  img.text(p.x + 30, p.y - 12, p.title, kInk);
  // Scale bar, lower left inside the panel.
  const double target = 0.2 * r.w * r.m_per_px;
  const double len = niceFloor(target);
  const int len_px = std::max(1, static_cast<int>(std::lround(len / r.m_per_px)));
  const std::string label = fmt(len, decimalsFor(len)) + " m";
  const int bx = p.x + 8, by = p.y + r.h - 10;
  const int box_w = std::max(len_px, Image::textWidth(label)) + 8;
  if (box_w + 16 < r.w && r.h > 40) {
    for (int y = by - 14; y <= by + 6; ++y)
      for (int x = bx - 4; x <= bx - 4 + box_w; ++x) img.blend(x, y, kWhite, 0.8);
    img.fillRect(bx, by, bx + len_px, by + 2, kInk);
    img.fillRect(bx, by - 3, bx, by + 2, kInk);
    img.fillRect(bx + len_px, by - 3, bx + len_px, by + 2, kInk);
    img.text(bx, by - 12, label, kInk);
  }
}

/// Index of the layer of `layers` (sorted by height) nearest to z.
std::size_t nearestLayer(const std::vector<SurfacePoint>& layers, double z) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < layers.size(); ++k)
    if (std::abs(layers[k].position.z() - z) < std::abs(layers[best].position.z() - z)) best = k;
  return best;
}

void drawProfile(Image& img, int x0, int y0, int w, int h, const SurfelMap& map, const PathOverlay& o,
                 double max_cost) {
  std::string title = "elevation along the path (z of the robot's reference point; grey: other surfaces)";
  if (Image::textWidth(title) > w) title = "elevation along the path (grey: other surfaces)";
  if (Image::textWidth(title) > w) title = "elevation along the path";
  img.text(x0, y0 - 12, title, kInk);
  img.rect(x0 - 1, y0 - 1, x0 + w, y0 + h, kFrame);
  if (o.states.size() < 2) {
    img.text(x0 + 10, y0 + h / 2 - 3, "no path", kInk);
    return;
  }
  std::vector<double> s(o.states.size(), 0.0);
  for (std::size_t k = 1; k < o.states.size(); ++k)
    s[k] = s[k - 1] + (o.states[k].head<3>() - o.states[k - 1].head<3>()).norm();
  // Other surfaces under and over the path (e.g. the deck above the road), sampled along it.
  std::vector<std::pair<double, double>> others;
  double zmin = o.states[0][2], zmax = zmin;
  for (std::size_t k = 0; k < o.states.size(); ++k) {
    zmin = std::min(zmin, o.states[k][2]);
    zmax = std::max(zmax, o.states[k][2]);
    const auto layers = map.layersAt(o.states[k][0], o.states[k][1]);
    if (layers.size() < 2) continue;
    const std::size_t on = nearestLayer(layers, o.states[k][2]);
    for (std::size_t l = 0; l < layers.size(); ++l)
      if (l != on) others.emplace_back(s[k], layers[l].position.z());
  }
  for (const auto& [d, z] : others) {
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  if (zmax - zmin < 1.0) {
    const double c = 0.5 * (zmin + zmax);
    zmin = c - 0.5;
    zmax = c + 0.5;
  }
  const double pad = 0.08 * (zmax - zmin);
  zmin -= pad;
  zmax += pad;
  const double total = std::max(s.back(), 1e-6);
  const auto px = [&](double d) { return x0 + d / total * (w - 1); };
  const auto py = [&](double z) { return y0 + (zmax - z) / (zmax - zmin) * (h - 1); };
  // Grid and ticks.
  const double zs = niceStep(zmax - zmin, 5.0), ds = niceStep(total, 8.0);
  for (double z = std::ceil(zmin / zs) * zs; z <= zmax; z += zs) {
    const int y = static_cast<int>(std::lround(py(z)));
    for (int x = x0; x < x0 + w; x += 4) img.set(x, y, {205, 205, 205});
    const std::string l = fmt(z, decimalsFor(zs));
    img.text(x0 - 7 - Image::textWidth(l), y - 3, l, kInk);
  }
  for (double d = 0.0; d <= total + 1e-9; d += ds) {
    const int x = static_cast<int>(std::lround(px(d)));
    img.fillRect(x, y0 + h, x, y0 + h + 3, kFrame);
    const std::string l = fmt(d, decimalsFor(ds));
    img.text(x - Image::textWidth(l) / 2, y0 + h + 6, l, kInk);
  }
  img.text(x0 + w - Image::textWidth("distance along the path [m]"), y0 + h + 16, "distance along the path [m]", kInk);
  img.text(x0 - 40, y0 - 1, "z [m]", kInk);
  for (const auto& [d, z] : others) img.disc(px(d), py(z), 1.2, kOtherLayer);
  for (std::size_t k = 1; k < o.states.size(); ++k) {
    const double c = k < o.costs.size() ? o.costs[k] : 0.0;
    const bool t = k < o.traversable.size() ? o.traversable[k] : true;
    img.line(px(s[k - 1]), py(o.states[k - 1][2]), px(s[k]), py(o.states[k][2]), scale(costRgb(c, max_cost, t), 0.85),
             3.0);
  }
  img.disc(px(0), py(o.states.front()[2]), 4, kStart);
  img.disc(px(total), py(o.states.back()[2]), 4, kGoal);
}

void drawLegend(Image& img, int x, int y, double max_cost, bool with_path, bool hatched) {
  img.text(x, y, "cost", kInk);
  const int bar_h = 160, bar_w = 16, top = y + 16;
  for (int j = 0; j < bar_h; ++j) {
    const double c = max_cost * (1.0 - static_cast<double>(j) / (bar_h - 1));
    img.fillRect(x, top + j, x + bar_w - 1, top + j, costRgb(c, max_cost, true));
  }
  img.rect(x - 1, top - 1, x + bar_w, top + bar_h, kFrame);
  for (int k = 0; k <= 4; ++k) {
    const int ty = top + static_cast<int>(std::lround((bar_h - 1) * (1.0 - k / 4.0)));
    img.fillRect(x + bar_w, ty, x + bar_w + 3, ty, kFrame);
    img.text(x + bar_w + 6, ty - 3, fmt(max_cost * k / 4.0, max_cost >= 20 ? 0 : 2), kInk);
  }
  int ly = top + bar_h + 14;
  const auto swatch = [&](Rgb c, const std::string& label) {
    img.fillRect(x, ly, x + bar_w - 1, ly + 9, c);
    img.rect(x - 1, ly - 1, x + bar_w, ly + 10, kFrame);
    img.text(x + bar_w + 6, ly + 1, label, kInk);
    ly += 18;
  };
  swatch(costRgb(max_cost, max_cost, false), "non-traversable");
  swatch(kNoHeadroomRgb, "no headroom");
  swatch(kNoSurface, "no surface");
  if (hatched) {
    for (int j = 0; j <= 9; ++j)
      for (int i = 0; i < bar_w; ++i) img.set(x + i, ly + j, (i + j) % 5 == 0 ? mix(kWhite, kInk, 0.45) : kWhite);
    img.rect(x - 1, ly - 1, x + bar_w, ly + 10, kFrame);
    img.text(x + bar_w + 6, ly + 1, "surface above", kInk);
    ly += 18;
  }
  if (with_path) {
    img.line(x, ly + 5, x + bar_w, ly + 5, kWhite, 5.0);
    img.line(x, ly + 5, x + bar_w, ly + 5, kPath, 3.0);
    img.text(x + bar_w + 6, ly + 1, "path", kInk);
    ly += 18;
    img.disc(x + bar_w / 2.0, ly + 5, 5, kStart);
    img.text(x + bar_w + 6, ly + 1, "start", kInk);
    ly += 18;
    img.disc(x + bar_w / 2.0, ly + 5, 5, kGoal);
    img.text(x + bar_w + 6, ly + 1, "goal", kInk);
  }
}

}  // namespace

Rgb costRgb(double cost, double max_cost, bool traversable) {
  Surfel s;
  s.cost = static_cast<float>(cost);
  s.failed = traversable ? 0 : kTiltFailed;
  const auto c = costColor(s, max_cost);
  return {c[0], c[1], c[2]};
}

Image renderMap(const SurfelMap& map, const MapLook& look, const PathOverlay* overlay) {
  const Raster r = rasterise(map, look.max_panel_px);
  const bool two = r.has_upper && hasWideUpperSurface(r, look.traversable);
  const bool stacked = r.w >= r.h;  // wide maps: panels one above the other
  const int left = 52, gap_y = 44, gap_x = 60, top = 40, legend_w = 130;
  std::vector<Panel> panels;
  panels.push_back({left, top, two ? "lowest surface" : "surface", false});
  if (two) {
    std::string t = "upper surfaces (the top one where surfaces overlap; faded: a single surface)";
    if (Image::textWidth(t) > r.w - 40) t = "upper surfaces (faded: single surface)";
    if (Image::textWidth(t) > r.w - 40) t = "upper surfaces";
    if (stacked)
      panels.push_back({left, top + r.h + gap_y, t, true});
    else
      panels.push_back({left + r.w + gap_x, top, t, true});
  }
  const int panels_w = (two && !stacked) ? 2 * r.w + gap_x : r.w;
  const int panels_h = (two && stacked) ? 2 * r.h + gap_y : r.h;
  const bool profile = overlay != nullptr;
  const int profile_h = 150, profile_top = top + panels_h + 54;
  const int legend_h = overlay ? 328 : 274;
  const int title_scale = Image::textWidth(look.title, 2) <= panels_w + legend_w ? 2 : 1;
  const int width = std::max(left + panels_w + 24 + legend_w, left + Image::textWidth(look.title, title_scale) + 10);
  const int height = std::max(top + legend_h, profile ? profile_top + profile_h + 30 : top + panels_h + 30);
  Image img(width, height, kWhite);
  // Costs in 64 steps: the eye cannot tell finer ones apart, and the picture compresses far better.
  const double step = look.max_cost / 64.0;
  const auto surfelColor = [&](std::uint32_t i) {
    if (look.failed && (look.failed(i) & kNoHeadroom)) return kNoHeadroomRgb;
    return costRgb(std::round(look.cost(i) / step) * step, look.max_cost, !look.traversable || look.traversable(i));
  };
  // Each surfel's colour and its faded one once (a surfel covers several pixels of each panel).
  std::vector<Rgb> colors(map.size()), faded(map.size());
  std::vector<char> colored(map.size(), 0);
  const auto color = [&](std::uint32_t i) {
    if (!colored[i]) {
      colors[i] = surfelColor(i);
      faded[i] = mix(colors[i], kWhite, 0.78);  // single-layer ground on the upper panel
      colored[i] = 1;
    }
    return colors[i];
  };
  const auto fadedColor = [&](std::uint32_t i) {
    color(i);
    return faded[i];
  };
  img.text(left, title_scale == 2 ? 10 : 14, look.title, kInk, title_scale);

  for (const Panel& p : panels) {
    for (int j = 0; j < r.h; ++j)
      for (int i = 0; i < r.w; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * r.w + i;
        const std::uint32_t g = r.ground[k], u = r.upper[k];
        Rgb c = kNoSurface;
        if (!p.upper) {
          if (g != SurfacePoint::kNone) c = color(g);
        } else if (u != SurfacePoint::kNone) {
          c = color(u);
        } else if (g != SurfacePoint::kNone) {
          c = fadedColor(g);
        }
        // One panel only: hatch where another surface lies above (trees, thin overhangs, wall tops).
        if (!two && u != SurfacePoint::kNone && (i + j) % 5 == 0) c = mix(c, kInk, 0.45);
        img.set(p.x + i, p.y + j, c);
      }
    drawAxes(img, p, r);
  }

  if (overlay) {
    const PathOverlay& o = *overlay;
    // Which panel each state belongs to: the lowest surface, or an upper one where surfaces overlap.
    std::vector<bool> up(o.states.size(), false);
    for (std::size_t k = 0; k < o.states.size(); ++k) {
      const auto layers = map.layersAt(o.states[k][0], o.states[k][1]);
      up[k] = two && layers.size() >= 2 && nearestLayer(layers, o.states[k][2]) > 0;
    }
    const auto onUpper = [&](const Eigen::Vector3d& p) {
      const auto layers = map.layersAt(p.x(), p.y());
      return two && layers.size() >= 2 && nearestLayer(layers, p.z()) > 0;
    };
    for (const Panel& p : panels) {
      const auto X = [&](double x) { return p.x + r.pixelX(x); };
      const auto Y = [&](double y) { return p.y + r.pixelY(y); };
      for (int pass = 0; pass < 3; ++pass) {
        for (std::size_t k = 1; k < o.states.size(); ++k) {
          const bool here = !two || up[k] == p.upper || up[k - 1] == p.upper;
          const double x0 = X(o.states[k - 1][0]), y0 = Y(o.states[k - 1][1]), x1 = X(o.states[k][0]),
                       y1 = Y(o.states[k][1]);
          if (pass == 0 && here) img.line(x0, y0, x1, y1, kWhite, 5.5);
          if (pass == 1 && here) img.line(x0, y0, x1, y1, kPath, 3.0);
          if (pass == 2 && !here)
            img.line(x0, y0, x1, y1, mix(kPath, kWhite, 0.45), 1.2);  // on the other panel's layer
        }
      }
      const auto marker = [&](const Eigen::Vector3d& q, Rgb c, const std::string& letter) {
        const bool here = !two || onUpper(q) == p.upper;
        const double cx = X(q.x()), cy = Y(q.y());
        if (here) {
          img.disc(cx, cy, 8, kWhite);
          img.disc(cx, cy, 6.5, c);
          img.text(static_cast<int>(std::lround(cx)) - 2, static_cast<int>(std::lround(cy)) - 3, letter, kWhite);
        } else {
          img.ring(cx, cy, 6, 1.5, c);
        }
      };
      marker(o.start, kStart, "S");
      marker(o.goal, kGoal, "G");
    }
    drawProfile(img, left, profile_top, panels_w, profile_h, map, o, look.max_cost);
  }
  drawLegend(img, left + panels_w + 24, top, look.max_cost, overlay != nullptr, r.has_upper && !two);
  return img;
}

}  // namespace surfel_nav::tools
