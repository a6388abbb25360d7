// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/scenes/scenes.hpp"

#include "surfel_nav/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <random>
#include <sstream>

namespace surfel_nav {
namespace {

// Conventions of every scene: z is up, metres; surfaces are sampled on a regular x-y grid at the requested spacing
// with Gaussian noise of kSurfaceNoiseM on z; vertical walls, which a LiDAR sees at grazing angles, are sampled at
// twice the spacing (noise along the wall normal) and undersides of decks at three times. The geometry of a scene
// never depends on the seed; the seed only drives the noise (and the rubble / roughness that is noise by design).
// Queries' z values are the noise-free surface height.

constexpr double kPi = 3.14159265358979323846;
constexpr double kSurfaceNoiseM = 0.01;

double radians(double deg) { return deg * kPi / 180.0; }

std::string fmt(double v, int decimals) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

/// Uniform and Gaussian variates built only from raw mt19937_64 output (whose sequence the standard fixes), so
/// every standard library gives the same bits; std::normal_distribution would not.
class Rng {
public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Standard normal by Box-Muller; the second variate of each pair is kept for the next call.
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Axis-aligned rectangle in x-y (bounds inclusive).
struct Rect {
  double x0, x1, y0, y1;
  bool contains(double x, double y, double tol = 1e-9) const {
    return x >= x0 - tol && x <= x1 + tol && y >= y0 - tol && y <= y1 + tol;
  }
  /// Horizontal distance from (x, y) to the rectangle (0 inside).
  double distance(double x, double y) const {
    const double dx = std::max({x0 - x, 0.0, x - x1});
    const double dy = std::max({y0 - y, 0.0, y - y1});
    return std::hypot(dx, dy);
  }
};

/// Number of grid samples from a to b inclusive at `step` (the last one at or just before b).
long gridCount(double a, double b, double step) {
  if (b < a) return 0;
  return static_cast<long>(std::floor((b - a) / step + 1e-9)) + 1;
}

/// Accumulates a scene's points; every sample goes through the one Rng, in a fixed order.
class CloudBuilder {
public:
  CloudBuilder(std::uint64_t seed, double spacing) : rng(seed), spacing(spacing) {}

  Rng rng;
  const double spacing;  ///< Surface spacing [m].
  std::vector<Eigen::Vector3d> points;

  double wallStep() const { return 2.0 * spacing; }
  double undersideStep() const { return 3.0 * spacing; }

  /// Samples z = height(x, y) on the grid x0 + i*step, y0 + j*step over `r`, where keep(x, y); adds z noise.
  template <class Height, class Keep>
  void heightField(const Rect& r, double step, Height&& height, Keep&& keep, double sigma = kSurfaceNoiseM) {
    const long nx = gridCount(r.x0, r.x1, step);
    const long ny = gridCount(r.y0, r.y1, step);
    for (long i = 0; i < nx; ++i) {
      const double x = r.x0 + static_cast<double>(i) * step;
      for (long j = 0; j < ny; ++j) {
        const double y = r.y0 + static_cast<double>(j) * step;
        if (!keep(x, y)) continue;
        const double z = height(x, y);
        points.emplace_back(x, y, z + sigma * rng.gaussian());
      }
    }
  }

  /// Horizontal plane z over `r`.
  void plane(const Rect& r, double step, double z) {
    heightField(
        r, step, [z](double, double) { return z; }, [](double, double) { return true; });
  }

  /// Vertical wall standing on segment a-b, from zlo(x, y) to zhi(x, y). Both z ends are left out: the surfaces the
  /// wall joins sample them. Noise is along the wall's horizontal normal.
  template <class Lo, class Hi>
  void wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, Lo&& zlo, Hi&& zhi) {
    wallWhere(a, b, step, zlo, zhi, [](double, double, double) { return true; });
  }

  /// Wall between constant heights.
  void wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, double zlo, double zhi) {
    wall(
        a, b, step, [zlo](double, double) { return zlo; }, [zhi](double, double) { return zhi; });
  }

  /// Wall as wall(), leaving out the samples where !keep(x, y, z) (e.g. where a slab joins it); a left-out sample
  /// draws no noise.
  template <class Lo, class Hi, class Keep>
  void wallWhere(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, Lo&& zlo, Hi&& zhi, Keep&& keep) {
    forEachSample(a, b, step, [&](const Eigen::Vector2d& p, const Eigen::Vector2d& normal) {
      const double lo = zlo(p.x(), p.y());
      const double hi = zhi(p.x(), p.y());
      const long nz = static_cast<long>(std::ceil((hi - lo) / step - 1e-9));
      for (long k = 1; k < nz; ++k) {
        const double z = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(nz);
        if (!keep(p.x(), p.y(), z)) continue;
        const Eigen::Vector2d q = p + normal * (kSurfaceNoiseM * rng.gaussian());
        points.emplace_back(q.x(), q.y(), z);
      }
    });
  }

  /// Vertical wall on the circle of radius r about the origin, angles t0..t1 (t1 > t0; `closed`: a full circle,
  /// t1 not sampled again), from zlo(t) to zhi(t) (both ends left out), where keep(t, z). Noise is radial.
  template <class Lo, class Hi, class Keep>
  void arcWall(double r, double t0, double t1, bool closed, double step, Lo&& zlo, Hi&& zhi, Keep&& keep) {
    const long ns = std::max(1L, static_cast<long>(std::ceil(r * (t1 - t0) / step - 1e-9)));
    for (long s = 0; s <= (closed ? ns - 1 : ns); ++s) {
      const double t = t0 + (t1 - t0) * static_cast<double>(s) / static_cast<double>(ns);
      const double lo = zlo(t);
      const double hi = zhi(t);
      const long nz = static_cast<long>(std::ceil((hi - lo) / step - 1e-9));
      for (long k = 1; k < nz; ++k) {
        const double z = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(nz);
        if (!keep(t, z)) continue;
        const double rr = r + kSurfaceNoiseM * rng.gaussian();
        points.emplace_back(rr * std::cos(t), rr * std::sin(t), z);
      }
    }
  }

  /// Horizontal line of points at height z from a to b (a rail), noise along the horizontal normal.
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, double z) {
    forEachSample(a, b, step, [&](const Eigen::Vector2d& p, const Eigen::Vector2d& normal) {
      const Eigen::Vector2d q = p + normal * (kSurfaceNoiseM * rng.gaussian());
      points.emplace_back(q.x(), q.y(), z);
    });
  }

  /// Calls f(p, normal) at the samples of segment a-b, at most `step` apart, both ends included; normal is the
  /// segment's horizontal unit normal. A segment of zero length has no samples.
  template <class F>
  static void forEachSample(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, F&& f) {
    const Eigen::Vector2d d = b - a;
    const double length = d.norm();
    if (!(length > 0.0)) return;
    const Eigen::Vector2d normal(-d.y() / length, d.x() / length);
    const long ns = std::max(1L, static_cast<long>(std::ceil(length / step - 1e-9)));
    for (long s = 0; s <= ns; ++s) f(a + d * (static_cast<double>(s) / static_cast<double>(ns)), normal);
  }

  /// Closed box standing on z0 over `r`, `height` tall: its top (at the spacing) and its four sides (walls). The
  /// surface under it is the caller's to leave out.
  void box(const Rect& r, double z0, double height) {
    plane(r, spacing, z0 + height);
    const Eigen::Vector2d c[4] = {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
    for (int i = 0; i < 4; ++i) wall(c[i], c[(i + 1) % 4], wallStep(), z0, z0 + height);
  }

  /// Square column of side `side` centred at (cx, cy) from z0 to z1: its four faces only.
  void column(double cx, double cy, double side, double z0, double z1) {
    const double h = side / 2.0;
    const Eigen::Vector2d c[4] = {{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}};
    for (int i = 0; i < 4; ++i) wall(c[i], c[(i + 1) % 4], wallStep(), z0, z1);
  }
};

auto always() {
  return [](double, double) { return true; };
}

SceneQuery query(std::string name, double sx, double sy, double sz, double syaw, double gx, double gy, double gz,
                 double gyaw, bool solvable, std::string why) {
  SceneQuery q;
  q.name = std::move(name);
  q.start = Eigen::Vector4d(sx, sy, sz, syaw);
  q.goal = Eigen::Vector4d(gx, gy, gz, gyaw);
  q.solvable = solvable;
  q.why = std::move(why);
  return q;
}

Scene finish(std::string name, std::string description, CloudBuilder& b, std::vector<SceneQuery> queries) {
  Scene scene;
  scene.name = std::move(name);
  scene.description = std::move(description);
  scene.points = std::move(b.points);
  scene.queries = std::move(queries);
  return scene;
}

// ----------------------------------------------------------------------------------------------------------------

Scene flatScene(std::uint64_t seed, double s) {
  CloudBuilder b(seed, s);
  b.plane({-20.0, 20.0, -20.0, 20.0}, s, 0.0);
  return finish("flat", "40 m x 40 m plane z = 0 (x, y in [-20, 20]).", b,
                {query("across", -15.0, 0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0, true,
                       "Baseline: a straight 30 m drive over a flat plane.")});
}

/// Shared by ramp_gentle and ramp_steep: ground z = 0 over x in [-30, 30], y in [-15, 15]; a 16 m wide block
/// (|y| <= 8, x >= 0) rises along a ramp over x in [0, 15] to a plateau over x in [15, 30]. The block's sides are
/// vertical cliffs, so the ramp is the only way up.
Scene rampScene(const std::string& name, double angle_deg, std::uint64_t seed, double s) {
  constexpr double kHalfWidth = 8.0, kRampEnd = 15.0, kPlateauEnd = 30.0;
  const double slope = std::tan(radians(angle_deg));
  const double plateau_z = kRampEnd * slope;
  const auto block_z = [=](double x, double) { return std::clamp(x, 0.0, kRampEnd) * slope; };
  const auto in_block = [=](double x, double y) { return x >= 0.0 && std::abs(y) <= kHalfWidth + 1e-9; };

  CloudBuilder b(seed, s);
  b.heightField(
      {-30.0, kPlateauEnd, -15.0, 15.0}, s, [&](double x, double y) { return in_block(x, y) ? block_z(x, y) : 0.0; },
      always());
  for (const double side : {-kHalfWidth, kHalfWidth})
    b.wall(
        {0.0, side}, {kPlateauEnd, side}, b.wallStep(), [](double, double) { return 0.0; }, block_z);

  const bool solvable = angle_deg <= 20.0;
  const std::string z = fmt(plateau_z, 3);
  const std::string description =
      "Ground z = 0 (x in [-30, 30], y in [-15, 15]); block |y| <= 8, x >= 0: " + fmt(angle_deg, 0) +
      " deg ramp over x in [0, 15] up to a plateau z = " + z +
      " over x in [15, 30]; the block's sides are vertical cliffs (sampled as walls), the ramp is the only way up.";
  const std::string deg = fmt(angle_deg, 0) + " deg";
  const std::string why_front = solvable ? "A " + deg + " ramp is within the 20 deg tilt limit."
                                         : "The only way up is a " + deg + " ramp, above the 20 deg tilt limit.";
  const std::string why_side = solvable ? "The cliff by the plateau is not climbable: the path detours via the ramp."
                                        : "Neither the cliff nor the " + deg + " ramp is climbable.";
  return finish(
      name, description, b,
      {query("ground_to_plateau", -20.0, 0.0, 0.0, 0.0, 25.0, 0.0, plateau_z, 0.0, solvable, why_front),
       query("beside_cliff_to_plateau", 22.0, 12.0, 0.0, kPi, 25.0, 0.0, plateau_z, 0.0, solvable, why_side)});
}

Scene rampGentleScene(std::uint64_t seed, double s) { return rampScene("ramp_gentle", 10.0, seed, s); }
Scene rampSteepScene(std::uint64_t seed, double s) { return rampScene("ramp_steep", 30.0, seed, s); }

/// Rolling terrain: two sinusoid products, a long wave and three Gaussian bumps; max slope under 10 deg.
double hillsHeight(double x, double y) {
  const double w = 2.0 * kPi;
  const auto bump = [](double x, double y, double cx, double cy, double a, double sigma) {
    return a * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2.0 * sigma * sigma));
  };
  return 0.85 * std::sin(w * x / 70.0 + 0.4) * std::sin(w * y / 85.0 + 1.2) +
         0.6 * std::cos(w * (x + 0.6 * y) / 120.0) + 0.35 * std::sin(w * (0.8 * x - y) / 45.0 + 2.0) +
         bump(x, y, 35.0, -25.0, 1.8, 16.0) - bump(x, y, -40.0, 30.0, 1.3, 14.0) + bump(x, y, -10.0, 50.0, 1.1, 12.0);
}

Scene hillsScene(std::uint64_t seed, double s) {
  constexpr double kHalf = 80.0;
  constexpr double kMaxPoints = 2.5e6;
  const double n = static_cast<double>(gridCount(-kHalf, kHalf, s));
  const bool coarse = n * n > kMaxPoints;
  const double step = coarse ? 2.0 * s : s;

  CloudBuilder b(seed, s);
  b.heightField({-kHalf, kHalf, -kHalf, kHalf}, step, hillsHeight, always());
  const std::string description =
      "160 m x 160 m rolling hills (x, y in [-80, 80]; sinusoids + Gaussian bumps, z in [-1.8, 2.4], max slope "
      "under 10 deg), sampled at " +
      fmt(step, 3) + " m" + (coarse ? " (2 x spacing_m: at spacing_m it would exceed 2.5 M points)." : ".");
  return finish("hills", description, b,
                {query("southwest_to_northeast", -40.0, -25.0, hillsHeight(-40.0, -25.0), 0.0, 30.0, 20.0,
                       hillsHeight(30.0, 20.0), 0.0, true, "83 m over gentle rolling hills: every slope < 10 deg."),
                 query("northwest_to_southeast", -30.0, 40.0, hillsHeight(-30.0, 40.0), 0.0, 40.0, -10.0,
                       hillsHeight(40.0, -10.0), 0.0, true, "86 m across hills and the large bump: all drivable.")});
}

/// Ground z = 0 with a 3 m deep excavation: floor x in [-10, 10], y in [-8, 8] at z = -3, 60 deg walls covered in
/// rubble, and a 10 deg access ramp (|y| <= 2.5) cut into the ground west of the pit, x in [-27.01, -10].
Scene pitScene(std::uint64_t seed, double s) {
  constexpr double kDepth = 3.0;
  const Rect floor{-10.0, 10.0, -8.0, 8.0};
  const double ramp_slope = std::tan(radians(10.0));
  const double ramp_top = floor.x0 - kDepth / ramp_slope;
  const Rect ramp{ramp_top, floor.x0, -2.5, 2.5};
  const double wall_slope = std::tan(radians(60.0));
  const double crest = kDepth / wall_slope + 0.5;  // rubble band reaches 0.5 m past the top of the pit walls
  const auto ramp_z = [=](double x) { return -(std::clamp(x, ramp.x0, ramp.x1) - ramp_top) * ramp_slope; };
  const auto clean_z = [=](double x, double y) {
    return std::min({0.0, -kDepth + wall_slope * floor.distance(x, y), ramp_z(x) + wall_slope * ramp.distance(x, y)});
  };

  CloudBuilder b(seed, s);
  b.heightField(
      {-40.0, 25.0, -20.0, 20.0}, s,
      [&](double x, double y) {
        const double z = clean_z(x, y);
        const bool on_floor_or_ramp = floor.contains(x, y) || ramp.contains(x, y);
        const bool rubble = !on_floor_or_ramp && (z < 0.0 || floor.distance(x, y) < crest);
        return rubble ? z + b.rng.uniform(-0.15, 0.15) : z;
      },
      always());
  return finish("pit",
                "Ground z = 0 (x in [-40, 25], y in [-20, 20]); pit floor z = -3 over x in [-10, 10], y in [-8, 8]; "
                "60 deg walls with +-0.15 m rubble; the only way in is a 10 deg ramp, |y| <= 2.5, x in [-27.01, -10].",
                b,
                {query("far_side_to_floor", 20.0, 0.0, 0.0, kPi, 0.0, 0.0, -kDepth, 0.0, true,
                       "The steep rubble walls block; the path goes round the pit and down the 10 deg ramp."),
                 query("ramp_to_floor", -35.0, 0.0, 0.0, 0.0, 0.0, 0.0, -kDepth, 0.0, true,
                       "Straight down the 10 deg ramp into the pit.")});
}

/// Road z = 0 over x in [-50, 50], y in [-25, 25]; a bridge along x (|y| <= 3): deck top z = 5 over x in [-10, 10]
/// with its underside at z = 4.3 and the road beneath, reached by 8 deg solid embankment ramps over
/// 10 <= |x| <= 45.58 (no road under them). The deck is 0.7 m thick on purpose: the abutment faces under the deck's
/// ends then stay more than r_s = 0.6 m below the deck top, out of every deck surfel's neighbourhood; a thinner deck
/// puts them into it and the height-difference critic (> 0.5 m) blocks the ramp-to-deck junction.
Scene bridgeScene(std::uint64_t seed, double s) {
  constexpr double kHalfWidth = 3.0, kSpanHalf = 10.0, kDeckZ = 5.0, kUndersideZ = 4.3;
  const double slope = std::tan(radians(8.0));
  const double foot = kSpanHalf + kDeckZ / slope;  // |x| of the ramps' feet
  const auto deck_z = [=](double x, double) {
    return std::max(0.0, kDeckZ - std::max(0.0, std::abs(x) - kSpanHalf) * slope);
  };
  const auto under_embankment = [=](double x, double y) {
    return std::abs(y) <= kHalfWidth + 1e-9 && std::abs(x) >= kSpanHalf - 1e-9 && std::abs(x) <= foot;
  };
  const auto zero = [](double, double) { return 0.0; };

  CloudBuilder b(seed, s);
  // Road.
  b.heightField({-50.0, 50.0, -25.0, 25.0}, s, zero, [&](double x, double y) { return !under_embankment(x, y); });
  // Deck top and ramps.
  b.heightField({-foot, foot, -kHalfWidth, kHalfWidth}, s, deck_z, always());
  // Deck underside, coarser (what a body check sees above the road).
  b.heightField(
      {-kSpanHalf, kSpanHalf, -kHalfWidth, kHalfWidth}, b.undersideStep(), [](double, double) { return kUndersideZ; },
      [](double x, double) { return std::abs(x) < kSpanHalf - 1e-9; });
  for (const double side : {-kHalfWidth, kHalfWidth}) {
    for (const double end : {-1.0, 1.0})  // embankment sides
      b.wall({end * kSpanHalf, side}, {end * foot, side}, b.wallStep(), zero, deck_z);
    b.wall({-kSpanHalf, side}, {kSpanHalf, side}, b.wallStep(), kUndersideZ, kDeckZ);  // deck edge faces
  }
  for (const double end : {-kSpanHalf, kSpanHalf})  // embankment end faces under the deck
    b.wall({end, -kHalfWidth}, {end, kHalfWidth}, b.wallStep(), 0.0, kUndersideZ);

  return finish(
      "bridge",
      "Road z = 0 (x in [-50, 50], y in [-25, 25]); bridge |y| <= 3 along x: deck z = 5 over x in [-10, 10] "
      "(underside z = 4.3, road beneath), 8 deg solid embankment ramps over 10 <= |x| <= 45.58.",
      b,
      {query("under_bridge_to_deck", 0.0, 0.0, 0.0, 0.0, 8.0, 0.0, kDeckZ, 0.0, true,
             "Start on the road under the deck, goal on the deck above: out from under, up a ramp, along the deck."),
       query("under_bridge_across", 0.0, -20.0, 0.0, kPi / 2.0, 0.0, 20.0, 0.0, kPi / 2.0, true,
             "Along the road under the deck: 4.3 m headroom, the deck layer must not block the road layer."),
       query("ramp_foot_to_ramp_foot", -47.0, 0.0, 0.0, 0.0, 47.0, 0.0, 0.0, 0.0, true,
             "From one ramp foot to the other, over the deck (or beside the embankments and under it).")});
}

/// Shore z = 0 for x in [-20, 0); a pier deck z = 1.5 (|y| <= 2, x in [0, 30], underside z = 0.8) over water (no
/// points), reached by a 10 deg solid ramp over x in [-8.51, 0]; a beach strip z = 0 (|y| <= 5, x in [0, 10]) runs
/// on under the first 10 m of the deck. The deck is 0.7 m thick for the reason given at bridgeScene; the 0.8 m
/// headroom over the beach is the tunnel's: enough for the short body, not for the tall one.
Scene pierScene(std::uint64_t seed, double s) {
  constexpr double kHalfWidth = 2.0, kDeckZ = 1.5, kUndersideZ = 0.8, kDeckEnd = 30.0;
  const Rect beach{0.0, 10.0, -5.0, 5.0};
  const double slope = std::tan(radians(10.0));
  const double ramp_start = -kDeckZ / slope;
  const auto deck_z = [=](double x, double) { return std::min(kDeckZ, (x - ramp_start) * slope); };
  const auto zero = [](double, double) { return 0.0; };

  CloudBuilder b(seed, s);
  // Shore and beach: one ground layer (the ramp is a solid embankment on the shore).
  b.heightField({-20.0, beach.x1, -15.0, 15.0}, s, zero, [&](double x, double y) {
    if (x < 0.0) return !(x >= ramp_start - 1e-9 && std::abs(y) <= kHalfWidth + 1e-9);
    return beach.contains(x, y);
  });
  // Ramp and deck top.
  b.heightField({ramp_start, kDeckEnd, -kHalfWidth, kHalfWidth}, s, deck_z, always());
  // Deck underside, coarser.
  b.heightField(
      {0.0, kDeckEnd, -kHalfWidth, kHalfWidth}, b.undersideStep(), [](double, double) { return kUndersideZ; },
      [](double x, double) { return x > 1e-9; });
  for (const double side : {-kHalfWidth, kHalfWidth}) {
    b.wall({ramp_start, side}, {0.0, side}, b.wallStep(), zero, deck_z);       // ramp sides
    b.wall({0.0, side}, {kDeckEnd, side}, b.wallStep(), kUndersideZ, kDeckZ);  // deck edge faces
  }
  b.wall({0.0, -kHalfWidth}, {0.0, kHalfWidth}, b.wallStep(), 0.0, kUndersideZ);  // ramp end face under the deck
  b.wall({kDeckEnd, -kHalfWidth}, {kDeckEnd, kHalfWidth}, b.wallStep(), kUndersideZ, kDeckZ);  // pier head

  return finish(
      "pier",
      "Shore z = 0 (x in [-20, 0), y in [-15, 15]); pier deck z = 1.5 (|y| <= 2, x in [0, 30], underside "
      "z = 0.8) over water (no points), 10 deg ramp over x in [-8.51, 0]; beach z = 0 (|y| <= 5, x in "
      "[0, 10]) also under the deck.",
      b,
      {query("shore_to_pier_end", -15.0, 0.0, 0.0, 0.0, 28.0, 0.0, kDeckZ, 0.0, true,
             "Up the 10 deg ramp and along the 4 m wide deck to its end."),
       query("beach_under_pier", -8.0, -8.0, 0.0, 0.0, 7.0, 0.0, 0.0, kPi / 2.0, true,
             "Goal on the beach layer under the deck: needs both layers kept; 0.8 m headroom passes the short (0.5 m) "
             "body, not the tall (1.0 m) one.")});
}

/// A ridge across the whole width (8 m high, 35 deg flanks, flat top |x| <= 2) with a straight tunnel along x:
/// |y| <= 2, floor z = 0, flat ceiling z = 0.8 over |x| <= 11.71, open cuttings out to the flanks' feet at
/// |x| = 13.43. Ground z = 0 elsewhere over x in [-30, 30], y in [-20, 20].
Scene tunnelScene(std::uint64_t seed, double s) {
  constexpr double kRidgeZ = 8.0, kTopHalf = 2.0, kHalfWidth = 2.0, kCeilingZ = 0.8, kPortalZ = 1.2;
  const double flank = std::tan(radians(35.0));
  const double foot = kTopHalf + kRidgeZ / flank;  // |x| of the flanks' feet
  const double portal = foot - kPortalZ / flank;   // |x| of the portals (ridge 1.2 m high there)
  const auto ridge_z = [=](double x, double) { return std::clamp((foot - std::abs(x)) * flank, 0.0, kRidgeZ); };
  const auto in_bore = [=](double y) { return std::abs(y) <= kHalfWidth + 1e-9; };
  const auto zero = [](double, double) { return 0.0; };

  CloudBuilder b(seed, s);
  // Outer surface: ground, the ridge (also above the tunnel) and the cuttings' floors.
  b.heightField(
      {-30.0, 30.0, -20.0, 20.0}, s,
      [&](double x, double y) { return in_bore(y) && std::abs(x) > portal ? 0.0 : ridge_z(x, y); }, always());
  const Rect bore{-portal, portal, -kHalfWidth, kHalfWidth};
  b.plane(bore, s, 0.0);        // tunnel floor
  b.plane(bore, s, kCeilingZ);  // tunnel ceiling
  for (const double side : {-kHalfWidth, kHalfWidth}) {
    b.wall({-portal, side}, {portal, side}, s, 0.0, kCeilingZ);  // tunnel walls
    for (const double end : {-1.0, 1.0})                         // cutting walls
      b.wall({end * portal, side}, {end * foot, side}, b.wallStep(), zero, ridge_z);
  }
  for (const double end : {-portal, portal})  // portal faces above the openings
    b.wall({end, -kHalfWidth}, {end, kHalfWidth}, s, kCeilingZ, kPortalZ);

  return finish(
      "tunnel",
      "Ground z = 0 (x in [-30, 30], y in [-20, 20]); ridge across the full width, 8 m high, 35 deg flanks "
      "(|x| <= 13.43); tunnel |y| <= 2 along x, floor z = 0, flat ceiling z = 0.8 over |x| <= 11.71.",
      b,
      {query("through_tunnel", -20.0, 0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0, true,
             "Only way past the ridge is the 0.8 m high tunnel: solvable for the short (0.5 m) body, blocked for "
             "the tall (1.0 m) one.")});
}

/// Flat ground with a rough patch across the straight line between the query's start and goal.
Scene roughPatchScene(std::uint64_t seed, double s) {
  const Rect patch{-10.0, 10.0, -8.0, 8.0};
  constexpr double kSigma = 0.06, kClamp = 0.12;  // mean |deviation| about 0.045 m; clearance spikes < 0.2 m
  CloudBuilder b(seed, s);
  b.heightField(
      {-30.0, 30.0, -20.0, 20.0}, s,
      [&](double x, double y) {
        return patch.contains(x, y) ? std::clamp(kSigma * b.rng.gaussian(), -kClamp, kClamp) : 0.0;
      },
      always());
  return finish("rough_patch",
                "60 m x 40 m plane z = 0 (x in [-30, 30], y in [-20, 20]) with a rough patch x in [-10, 10], y in "
                "[-8, 8] (z noise sigma 0.06 m clamped to +-0.12 m: traversable but costly); smooth ground round it.",
                b,
                {query("across_patch", -25.0, 0.0, 0.0, 0.0, 25.0, 0.0, 0.0, 0.0, true,
                       "Straight line crosses the costly rough patch; a smooth detour round it exists.")});
}

/// An upper half ellipsoid with footprint semi-axes a, b rotated by `angle`.
struct Rock {
  double cx, cy, a, b, height, c, s;
  bool big() const { return height > 0.15; }
  double z(double x, double y) const {
    const double dx = x - cx, dy = y - cy;
    const double u = (c * dx + s * dy) / a, v = (-s * dx + c * dy) / b;
    const double q = u * u + v * v;
    return q < 1.0 ? height * std::sqrt(1.0 - q) : 0.0;
  }
};

/// Five staggered columns of rocks at x = -12, -6, ..., 12, 6 m apart in y, jittered by up to 0.4 m, footprint
/// semi-axes at most 1.1 m: gaps between neighbours are at least 3 m. Every fourth rock is small (drivable).
/// Fixed layout seed: the field is the same for every scene seed.
std::vector<Rock> rockField() {
  Rng layout(0x726f636b73ull);
  std::vector<Rock> rocks;
  int index = 0;
  for (int col = 0; col < 5; ++col) {
    const double x = -12.0 + 6.0 * col;
    const bool even = col % 2 == 0;
    for (int row = 0; row < (even ? 7 : 6); ++row, ++index) {
      const double y = (even ? -18.0 : -15.0) + 6.0 * row;
      const bool small = index % 4 == 1;
      Rock r{};
      r.cx = x + layout.uniform(-0.4, 0.4);
      r.cy = y + layout.uniform(-0.4, 0.4);
      r.a = small ? layout.uniform(0.4, 0.7) : layout.uniform(0.6, 1.1);
      r.b = small ? layout.uniform(0.4, 0.7) : layout.uniform(0.6, 1.1);
      r.height = small ? layout.uniform(0.08, 0.12) : layout.uniform(0.3, 1.0);
      const double angle = layout.uniform(0.0, kPi);
      r.c = std::cos(angle);
      r.s = std::sin(angle);
      rocks.push_back(r);
    }
  }
  return rocks;
}

Scene rocksScene(std::uint64_t seed, double s) {
  const std::vector<Rock> rocks = rockField();
  CloudBuilder b(seed, s);
  // Ground and rock tops as one height field.
  b.heightField(
      {-30.0, 30.0, -20.0, 20.0}, s,
      [&](double x, double y) {
        double z = 0.0;
        for (const Rock& r : rocks)
          if (std::abs(x - r.cx) < 1.2 && std::abs(y - r.cy) < 1.2) z = std::max(z, r.z(x, y));
        return z;
      },
      always());
  // The steep lower flanks of the big rocks, which a grid in x-y samples too sparsely: horizontal rings.
  for (const Rock& r : rocks) {
    if (!r.big()) continue;
    for (int k = 1; k * s < 0.7 * r.height; ++k) {
      const double z = k * s;
      const double scale = std::sqrt(1.0 - (z / r.height) * (z / r.height));
      const long n = std::max(8L, static_cast<long>(std::ceil(2.0 * kPi * std::max(r.a, r.b) * scale / s)));
      for (long i = 0; i < n; ++i) {
        const double t = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
        const double u = r.a * scale * std::cos(t), v = r.b * scale * std::sin(t);
        Eigen::Vector2d normal(std::cos(t) / r.a, std::sin(t) / r.b);  // local outward normal
        normal.normalize();
        normal = Eigen::Vector2d(r.c * normal.x() - r.s * normal.y(), r.s * normal.x() + r.c * normal.y());
        const double e = kSurfaceNoiseM * b.rng.gaussian();
        b.points.emplace_back(r.cx + r.c * u - r.s * v + e * normal.x(), r.cy + r.s * u + r.c * v + e * normal.y(), z);
      }
    }
  }
  return finish("rocks",
                "60 m x 40 m plane z = 0 (x in [-30, 30], y in [-20, 20]); across x in [-13.5, 13.5] and the full "
                "width, 33 ellipsoidal rocks in 5 staggered columns: most 0.3-1.0 m high, every fourth "
                "0.08-0.12 m (drivable); gaps >= 3 m.",
                b,
                {query("through_rock_field", -25.0, 0.0, 0.0, 0.0, 25.0, 0.0, 0.0, 0.0, true,
                       "Rocks block the straight line; the path weaves through >= 3 m gaps or over small rocks.")});
}

// ---- Multi-level structures: every slab is scanned on both faces (top at the spacing, underside at three times,
// at the slab's real thickness below) and on its edge faces (walls); parapets and railings are walls too. ----------

/// True if (x, y) lies in one of the rectangles.
bool inAny(const std::vector<Rect>& rects, double x, double y) {
  for (const Rect& r : rects)
    if (r.contains(x, y)) return true;
  return false;
}

/// An open-sided two-level car park. Ground floor z = 0 over x in [-30, 50], y in [-20, 20]; deck 1 over x in
/// [-20, 20], y in [-12, 12], top z = 3.0, a 0.25 m slab (underside z = 2.75, 2.75 m headroom) on fifteen 0.45 m
/// square columns on an 8 m grid (x in {-16, -8, 0, 8, 16}, y in {-8, 0, 8}); 1.0 m parapets on every deck edge
/// except the lane where a straight external ramp joins it: 3.5 m wide (y in [-12, -8.5]), 12 % gradient, from
/// z = 3.0 at x = 20 down to the ground at x = 45, a 0.25 m slab with 1.0 m parapets on both sides, suspended (ground
/// and underside scanned beneath it) while its underside is at least 1.0 m up (x <= 34.58), a solid fill below
/// that. Four parked cars (4.5 x 1.8 x 1.5 m boxes): two under the deck, one beside the ramp, one on the deck.
Scene carParkScene(std::uint64_t seed, double s) {
  constexpr double kDeckZ = 3.0, kSlab = 0.25, kUnderZ = kDeckZ - kSlab, kParapet = 1.0, kGrade = 0.12;
  constexpr double kColumn = 0.45, kCarH = 1.5;
  const Rect deck{-20.0, 20.0, -12.0, 12.0};
  const double foot = deck.x1 + kDeckZ / kGrade;        // 45: the ramp meets the ground
  const double fill_x = foot - (1.0 + kSlab) / kGrade;  // 34.58: underside 1.0 m up
  const Rect lane{deck.x1, foot, -12.0, -8.5};          // the ramp
  const auto ramp_z = [=](double x, double) { return kGrade * (foot - x); };
  const auto ramp_under = [=](double x, double y) { return ramp_z(x, y) - kSlab; };
  const auto in_fill = [=](double x, double y) {
    return x > fill_x + 1e-9 && x <= foot + 1e-9 && y >= lane.y0 - 1e-9 && y <= lane.y1 + 1e-9;
  };
  std::vector<Rect> columns;
  for (const double cx : {-16.0, -8.0, 0.0, 8.0, 16.0})
    for (const double cy : {-8.0, 0.0, 8.0})
      columns.push_back({cx - kColumn / 2, cx + kColumn / 2, cy - kColumn / 2, cy + kColumn / 2});
  // Cars, long axis along y (bays) or x (kerb-side).
  const std::vector<Rect> ground_cars = {
      {-12.9, -11.1, 1.75, 6.25}, {3.1, 4.9, -6.25, -1.75}, {27.75, 32.25, 7.1, 8.9}};
  const Rect deck_car{-4.9, -3.1, 3.75, 8.25};
  const auto zero = [](double, double) { return 0.0; };

  CloudBuilder b(seed, s);
  // Ground floor (not inside columns, under cars or under the ramp's fill).
  b.heightField({-30.0, 50.0, -20.0, 20.0}, s, zero, [&](double x, double y) {
    return !inAny(columns, x, y) && !inAny(ground_cars, x, y) && !in_fill(x, y);
  });
  // Deck 1: top, underside (columns stand under it), parapets / edge faces.
  b.heightField(
      deck, s, [](double, double) { return kDeckZ; }, [&](double x, double y) { return !deck_car.contains(x, y); });
  b.heightField(
      deck, b.undersideStep(), [](double, double) { return kUnderZ; },
      [&](double x, double y) { return !inAny(columns, x, y); });
  const auto parapet = [&](Eigen::Vector2d a, Eigen::Vector2d c) {
    b.wall(a, c, b.wallStep(), kUnderZ, kDeckZ + kParapet);
  };
  parapet({deck.x0, deck.y0}, {deck.x1, deck.y0});
  parapet({deck.x1, lane.y1}, {deck.x1, deck.y1});  // east edge, open over the lane
  parapet({deck.x1, deck.y1}, {deck.x0, deck.y1});
  parapet({deck.x0, deck.y1}, {deck.x0, deck.y0});
  // Ramp: top, underside where suspended, side faces + parapets, the fill's end face.
  b.heightField(lane, s, ramp_z, [&](double x, double) { return x > deck.x1 + 1e-9; });
  b.heightField({deck.x1, fill_x, lane.y0, lane.y1}, b.undersideStep(), ramp_under,
                [&](double x, double) { return x > deck.x1 + 1e-9; });
  const auto ramp_top = [&](double x, double y) { return ramp_z(x, y) + kParapet; };
  for (const double side : {lane.y0, lane.y1}) {
    b.wall({deck.x1, side}, {fill_x, side}, b.wallStep(), ramp_under, ramp_top);
    b.wall({fill_x, side}, {foot, side}, b.wallStep(), zero, ramp_top);
  }
  b.wall({fill_x, lane.y0}, {fill_x, lane.y1}, b.wallStep(), 0.0, 1.0);
  // Columns from the floor to the deck's underside.
  for (const Rect& c : columns) b.column((c.x0 + c.x1) / 2, (c.y0 + c.y1) / 2, kColumn, 0.0, kUnderZ);
  // Parked cars.
  for (const Rect& c : ground_cars) b.box(c, 0.0, kCarH);
  b.box(deck_car, kDeckZ, kCarH);

  return finish(
      "car_park",
      "Open car park: ground z = 0 (x in [-30, 50], y in [-20, 20]); deck x in [-20, 20], y in [-12, 12], top "
      "z = 3.0, 0.25 m slab (underside 2.75), 0.45 m columns on an 8 m grid, 1 m parapets; one 12 % ramp, 3.5 m "
      "wide (y in [-12, -8.5]), from the deck at x = 20 down to the ground at x = 45 (suspended to x = 34.58, solid "
      "fill beyond), 1 m parapets; four 4.5 x 1.8 x 1.5 m cars.",
      b,
      {query("floor_to_deck", -12.0, -4.0, 0.0, 0.0, -12.0, 4.0, kDeckZ, kPi, true,
             "Start under the deck, goal on it 8 m away: out from under, round to x = 45, up the 12 % ramp, back "
             "along the deck."),
       query("ramp_foot_to_deck", 48.0, -10.25, 0.0, kPi, 10.0, -10.25, kDeckZ, kPi, true,
             "Straight up the 12 % (6.8 deg) ramp between its parapets onto the deck."),
       query("under_deck_across", -18.0, -10.0, 0.0, 0.0, 18.0, 10.0, 0.0, 0.0, true,
             "Across the ground floor under the deck: 2.75 m headroom, weaving between columns and parked cars."),
       query("goal_on_car_roof", 40.0, 5.0, 0.0, kPi, 30.0, 8.0, kCarH, 0.0, false,
             "The goal is on a parked car's roof: 1.5 m vertical sides, ten times the 0.15 m step limit.")});
}

/// A gorge crossed by one footbridge. Plateaus z = 0 over x in [-30, -5] and [5, 30], y in [-25, 25]; between them
/// a 10 m wide gorge along y with vertical rock walls at x = +-5 down to a flat floor z = -6 (x in (-5, 5), the full
/// 50 m of y, open only at the scene's ends). The footbridge along x: deck |y| <= 1.25 (2.5 m), top z = 0 flush with
/// the plateaus over x in (-5, 5), a 0.35 m slab (underside z = -0.35, 5.65 m above the gorge floor) resting on the
/// walls (which stop at the underside there); railings at y = +-1.2: 0.06 m posts every 1.25 m, a knee rail at
/// 0.5 m and a 0.1 m handrail at 1.0-1.1 m (2.3 m clear between them).
Scene footbridgeScene(std::uint64_t seed, double s) {
  constexpr double kHalfGorge = 5.0, kFloorZ = -6.0, kSlab = 0.35, kHalfWidth = 1.25, kRailY = 1.2;
  constexpr double kHalfY = 25.0, kPost = 0.06, kPostPitch = 1.25;
  const auto zero = [](double, double) { return 0.0; };
  const auto in_gap = [](double x, double) { return std::abs(x) < kHalfGorge - 1e-9; };

  CloudBuilder b(seed, s);
  // Plateaus and the gorge floor.
  b.heightField({-30.0, 30.0, -kHalfY, kHalfY}, s, zero, [&](double x, double y) { return !in_gap(x, y); });
  b.heightField(
      {-kHalfGorge, kHalfGorge, -kHalfY, kHalfY}, s, [](double, double) { return kFloorZ; }, in_gap);
  // Rock walls; under the bridge's ends they stop at its underside (the bearings).
  for (const double side : {-kHalfGorge, kHalfGorge}) {
    b.wall({side, -kHalfY}, {side, -kHalfWidth}, b.wallStep(), kFloorZ, 0.0);
    b.wall({side, -kHalfWidth}, {side, kHalfWidth}, b.wallStep(), kFloorZ, -kSlab);
    b.wall({side, kHalfWidth}, {side, kHalfY}, b.wallStep(), kFloorZ, 0.0);
  }
  // Deck: top, underside, edge faces.
  const Rect deck{-kHalfGorge, kHalfGorge, -kHalfWidth, kHalfWidth};
  b.heightField(deck, s, zero, in_gap);
  b.heightField(
      deck, b.undersideStep(), [](double, double) { return -kSlab; }, in_gap);
  for (const double side : {-kHalfWidth, kHalfWidth})
    b.wall({-kHalfGorge, side}, {kHalfGorge, side}, b.wallStep(), -kSlab, 0.0);
  // Railings: posts, knee rail, handrail (top and bottom of the 0.1 m rail).
  for (const double side : {-kRailY, kRailY}) {
    for (double x = -kHalfGorge; x <= kHalfGorge + 1e-9; x += kPostPitch)
      b.wall({x - kPost / 2, side}, {x + kPost / 2, side}, s, 0.0, 1.1);
    for (const double z : {0.5, 1.0, 1.1}) b.line({-kHalfGorge, side}, {kHalfGorge, side}, s, z);
  }

  return finish(
      "footbridge",
      "Plateaus z = 0 (x in [-30, -5] and [5, 30], y in [-25, 25]); gorge x in (-5, 5) along y, vertical walls, "
      "floor z = -6; the only crossing: a footbridge |y| <= 1.25, deck top z = 0, 0.35 m slab (underside -0.35), "
      "railings at |y| = 1.2 (posts, rails at 0.5 and 1.0-1.1 m).",
      b,
      {query("plateau_to_plateau", -20.0, 5.0, 0.0, 0.0, 20.0, -5.0, 0.0, 0.0, true,
             "The 2.3 m between the railings is the only way over the 6 m deep gorge."),
       query("gorge_floor_under_bridge", 0.0, -20.0, kFloorZ, kPi / 2.0, 0.0, 20.0, kFloorZ, kPi / 2.0, true,
             "Along the gorge floor under the deck: 5.65 m headroom; the deck layer must not block the floor layer."),
       query("gorge_floor_to_plateau", 0.0, -15.0, kFloorZ, 0.0, 20.0, 0.0, 0.0, 0.0, false,
             "The gorge floor is walled in by 6 m vertical rock on both sides: no way up to the plateau.")});
}

/// An indoor hall with a U-shaped gallery. Floor z = 0 over x in [-15, 15], y in [-10, 10], walls 8 m high all
/// round (no roof). Gallery top z = 5.0, a 0.3 m slab (underside 4.7) along three walls: north band y in [6, 10]
/// (full width), west arm x in [-15, -11], y in [-4, 6], east arm x in [11, 15], y in [-7.5, 6]; a 1.1 m parapet
/// on every inner edge. One ramp, 2 m wide, 12 % on both flights, a dog-leg along the south wall: flight 1
/// y in [-10, -8] rises westwards from the floor at x = 11 to a landing z = 2.5 (x in [-12.83, -9.83],
/// y in [-10, -5.5]); flight 2 y in [-7.5, -5.5] rises eastwards from the landing to the east arm at x = 11, z = 5.0.
/// Both flights and the landing are 0.3 m slabs with 1.1 m parapets, suspended (floor and underside scanned)
/// except flight 1's low end x > 0.17 (underside under 1.0 m), a solid fill. A solid staircase x in [-1, 1] from
/// the floor at y = -1.84 to the north band at y = 6: 29 risers of 0.172 m, 28 treads of 0.28 m (31.6 deg).
/// Clutter: three tables (1.6 x 0.8 m, top z = 0.75, 0.04 m thick, on four legs), three boxes.
Scene galleryScene(std::uint64_t seed, double s) {
  constexpr double kTopZ = 5.0, kSlab = 0.3, kUnderZ = kTopZ - kSlab, kWallZ = 8.0, kParapet = 1.1;
  constexpr double kGrade = 0.12, kFlightRise = 2.5, kLandingZ = 2.5, kArmX = 11.0;
  constexpr int kRisers = 29;
  constexpr double kTread = 0.28, kRiser = kTopZ / kRisers;
  const Rect hall{-15.0, 15.0, -10.0, 10.0};
  const std::vector<Rect> gallery = {{-15.0, 15.0, 6.0, 10.0}, {-15.0, -11.0, -4.0, 6.0}, {11.0, 15.0, -7.5, 6.0}};
  const double run = kFlightRise / kGrade;  // 20.83 m per flight
  const double x_turn = kArmX - run;        // -9.83: flights meet the landing
  const Rect flight1{x_turn, kArmX, -10.0, -8.0}, flight2{x_turn, kArmX, -7.5, -5.5};
  const Rect landing{x_turn - 3.0, x_turn, -10.0, -5.5};
  const auto z1 = [=](double x, double) { return kGrade * (kArmX - x); };          // flight 1 top
  const auto z2 = [=](double x, double) { return kTopZ - kGrade * (kArmX - x); };  // flight 2 top
  const double fill_x = kArmX - (1.0 + kSlab) / kGrade;  // 0.17: flight 1's underside 1.0 m up
  const Rect fill{fill_x, kArmX, flight1.y0, flight1.y1};
  const double stair_y0 = 6.0 - (kRisers - 1) * kTread;  // -1.84
  const Rect stairs{-1.0, 1.0, stair_y0, 6.0};
  const auto stair_z = [=](double, double y) {
    const long k = std::clamp(static_cast<long>(std::floor((y - stair_y0) / kTread + 1e-9)), 0L, long{kRisers - 2});
    return static_cast<double>(k + 1) * kRiser;
  };
  const std::vector<Rect> tables = {{-6.8, -5.2, 1.6, 2.4}, {5.2, 6.8, 1.6, 2.4}, {-6.8, -5.2, -2.4, -1.6}};
  struct Box {
    Rect r;
    double h;
  };
  const std::vector<Box> boxes = {
      {{5.4, 6.6, -2.4, -1.6}, 0.8}, {{-8.6, -7.4, 7.4, 8.6}, 1.0}, {{12.6, 13.4, 0.4, 1.6}, 0.8}};
  const auto in_box = [&](double x, double y) {
    for (const Box& bx : boxes)
      if (bx.r.contains(x, y)) return true;
    return false;
  };
  const auto open_in = [](const Rect& r, double x, double y) {  // strictly inside in x, inclusive in y
    return x > r.x0 + 1e-9 && x < r.x1 - 1e-9 && y >= r.y0 - 1e-9 && y <= r.y1 + 1e-9;
  };
  // Solid matter at (x, y, z): slabs, the fill and the stairs (for leaving wall samples out where they join).
  const auto solid = [&](double x, double y, double z) {
    const auto within = [z](double lo, double hi) { return z > lo - 1e-6 && z < hi + 1e-6; };
    if (inAny(gallery, x, y) && within(kUnderZ, kTopZ)) return true;
    if (landing.contains(x, y) && within(kLandingZ - kSlab, kLandingZ)) return true;
    if (fill.contains(x, y) && within(0.0, z1(x, y))) return true;
    if (flight1.contains(x, y) && within(z1(x, y) - kSlab, z1(x, y))) return true;
    if (flight2.contains(x, y) && within(z2(x, y) - kSlab, z2(x, y))) return true;
    return stairs.contains(x, y) && within(0.0, stair_z(x, y));
  };
  const auto zero = [](double, double) { return 0.0; };
  const auto constant = [](double z) { return [z](double, double) { return z; }; };

  CloudBuilder b(seed, s);
  // Floor: everywhere but under the fill, the stairs and the boxes (open under the tables and slabs).
  b.heightField(hall, s, zero, [&](double x, double y) {
    return !(x > fill_x + 1e-9 && flight1.contains(x, y)) && !(stairs.contains(x, y) && y < 6.0 - 1e-9) &&
           !in_box(x, y);
  });
  // Hall walls, except where slabs join them.
  const auto keep = [&](double x, double y, double z) { return !solid(x, y, z); };
  const Eigen::Vector2d corner[4] = {{hall.x0, hall.y0}, {hall.x1, hall.y0}, {hall.x1, hall.y1}, {hall.x0, hall.y1}};
  for (int i = 0; i < 4; ++i) b.wallWhere(corner[i], corner[(i + 1) % 4], b.wallStep(), zero, constant(kWallZ), keep);
  // Gallery: top, underside, inner edge faces + parapets (open where the stairs and flight 2 arrive).
  for (std::size_t i = 0; i < gallery.size(); ++i) {
    const auto first = [&](double x, double y) {  // each point once where the parts meet
      for (std::size_t j = 0; j < i; ++j)
        if (gallery[j].contains(x, y)) return false;
      return true;
    };
    b.heightField(gallery[i], s, constant(kTopZ), first);
    b.heightField(gallery[i], b.undersideStep(), constant(kUnderZ), first);
  }
  const auto gallery_edge = [&](Eigen::Vector2d a, Eigen::Vector2d c) {
    b.wall(a, c, b.wallStep(), kUnderZ, kTopZ + kParapet);
  };
  gallery_edge({-kArmX, 6.0}, {stairs.x0, 6.0});
  gallery_edge({stairs.x1, 6.0}, {kArmX, 6.0});
  gallery_edge({-kArmX, -4.0}, {-kArmX, 6.0});
  gallery_edge({hall.x0, -4.0}, {-kArmX, -4.0});
  gallery_edge({kArmX, flight2.y1}, {kArmX, 6.0});
  gallery_edge({kArmX, flight2.y0}, {hall.x1, flight2.y0});
  // Ramp: tops, undersides, side faces + parapets, the fill's end face.
  b.heightField(flight1, s, z1, always());
  b.heightField(flight2, s, z2, [](double x, double) { return x < kArmX - 1e-9; });  // the arm starts at x = 11
  b.heightField(landing, s, constant(kLandingZ), [&](double x, double) { return x < landing.x1 - 1e-9; });
  b.heightField(
      {x_turn, fill_x, flight1.y0, flight1.y1}, b.undersideStep(), [&](double x, double y) { return z1(x, y) - kSlab; },
      [&](double x, double y) { return open_in(flight1, x, y); });
  b.heightField(
      flight2, b.undersideStep(), [&](double x, double y) { return z2(x, y) - kSlab; },
      [&](double x, double y) { return open_in(flight2, x, y); });
  b.heightField(landing, b.undersideStep(), constant(kLandingZ - kSlab), always());
  const auto rail1 = [&](double x, double y) { return z1(x, y) + kParapet; };
  const auto rail2 = [&](double x, double y) { return z2(x, y) + kParapet; };
  b.wall(
      {x_turn, flight1.y1}, {fill_x, flight1.y1}, b.wallStep(), [&](double x, double y) { return z1(x, y) - kSlab; },
      rail1);
  b.wall({fill_x, flight1.y1}, {kArmX, flight1.y1}, b.wallStep(), zero, rail1);
  b.wall({fill_x, flight1.y0}, {fill_x, flight1.y1}, b.wallStep(), 0.0, 1.0);
  for (const double side : {flight2.y0, flight2.y1})
    b.wall(
        {x_turn, side}, {kArmX, side}, b.wallStep(), [&](double x, double y) { return z2(x, y) - kSlab; }, rail2);
  const double landing_rail = kLandingZ + kParapet;
  b.wall({landing.x0, landing.y0}, {landing.x0, landing.y1}, b.wallStep(), kLandingZ - kSlab, landing_rail);
  b.wall({landing.x0, landing.y1}, {landing.x1, landing.y1}, b.wallStep(), kLandingZ - kSlab, landing_rail);
  b.wall({x_turn, flight1.y1}, {x_turn, flight2.y0}, b.wallStep(), kLandingZ - kSlab, landing_rail);  // across the gap
  // Staircase: treads, risers (at the spacing: they are short), side faces.
  b.heightField(stairs, s, stair_z, [](double, double y) { return y < 6.0 - 1e-9; });
  for (int k = 0; k < kRisers; ++k) {
    const double y = stair_y0 + k * kTread;
    b.wall({stairs.x0, y}, {stairs.x1, y}, s, k * kRiser, (k + 1) * kRiser);
  }
  for (const double side : {stairs.x0, stairs.x1})
    b.wall({side, stairs.y0}, {side, stairs.y1}, b.wallStep(), zero, stair_z);
  // Tables: top, underside, four legs. Boxes.
  constexpr double kTableZ = 0.75, kTableUnder = 0.71, kLeg = 0.04;
  for (const Rect& t : tables) {
    b.plane(t, s, kTableZ);
    b.plane(t, b.undersideStep(), kTableUnder);
    for (const double lx : {t.x0 + 0.05, t.x1 - 0.05})
      for (const double ly : {t.y0 + 0.05, t.y1 - 0.05})
        b.wall({lx - kLeg / 2, ly}, {lx + kLeg / 2, ly}, s, 0.0, kTableUnder);
  }
  for (const Box& bx : boxes) b.box(bx.r, 0.0, bx.h);

  return finish(
      "gallery",
      "Hall x in [-15, 15], y in [-10, 10], floor z = 0, 8 m walls; U-shaped gallery z = 5.0 (0.3 m slab) on the "
      "north (y >= 6), west (x <= -11, y >= -4) and east (x >= 11, y >= -7.5) walls, 1.1 m parapets; one 2 m, 12 % "
      "dog-leg ramp: floor at x = 11, y in [-10, -8] west to a landing z = 2.5 at x in [-12.83, -9.83], back east "
      "along y in [-7.5, -5.5] to the east arm at x = 11; stairs x in [-1, 1], y in [-1.84, 6] (0.172 m risers); "
      "tables (top 0.75 m), boxes.",
      b,
      {query("floor_to_gallery", 0.0, -3.0, 0.0, kPi / 2.0, 0.0, 8.0, kTopZ, kPi / 2.0, true,
             "Straight ahead are stairs (0.172 m risers, 31.6 deg): refused; the path takes both 12 % flights of the "
             "ramp and the east arm."),
       query("under_gallery_to_floor", -13.0, 8.0, 0.0, 0.0, 13.0, -2.0, 0.0, -kPi / 2.0, true,
             "From under the north gallery (4.7 m headroom) to under the east arm, round a box."),
       query("goal_on_table", 4.0, 0.0, 0.0, kPi, -6.0, 2.0, kTableZ, 0.0, false,
             "The goal is on a table top 0.75 m up on legs: no ramp, five times the step limit.")});
}

/// A helical ramp round a solid cylindrical core, as in a spiral car park. Ground z = 0 over x, y in [-20, 20];
/// core radius 5.5 m, solid, up to z = 12; the ramp is the annulus r in [5.5, 9.5] (4 m wide), rising
/// counter-clockwise from the ground at angle 0 (the +x axis, heading +y) by 4.0 m per turn: z = 4 theta / (2 pi),
/// three turns to z = 12; 8.49 % along its centre line (r = 7.5), 11.6 % at the core, 6.7 % at the outer edge. A
/// 0.3 m slab (turns 3.7 m clear of each other) with a 1.0 m parapet on its outer edge; open beneath the slab, so
/// the ground under the first turn is reachable from outside where the underside is high enough; the first 117 deg
/// (underside under 1.0 m) is a solid fill. Top deck z = 12, a 0.3 m slab: the core's roof (r < 5.5) and the
/// annulus half theta in [0, 180] deg over the third turn, 1 m parapets on its outer and cut edges and on the core's
/// edge over the opening where the ramp's last half turn comes up.
Scene spiralScene(std::uint64_t seed, double s) {
  constexpr double kCore = 5.5, kOuter = 9.5, kPitch = 4.0, kSlab = 0.3, kParapet = 1.0, kTopZ = 12.0;
  constexpr int kTurns = 3;
  const double fill_theta = (1.0 + kSlab) / kPitch * 2.0 * kPi;  // 117 deg: underside 1.0 m up
  const auto angle = [](double x, double y) {                    // [0, 2 pi)
    const double a = std::atan2(y, x);
    return a < 0.0 ? a + 2.0 * kPi : a;
  };
  const auto ramp_z = [=](double theta) { return kPitch * theta / (2.0 * kPi); };
  const auto in_annulus = [=](double x, double y) {
    const double r = std::hypot(x, y);
    return r >= kCore - 1e-9 && r <= kOuter + 1e-9;
  };
  const auto in_fill = [&](double x, double y) { return in_annulus(x, y) && angle(x, y) < fill_theta; };
  const auto under_deck = [&](double t) { return t <= kPi + 1e-9; };  // the deck's annulus half
  // Solid matter at angle t (in [0, 2 pi)), height z, on the core's face.
  const auto solid = [&](double t, double z) {
    const auto within = [z](double lo, double hi) { return z > lo - 1e-6 && z < hi + 1e-6; };
    for (int k = 0; k < kTurns; ++k) {
      const double top = ramp_z(t + 2.0 * kPi * k);
      if (within(k == 0 && t < fill_theta ? 0.0 : top - kSlab, top)) return true;
    }
    return under_deck(t) && within(kTopZ - kSlab, kTopZ);
  };
  const Rect square{-kOuter, kOuter, -kOuter, kOuter};

  CloudBuilder b(seed, s);
  // Ground: outside the core, not under the fill.
  b.heightField(
      {-20.0, 20.0, -20.0, 20.0}, s, [](double, double) { return 0.0; },
      [&](double x, double y) { return std::hypot(x, y) > kCore + 1e-9 && !in_fill(x, y); });
  // The ramp's turns: tops, and undersides where suspended.
  for (int k = 0; k < kTurns; ++k) {
    const auto top = [&, k](double x, double y) { return ramp_z(angle(x, y) + 2.0 * kPi * k); };
    b.heightField(square, s, top, in_annulus);
    b.heightField(
        square, b.undersideStep(), [&](double x, double y) { return top(x, y) - kSlab; },
        [&, k](double x, double y) { return in_annulus(x, y) && (k > 0 || !in_fill(x, y)); });
  }
  // Top deck: the core's roof and the annulus half, its underside over the third turn.
  b.heightField(
      {-kCore, kCore, -kCore, kCore}, s, [](double, double) { return kTopZ; },
      [=](double x, double y) { return std::hypot(x, y) < kCore - 1e-9; });
  b.heightField(
      square, s, [](double, double) { return kTopZ; },
      [&](double x, double y) { return in_annulus(x, y) && under_deck(angle(x, y)); });
  b.heightField(
      square, b.undersideStep(), [](double, double) { return kTopZ - kSlab; },
      [&](double x, double y) { return in_annulus(x, y) && under_deck(angle(x, y)); });
  // The ramp's outer edge face + parapet (down to the ground along the fill).
  const auto yes = [](double, double) { return true; };
  b.arcWall(
      kOuter, 0.0, 2.0 * kPi * kTurns, false, b.wallStep(),
      [&](double t) { return t < fill_theta ? 0.0 : ramp_z(t) - kSlab; },
      [&](double t) { return ramp_z(t) + kParapet; }, yes);
  // The fill's end face.
  b.wall({kCore * std::cos(fill_theta), kCore * std::sin(fill_theta)},
         {kOuter * std::cos(fill_theta), kOuter * std::sin(fill_theta)}, b.wallStep(), 0.0, 1.0);
  // The core's face from the ground to its roof (to its parapet over the opening), except inside the slabs.
  b.arcWall(
      kCore, 0.0, 2.0 * kPi, true, b.wallStep(), [](double) { return 0.0; },
      [&](double t) { return under_deck(t) ? kTopZ : kTopZ + kParapet; },
      [&](double t, double z) { return !solid(t, z); });
  // The top deck's outer edge and its cut edge at 180 deg: edge faces + parapets.
  b.arcWall(
      kOuter, 0.0, kPi, false, b.wallStep(), [](double) { return kTopZ - kSlab; },
      [](double) { return kTopZ + kParapet; }, yes);
  b.wall({-kCore, 0.0}, {-kOuter, 0.0}, b.wallStep(), kTopZ - kSlab, kTopZ + kParapet);

  const double gradient = kPitch / (2.0 * kPi * (kCore + kOuter) / 2.0);
  return finish(
      "spiral",
      "Ground z = 0 (x, y in [-20, 20]); solid core r < 5.5 up to z = 12; helical ramp r in [5.5, 9.5] from the "
      "ground at +x counter-clockwise, 4.0 m per turn (" +
          fmt(100.0 * gradient, 2) +
          " % on r = 7.5), 3 turns to "
          "a top deck z = 12 (core roof + annulus half 0-180 deg); 0.3 m slabs, 1 m outer parapets; solid fill over "
          "the "
          "first 117 deg, open under the slab beyond.",
      b,
      {query("ground_to_top_deck", 15.0, -12.0, 0.0, kPi / 2.0, 0.0, 7.5, kTopZ, kPi, true,
             "12 m up: the only way is three turns of the 8.5 % helix; the goal is above three turns of it."),
       query("ground_to_upper_turn", 15.0, -12.0, 0.0, kPi / 2.0, 0.0, -7.5, 11.0, 0.0, true,
             "The goal is on the third turn at 270 deg (z = 11) directly above the second (7) and first (3): up the "
             "helix, not to the nearest layer below."),
       query("ground_under_first_turn", 15.0, -12.0, 0.0, kPi / 2.0, 0.0, -7.5, 0.0, 0.0, true,
             "On the ground under the first turn at 270 deg (underside 2.7 m up): in from outside under the slab's "
             "open edge, with all three turns and the deck overhead.")});
}

/// Walled yards and a dead-end corridor on flat ground (z = 0, x in [-30, 30], y in [-18, 18]): goals in pockets.
/// Walls are 0.2 m thick and 2.5 m tall, scanned on both faces and the top. Yard A (x in [4, 14], y in [3, 11])
/// has one 2.0 m opening in its south wall (x in [8, 10]); yard B (x in [-14, -6], y in [3, 9]) is closed. The
/// corridor runs along x from its open west end (x = -22) to a closed east end at x = -4.2, 2.2 m wide between its
/// walls (y in [-11, -8.8]). The surfels within r_s = 0.6 m of a wall see it in their neighbourhood and are not
/// traversable, so for the default robot the opening leaves a strip about 0.8 m wide and the corridor about 1 m:
/// barely wider than the 0.6 m robot.
Scene pocketsScene(std::uint64_t seed, double s) {
  constexpr double kWallH = 2.5;
  const std::vector<Rect> walls = {// yard A, opening x in [8, 10] in the south wall
                                   {4.0, 8.0, 3.0, 3.2},
                                   {10.0, 14.0, 3.0, 3.2},
                                   {4.0, 14.0, 10.8, 11.0},
                                   {4.0, 4.2, 3.2, 10.8},
                                   {13.8, 14.0, 3.2, 10.8},
                                   // yard B, closed
                                   {-14.0, -6.0, 3.0, 3.2},
                                   {-14.0, -6.0, 8.8, 9.0},
                                   {-14.0, -13.8, 3.2, 8.8},
                                   {-6.2, -6.0, 3.2, 8.8},
                                   // corridor, open at x = -22
                                   {-22.0, -4.0, -11.2, -11.0},
                                   {-22.0, -4.0, -8.8, -8.6},
                                   {-4.2, -4.0, -11.0, -8.8}};
  CloudBuilder b(seed, s);
  b.heightField(
      {-30.0, 30.0, -18.0, 18.0}, s, [](double, double) { return 0.0; },
      [&](double x, double y) { return !inAny(walls, x, y); });
  for (const Rect& w : walls) b.box(w, 0.0, kWallH);
  return finish(
      "pockets",
      "Flat ground z = 0 (x in [-30, 30], y in [-18, 18]) with 0.2 m thick, 2.5 m walls: yard A (x in [4, 14], y in "
      "[3, 11]) open through a 2.0 m gap in its south wall (x in [8, 10]), closed yard B (x in [-14, -6], y in [3, "
      "9]), and a 2.2 m wide corridor (y in [-11, -8.8]) from its open end at x = -22 to a dead end at x = -4.2.",
      b,
      {query("hall_to_yard", 0.0, -2.0, 0.0, 0.0, 9.0, 8.0, 0.0, kPi / 2, true,
             "Into yard A through its 2.0 m opening: the only way in, a strip of traversable surfels about 0.8 m "
             "wide."),
       query("hall_to_corridor_end", 10.0, -4.0, 0.0, kPi, -5.5, -9.9, 0.0, 0.0, true,
             "To the dead end of the corridor: round its west end at x = -22 and 17 m back east inside it."),
       query("hall_to_closed_yard", 0.0, -2.0, 0.0, 0.0, -10.0, 6.0, 0.0, 0.0, false,
             "Into yard B, which no opening joins to the rest: unreachable.")});
}

/// One simulated spinning-lidar scan (64 beams, elevations -24.8 to +2 deg, 0.2 deg azimuth steps, 80 m range,
/// 2 cm range noise) from a sensor 1.8 m above the ground at the origin, of an outdoor scene: rolling ground
/// (z = 0.4 sin(x / 14) cos(y / 18) + 0.02 x, 0 at the sensor), parked cars, two buildings, tree trunks and a low
/// wall. The cloud has what a real single scan has: rings on the ground that drift apart with range (about 1.6
/// m at 20 m), shadows behind every obstacle, and no points under the cars or behind the buildings, so its
/// traversable surface is fragmented.
Scene lidarScanScene(std::uint64_t seed, double /*spacing: a scan has its own*/) {
  constexpr int kBeams = 64, kAzimuths = 1800;
  constexpr double kSensorZ = 1.8, kMaxRange = 80.0, kRangeNoise = 0.02;
  const auto ground = [](double x, double y) { return 0.4 * std::sin(x / 14.0) * std::cos(y / 18.0) + 0.02 * x; };
  struct Box {
    Rect r;
    double height;
  };
  const std::vector<Box> boxes = {{{6.0, 10.5, 3.0, 4.8}, 1.5},    {{-9.0, -4.5, -5.0, -3.2}, 1.5},
                                  {{12.0, 13.8, -9.0, -4.5}, 1.5}, {{-3.0, 1.5, 9.0, 10.8}, 1.5},
                                  {{20.0, 32.0, 8.0, 18.0}, 6.0},  {{-30.0, -20.0, -18.0, -6.0}, 6.0},
                                  {{-6.0, 6.0, -14.0, -13.7}, 1.0}};  // cars, buildings, a low wall
  struct Trunk {
    double x, y, r;
  };
  std::vector<Trunk> trunks;
  Rng layout(0x5ca11ed);  // the layout is fixed; `seed` only draws the noise
  while (trunks.size() < 30) {
    const double x = layout.uniform(-40.0, 40.0), y = layout.uniform(-40.0, 40.0);
    if (std::hypot(x, y) < 6.0) continue;
    trunks.push_back({x, y, layout.uniform(0.15, 0.4)});
  }
  CloudBuilder b(seed, 0.1);
  const Eigen::Vector3d o(0.0, 0.0, ground(0.0, 0.0) + kSensorZ);
  for (int beam = 0; beam < kBeams; ++beam) {
    const double elev = radians(-24.8 + 26.8 * beam / (kBeams - 1));
    for (int k = 0; k < kAzimuths; ++k) {
      const double az = 2.0 * kPi * k / kAzimuths;
      const Eigen::Vector3d d(std::cos(elev) * std::cos(az), std::cos(elev) * std::sin(az), std::sin(elev));
      double t_hit = kMaxRange;
      for (const Box& bx : boxes) {  // slab test, the box from the ground at its centre to `height` above it
        const double z0 = ground(0.5 * (bx.r.x0 + bx.r.x1), 0.5 * (bx.r.y0 + bx.r.y1)) - 0.5;
        const double lo[3] = {bx.r.x0, bx.r.y0, z0}, hi[3] = {bx.r.x1, bx.r.y1, z0 + 0.5 + bx.height};
        double t0 = 0.0, t1 = t_hit;
        for (int a = 0; a < 3 && t0 <= t1; ++a) {
          if (std::abs(d[a]) < 1e-12) {
            if (o[a] < lo[a] || o[a] > hi[a]) t0 = t1 + 1.0;
            continue;
          }
          double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        if (t0 <= t1 && t0 > 0.0) t_hit = std::min(t_hit, t0);
      }
      for (const Trunk& tr : trunks) {  // vertical cylinders, 6 m tall
        const double ox = o.x() - tr.x, oy = o.y() - tr.y, a = d.x() * d.x() + d.y() * d.y();
        const double bq = 2.0 * (ox * d.x() + oy * d.y()), c = ox * ox + oy * oy - tr.r * tr.r;
        const double disc = bq * bq - 4.0 * a * c;
        if (a < 1e-12 || disc < 0.0) continue;
        const double t = (-bq - std::sqrt(disc)) / (2.0 * a);
        if (t > 0.0 && t < t_hit && o.z() + t * d.z() < ground(tr.x, tr.y) + 6.0) t_hit = t;
      }
      // The ground: march along the ray in steps growing with range, then bisect the crossing.
      double t_ground = -1.0, prev = 0.0;
      for (double t = 0.3; t < t_hit; t += std::clamp(0.01 * t, 0.05, 0.5)) {
        const Eigen::Vector3d p = o + t * d;
        if (p.z() <= ground(p.x(), p.y())) {
          double lo = prev, hi = t;
          for (int it = 0; it < 20; ++it) {
            const double mid = 0.5 * (lo + hi);
            const Eigen::Vector3d q = o + mid * d;
            (q.z() <= ground(q.x(), q.y()) ? hi : lo) = mid;
          }
          t_ground = hi;
          break;
        }
        prev = t;
      }
      if (t_ground > 0.0) t_hit = t_ground;
      if (t_hit >= kMaxRange) continue;  // no return
      b.points.push_back(o + (t_hit + kRangeNoise * b.rng.gaussian()) * d);
    }
  }
  return finish(
      "lidar_scan",
      "One simulated 64-beam lidar scan (elevations -24.8 to +2 deg, 0.2 deg azimuth, 80 m range) from 1.8 m above "
      "rolling ground at the origin: rings drifting apart with range, shadows behind cars, two buildings, 30 trunks "
      "and a low wall.",
      b,
      {query(
           "near_ring_to_ring", 5.5, 0.0, ground(5.5, 0.0), 0.0, -5.0, 5.0, ground(-5.0, 5.0), kPi, true,
           "Between two points of the dense scan 5.5 and 7 m from the sensor, round the blind disc (3.9 m) under it."),
       query("into_car_shadow", 0.0, 3.0, ground(0.0, 3.0), 0.0, 9.0, 6.5, ground(9.0, 6.5), 0.0, false,
             "The goal is in the shadow behind a parked car: the scan has no ground there.")});
}

// ----------------------------------------------------------------------------------------------------------------

using SceneFactory = Scene (*)(std::uint64_t, double);

struct SceneEntry {
  const char* name;
  SceneFactory make;
};

const SceneEntry kScenes[] = {
    {"flat", flatScene},
    {"ramp_gentle", rampGentleScene},
    {"ramp_steep", rampSteepScene},
    {"hills", hillsScene},
    {"pit", pitScene},
    {"bridge", bridgeScene},
    {"pier", pierScene},
    {"tunnel", tunnelScene},
    {"rough_patch", roughPatchScene},
    {"rocks", rocksScene},
    {"car_park", carParkScene},
    {"footbridge", footbridgeScene},
    {"gallery", galleryScene},
    {"spiral", spiralScene},
    {"pockets", pocketsScene},
    {"lidar_scan", lidarScanScene},
};

}  // namespace

std::vector<std::string> sceneNames() {
  std::vector<std::string> names;
  for (const SceneEntry& e : kScenes) names.emplace_back(e.name);
  return names;
}

Scene makeScene(const std::string& name, std::uint64_t seed, double spacing_m) {
  const SceneEntry* entry = nullptr;
  for (const SceneEntry& e : kScenes)
    if (name == e.name) entry = &e;
  if (!entry) {
    std::string known;
    for (const SceneEntry& e : kScenes) known += (known.empty() ? "" : ", ") + std::string(e.name);
    throw ParameterError("unknown scene '" + name + "'; known scenes: " + known);
  }
  if (!std::isfinite(spacing_m) || !(spacing_m > 0.0)) {
    std::ostringstream os;
    os << "scene spacing_m must be finite and > 0, got " << spacing_m;
    throw ParameterError(os.str());
  }
  return entry->make(seed, spacing_m);
}

}  // namespace surfel_nav
