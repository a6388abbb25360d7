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
    heightField(r, step, [z](double, double) { return z; }, [](double, double) { return true; });
  }

  /// Vertical wall standing on segment a-b, from zlo(x, y) to zhi(x, y). Both z ends are left out: the surfaces the
  /// wall joins sample them. Noise is along the wall's horizontal normal.
  template <class Lo, class Hi>
  void wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, Lo&& zlo, Hi&& zhi) {
    const Eigen::Vector2d d = b - a;
    const double length = d.norm();
    if (!(length > 0.0)) return;
    const Eigen::Vector2d normal(-d.y() / length, d.x() / length);
    const long ns = std::max(1L, static_cast<long>(std::ceil(length / step - 1e-9)));
    for (long s = 0; s <= ns; ++s) {
      const Eigen::Vector2d p = a + d * (static_cast<double>(s) / static_cast<double>(ns));
      const double lo = zlo(p.x(), p.y());
      const double hi = zhi(p.x(), p.y());
      const long nz = static_cast<long>(std::ceil((hi - lo) / step - 1e-9));
      for (long k = 1; k < nz; ++k) {
        const double z = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(nz);
        const Eigen::Vector2d q = p + normal * (kSurfaceNoiseM * rng.gaussian());
        points.emplace_back(q.x(), q.y(), z);
      }
    }
  }

  /// Wall between constant heights.
  void wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, double zlo, double zhi) {
    wall(a, b, step, [zlo](double, double) { return zlo; }, [zhi](double, double) { return zhi; });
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
  b.heightField({-30.0, kPlateauEnd, -15.0, 15.0}, s,
                [&](double x, double y) { return in_block(x, y) ? block_z(x, y) : 0.0; }, always());
  for (const double side : {-kHalfWidth, kHalfWidth})
    b.wall({0.0, side}, {kPlateauEnd, side}, b.wallStep(), [](double, double) { return 0.0; }, block_z);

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
  return finish(name, description, b,
                {query("ground_to_plateau", -20.0, 0.0, 0.0, 0.0, 25.0, 0.0, plateau_z, 0.0, solvable, why_front),
                 query("beside_cliff_to_plateau", 22.0, 12.0, 0.0, kPi, 25.0, 0.0, plateau_z, 0.0, solvable,
                       why_side)});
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
      "under 10 deg), sampled at " + fmt(step, 3) + " m" +
      (coarse ? " (2 x spacing_m: at spacing_m it would exceed 2.5 M points)." : ".");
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
  b.heightField({-40.0, 25.0, -20.0, 20.0}, s,
                [&](double x, double y) {
                  const double z = clean_z(x, y);
                  const bool on_floor_or_ramp = floor.contains(x, y) || ramp.contains(x, y);
                  const bool rubble = !on_floor_or_ramp && (z < 0.0 || floor.distance(x, y) < crest);
                  return rubble ? z + b.rng.uniform(-0.15, 0.15) : z;
                },
                always());
  return finish(
      "pit", "Ground z = 0 (x in [-40, 25], y in [-20, 20]); pit floor z = -3 over x in [-10, 10], y in [-8, 8]; "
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
  b.heightField({-50.0, 50.0, -25.0, 25.0}, s, zero,
                [&](double x, double y) { return !under_embankment(x, y); });
  // Deck top and ramps.
  b.heightField({-foot, foot, -kHalfWidth, kHalfWidth}, s, deck_z, always());
  // Deck underside, coarser (what a body check sees above the road).
  b.heightField({-kSpanHalf, kSpanHalf, -kHalfWidth, kHalfWidth}, b.undersideStep(),
                [](double, double) { return kUndersideZ; },
                [](double x, double) { return std::abs(x) < kSpanHalf - 1e-9; });
  for (const double side : {-kHalfWidth, kHalfWidth}) {
    for (const double end : {-1.0, 1.0})  // embankment sides
      b.wall({end * kSpanHalf, side}, {end * foot, side}, b.wallStep(), zero, deck_z);
    b.wall({-kSpanHalf, side}, {kSpanHalf, side}, b.wallStep(), kUndersideZ, kDeckZ);  // deck edge faces
  }
  for (const double end : {-kSpanHalf, kSpanHalf})  // embankment end faces under the deck
    b.wall({end, -kHalfWidth}, {end, kHalfWidth}, b.wallStep(), 0.0, kUndersideZ);

  return finish(
      "bridge", "Road z = 0 (x in [-50, 50], y in [-25, 25]); bridge |y| <= 3 along x: deck z = 5 over x in [-10, 10] "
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
  b.heightField({0.0, kDeckEnd, -kHalfWidth, kHalfWidth}, b.undersideStep(),
                [](double, double) { return kUndersideZ; }, [](double x, double) { return x > 1e-9; });
  for (const double side : {-kHalfWidth, kHalfWidth}) {
    b.wall({ramp_start, side}, {0.0, side}, b.wallStep(), zero, deck_z);  // ramp sides
    b.wall({0.0, side}, {kDeckEnd, side}, b.wallStep(), kUndersideZ, kDeckZ);  // deck edge faces
  }
  b.wall({0.0, -kHalfWidth}, {0.0, kHalfWidth}, b.wallStep(), 0.0, kUndersideZ);  // ramp end face under the deck
  b.wall({kDeckEnd, -kHalfWidth}, {kDeckEnd, kHalfWidth}, b.wallStep(), kUndersideZ, kDeckZ);  // pier head

  return finish(
      "pier", "Shore z = 0 (x in [-20, 0), y in [-15, 15]); pier deck z = 1.5 (|y| <= 2, x in [0, 30], underside "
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
  b.heightField({-30.0, 30.0, -20.0, 20.0}, s,
                [&](double x, double y) { return in_bore(y) && std::abs(x) > portal ? 0.0 : ridge_z(x, y); },
                always());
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
      "tunnel", "Ground z = 0 (x in [-30, 30], y in [-20, 20]); ridge across the full width, 8 m high, 35 deg flanks "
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
  b.heightField({-30.0, 30.0, -20.0, 20.0}, s,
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
  b.heightField({-30.0, 30.0, -20.0, 20.0}, s,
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

// ----------------------------------------------------------------------------------------------------------------

using SceneFactory = Scene (*)(std::uint64_t, double);

struct SceneEntry {
  const char* name;
  SceneFactory make;
};

const SceneEntry kScenes[] = {
    {"flat", flatScene},         {"ramp_gentle", rampGentleScene}, {"ramp_steep", rampSteepScene},
    {"hills", hillsScene},       {"pit", pitScene},                {"bridge", bridgeScene},
    {"pier", pierScene},         {"tunnel", tunnelScene},          {"rough_patch", roughPatchScene},
    {"rocks", rocksScene},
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
