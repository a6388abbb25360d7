// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Arbitrary bytes as a cloud and map parameters: SurfelMap::build. The bytes choose the parameters (within
// their valid ranges, or raw values that must give a ParameterError) and a cloud of at most 8 000 points:
// raw coordinates (NaN, Inf, huge, denormal), a height field with an offset of up to UTM size and beyond,
// stacks of duplicates, or dense int16 clusters. Checks: only ParameterError / CloudError; valid parameters
// are never refused; a built map has finite critics and costs in [0, M], unit upward normals, answers
// queries, and is the same with 1 and 2 threads.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "surfel_nav/map/surfel_map.hpp"

namespace {

using surfel_nav::fuzz::fail;
// The instrumented map build is many times slower than a release build (45-130x while its numeric sources had
// comparison tracing, see cmake/Sanitizers.cmake); at 20 000 points a dense neighbourhood or the outlier
// filter on wild coordinates took over libFuzzer's 10 s per input (CI, 2 cores). With 8 000 points and that
// tracing off, no input of 18 seeds x 4 000 took 2 s here; logic needs no bigger clouds.
constexpr std::size_t kMaxPoints = 8000;

double specialValue(FuzzedDataProvider& in) {
  static const double kValues[] = {0.0,
                                   -0.0,
                                   1.0,
                                   -1.0,
                                   1e-300,
                                   std::numeric_limits<double>::denorm_min(),
                                   1e9,
                                   -1e9,
                                   1e30,
                                   -1e30,
                                   1e300,
                                   -1e300,
                                   std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::lowest(),
                                   std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::quiet_NaN()};
  return in.PickValueInArray(kValues);
}

/// A parameter value: usually in [lo, hi], sometimes any double (NaN, Inf, negative, huge) when `raw`.
double param(FuzzedDataProvider& in, bool raw, double lo, double hi) {
  if (raw && in.ConsumeBool()) return in.ConsumeBool() ? specialValue(in) : in.ConsumeFloatingPoint<double>();
  return in.ConsumeFloatingPointInRange(lo, hi);
}

surfel_nav::SurfelMapParams makeParams(FuzzedDataProvider& in, bool raw) {
  surfel_nav::SurfelMapParams p;
  p.num_threads = 1;
  // Within the fuzzer's RSS limit, and it bounds the work of a sparse cloud over a large area (the dense
  // column grid costs area / d_s^2, and its passes were the slow part of sparse wide clouds instrumented:
  // 16 MB, not the 64 MB it was).
  p.memory_limit_bytes = std::size_t{16} << 20;
  if (in.ConsumeProbability<float>() < 0.1f) p.memory_limit_bytes = in.ConsumeIntegralInRange<std::size_t>(1, 1 << 22);
  p.sampling_voxel_m = param(in, raw, 0.05, 1.0);
  p.neighbor_radius_m = raw ? param(in, raw, 0.05, 4.0) : p.sampling_voxel_m * in.ConsumeFloatingPointInRange(1.0, 4.0);
  p.disc_radius_m = in.ConsumeBool() ? 0.0 : param(in, raw, 0.01, 1.0);
  p.surface_reach_m = in.ConsumeBool() ? 0.0 : p.sampling_voxel_m * param(in, raw, 0.5, 2.0);
  p.min_neighbors = in.ConsumeIntegralInRange(raw ? -1 : 3, 24);
  p.plane_fit = in.ConsumeBool() ? surfel_nav::PlaneFit::Ransac : surfel_nav::PlaneFit::Pca;
  p.ransac_threshold_m = param(in, raw, 0.005, 0.2);
  p.ransac_max_iterations = in.ConsumeIntegralInRange(raw ? -2 : 1, 200);
  p.ransac_confidence = param(in, raw, 0.5, 0.999);
  p.elevation_m = param(in, raw, 0.0, 0.5);
  p.waffle_step_m = param(in, raw, 0.01, 0.2);
  p.volume_thickness_m = param(in, raw, 0.05, 1.0);
  if (in.ConsumeBool()) p.preprocess.voxel_leaf_m = param(in, raw, 0.02, 0.5);
  if (in.ConsumeProbability<float>() < 0.2f) {
    p.preprocess.sor_k = in.ConsumeIntegralInRange(raw ? -1 : 1, 12);
    p.preprocess.sor_stddev = param(in, raw, 0.5, 3.0);
  }
  if (in.ConsumeBool()) {  // the robot-facing critic ranges and weights
    surfel_nav::CriticParams& c = p.critics;
    for (surfel_nav::CriticRange* r : {&c.tilt_deg, &c.roughness_m, &c.height_diff_m, &c.clearance_m}) {
      const double a = param(in, raw, 0.0, 45.0), b = param(in, raw, 0.0, 45.0);
      *r = {std::min(a, b), std::max(a, b)};
      if (raw && in.ConsumeBool()) std::swap(r->min, r->max);
    }
    for (double* w : {&c.w_tilt, &c.w_roughness, &c.w_height_diff, &c.w_clearance}) *w = param(in, raw, 0.0, 1.0);
    if (!raw && c.w_tilt + c.w_roughness + c.w_height_diff + c.w_clearance <= 0.0) c.w_tilt = 1.0;
    c.max_cost = param(in, raw, 1.0, 1000.0);
  }
  return p;
}

Eigen::Vector3d offsetOf(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 5)) {
    case 0: return Eigen::Vector3d::Zero();
    case 1: return {600000.0, 6600000.0, 120.0};  // UTM
    case 2: return {-4.0e6, 1.0e7, -400.0};
    case 3: return {1e9, -1e9, 1e6};
    case 4: return {0.0, 0.0, in.ConsumeFloatingPoint<double>()};
    default:
      return {in.ConsumeFloatingPoint<double>(), in.ConsumeFloatingPoint<double>(), in.ConsumeFloatingPoint<double>()};
  }
}

std::vector<Eigen::Vector3d> makeCloud(FuzzedDataProvider& in, std::size_t max_points) {
  std::vector<Eigen::Vector3d> pts;
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: {  // raw coordinates, each a double, a float, a special value or a small integer step
      while (pts.size() < max_points && in.remaining_bytes() > 0) {
        Eigen::Vector3d p;
        for (int k = 0; k < 3; ++k) {
          switch (in.ConsumeIntegralInRange(0, 3)) {
            case 0: p[k] = in.ConsumeFloatingPoint<double>(); break;
            case 1: p[k] = in.ConsumeFloatingPoint<float>(); break;
            case 2: p[k] = specialValue(in); break;
            default: p[k] = 0.05 * in.ConsumeIntegral<std::int8_t>(); break;
          }
        }
        pts.push_back(p);
      }
      break;
    }
    case 1: {  // a height field (up to 141 x 141), offset far from the origin, with raw points mixed in
      const int nx = in.ConsumeIntegralInRange(1, 141), ny = in.ConsumeIntegralInRange(1, 141);
      const double spacing = in.ConsumeFloatingPointInRange(0.01, 0.5);
      const double sx = in.ConsumeFloatingPointInRange(-2.0, 2.0), sy = in.ConsumeFloatingPointInRange(-2.0, 2.0);
      const double amp = in.ConsumeFloatingPointInRange(0.0, 3.0), wave = in.ConsumeFloatingPointInRange(0.1, 5.0);
      const double step = in.ConsumeBool() ? in.ConsumeFloatingPointInRange(0.0, 2.0) : 0.0;
      const Eigen::Vector3d o = offsetOf(in);
      for (int j = 0; j < ny && pts.size() < max_points; ++j)
        for (int i = 0; i < nx && pts.size() < max_points; ++i) {
          const double x = i * spacing, y = j * spacing;
          const double z = sx * x + sy * y + amp * std::sin(x / wave) * std::cos(y / wave) + (i > nx / 2 ? step : 0.0);
          pts.push_back(o + Eigen::Vector3d(x, y, z));
        }
      while (in.remaining_bytes() >= 4 && !pts.empty()) {  // edits: NaN, Inf, outliers, duplicates
        const std::size_t i = in.ConsumeIntegralInRange<std::size_t>(0, pts.size() - 1);
        switch (in.ConsumeIntegralInRange(0, 3)) {
          case 0: pts[i][in.ConsumeIntegralInRange(0, 2)] = specialValue(in); break;
          case 1: pts[i].z() += in.ConsumeFloatingPointInRange(-5.0, 5.0); break;
          case 2:
            if (pts.size() < max_points) pts.push_back(pts[i]);
            break;
          default: pts[i] = pts[in.ConsumeIntegralInRange<std::size_t>(0, pts.size() - 1)]; break;
        }
      }
      break;
    }
    case 2: {  // a few distinct points, each repeated many times (exactly or with a tiny jitter)
      std::vector<Eigen::Vector3d> base;
      const int nb = in.ConsumeIntegralInRange(1, 12);
      const Eigen::Vector3d o = offsetOf(in);
      for (int b = 0; b < nb; ++b)
        base.push_back(o + Eigen::Vector3d(0.1 * in.ConsumeIntegral<std::int8_t>(),
                                           0.1 * in.ConsumeIntegral<std::int8_t>(),
                                           0.1 * in.ConsumeIntegral<std::int8_t>()));
      const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(1, max_points);
      const double jitter = in.ConsumeBool() ? 0.0 : in.ConsumeFloatingPointInRange(0.0, 1e-3);
      for (std::size_t k = 0; k < n; ++k) {
        const double t = jitter * std::sin(static_cast<double>(k));
        pts.push_back(base[k % base.size()] + Eigen::Vector3d(t, -t, 0.5 * t));
      }
      break;
    }
    default: {  // dense int16 clusters at a chosen scale
      const double scale = in.ConsumeFloatingPointInRange(1e-4, 10.0);
      const Eigen::Vector3d o = offsetOf(in);
      while (pts.size() < max_points && in.remaining_bytes() >= 6)
        pts.push_back(o + scale * Eigen::Vector3d(in.ConsumeIntegral<std::int16_t>(),
                                                  in.ConsumeIntegral<std::int16_t>(),
                                                  in.ConsumeIntegral<std::int16_t>()));
      break;
    }
  }
  return pts;
}

void checkMap(const surfel_nav::SurfelMap& map, const surfel_nav::SurfelMapParams& p, std::size_t n_in) {
  const double M = p.critics.max_cost;
  if (map.size() != map.stats().surfels) fail("stats().surfels differs from size()");
  if (map.stats().points_in != n_in || map.stats().points_used > n_in) fail("point counts in the stats are wrong");
  std::size_t traversable = 0;
  for (const surfel_nav::Surfel& s : map.surfels()) {
    if (!s.center.allFinite()) fail("a non-finite surfel centre");
    if (!(s.cost >= 0.f && s.cost <= static_cast<float>(M) * 1.0001f))
      fail("a cost outside [0, M]: " + std::to_string(s.cost));
    if (!std::isfinite(s.tilt_deg) || !std::isfinite(s.roughness_m) || !std::isfinite(s.height_diff_m) ||
        !std::isfinite(s.clearance_m))
      fail("a non-finite critic");
    if (!(s.failed & surfel_nav::kTooFewPoints)) {
      if (!(std::abs(s.normal.norm() - 1.f) < 1e-3f) || s.normal.z() < 0.f)
        fail("a normal that is not unit and upward");
    } else if (s.cost != static_cast<float>(M)) {
      fail("a too-few-points surfel whose cost is not M");
    }
    traversable += s.traversable();
  }
  if (traversable != map.stats().traversable) fail("stats().traversable miscounts");
  for (std::size_t k = 0; k < map.size() && k < 32; ++k) {
    const std::size_t i = (k * 7919) % map.size();
    const Eigen::Vector3d e = map.elevatedPosition(i);
    const auto o = map.occupant(e);
    if (o && std::isnan(map.surfel(o.surfel).cost)) fail("occupant() gives a surfel with a NaN cost");
    const auto sp = map.surfaceNear(e, 0.5);
    if (sp && !sp.position.allFinite()) fail("surfaceNear() gives a non-finite position");
    (void)map.layersAt(e.x(), e.y());
    const auto sn = map.snap(e + Eigen::Vector3d(0.1, -0.1, 0.3), 1.0,
                             [&](std::uint32_t j) { return map.surfel(j).traversable(); });
    if (sn && !sn.position.allFinite()) fail("snap() gives a non-finite position");
    (void)map.occupant(e);
  }
}

bool sameSurfels(const surfel_nav::SurfelMap& a, const surfel_nav::SurfelMap& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const surfel_nav::Surfel &x = a.surfel(i), &y = b.surfel(i);
    if (x.center != y.center || std::memcmp(x.normal.data(), y.normal.data(), sizeof(float) * 3) != 0 ||
        std::memcmp(&x.tilt_deg, &y.tilt_deg, 5 * sizeof(float)) != 0 || x.num_neighbors != y.num_neighbors ||
        x.failed != y.failed)
      return false;
  }
  return true;
}

/// SURFEL_NAV_FUZZ_VERBOSE=1: what an input means (to triage a crash or a timeout).
void describe(const surfel_nav::SurfelMapParams& p, const std::vector<Eigen::Vector3d>& pts, bool raw) {
  if (!std::getenv("SURFEL_NAV_FUZZ_VERBOSE")) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::size_t finite = 0;
  for (const auto& q : pts)
    if (q.allFinite()) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      ++finite;
    }
  std::fprintf(stderr,
               "raw=%d d_s=%g r_s=%g reach=%g disc=%g min_nb=%d fit=%d thr=%g iters=%d conf=%g d_e=%g step=%g thick=%g "
               "voxel=%g sor_k=%d sor_sd=%g mem=%zu\n  %zu points (%zu finite) in [%g %g %g] .. [%g %g %g]\n",
               raw, p.sampling_voxel_m, p.neighbor_radius_m, p.surface_reach_m, p.disc_radius_m, p.min_neighbors,
               static_cast<int>(p.plane_fit), p.ransac_threshold_m, p.ransac_max_iterations, p.ransac_confidence,
               p.elevation_m, p.waffle_step_m, p.volume_thickness_m, p.preprocess.voxel_leaf_m, p.preprocess.sor_k,
               p.preprocess.sor_stddev, p.memory_limit_bytes, pts.size(), finite, lo.x(), lo.y(), lo.z(), hi.x(),
               hi.y(), hi.z());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surfel_nav;
  FuzzedDataProvider in(data, size);
  const bool raw = in.ConsumeProbability<float>() < 0.25f;
  const bool twice = in.ConsumeProbability<float>() < 0.125f;
  SurfelMapParams params = makeParams(in, raw);
  // Raw parameters may be valid but extreme (r_s of kilometres); a small cloud keeps such runs quick.
  const std::vector<Eigen::Vector3d> pts = makeCloud(in, raw ? 2000 : kMaxPoints);
  describe(params, pts, raw);
  bool param_error = false;
  SurfelMap map;
  const bool built = fuzz::expectOnlyErrors("SurfelMap::build", [&] {
    try {
      map = SurfelMap::build(pts, params);
    } catch (const ParameterError&) {
      param_error = true;
      throw;
    }
  });
  if (param_error && !raw) fail("valid parameters refused");
  if (!built) return 0;
  checkMap(map, params, pts.size());
  if (std::getenv("SURFEL_NAV_FUZZ_VERBOSE")) {
    double nb = 0;
    for (const surfel_nav::Surfel& s : map.surfels()) nb += s.num_neighbors;
    std::fprintf(stderr, "  surfels %zu neighbours %.0f\n", map.size(), nb);
  }
  if (twice && pts.size() <= 5000) {
    params.num_threads = 2;
    SurfelMap other;
    if (!fuzz::expectOnlyErrors("SurfelMap::build (2 threads)", [&] { other = SurfelMap::build(pts, params); }))
      fail("the build with 2 threads failed where 1 thread succeeded");
    if (!sameSurfels(map, other)) fail("the map differs between 1 and 2 threads");
  }
  return 0;
}
