// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The motion check asks occupantOnSurface of every checked state, the validity check occupant of every state: about ten records a state, each read for
// its lateral distance, its layer's height (surfaceNear's two passes) and its occupancy volume (occupant's
// nearest axis). Here eight records go through each step at once: the records are transposed into lanes
// (centre x, y, z, normal x, y, z, index), and each choice is a minimum over the lanes. Every lane does
// the portable code's float operations in its order, so the answers are the same bit for bit.
#include "map/occupant_lanes.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SURFEL_NAV_OCCUPANT_LANES 1
#include <immintrin.h>
#endif

namespace surfel_nav {
namespace detail {

#ifndef SURFEL_NAV_OCCUPANT_LANES

bool haveOccupantLanes() { return false; }
bool occupantOnSurfaceLanes(const MapImpl&, const Eigen::Vector3d&, Eigen::Vector3d&, SurfacePoint&) { return false; }
bool occupantLanes(const MapImpl&, const Eigen::Vector3d&, float, float, SurfacePoint&) { return false; }

#else

bool haveOccupantLanes() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return have;
}

namespace {

using Record = MapImpl::SlotSurfel;
// A record is one 256-bit load: centre x, y, z, normal x, y, z, index, padding.
static_assert(sizeof(Record) == 32 && alignof(Record) == 32, "a slot record is 8 floats");
constexpr int kLanes = 8;
constexpr int kBatches = static_cast<int>(kLaneRecords) / kLanes;

/// The records of the columns a query's r_s disc touches, as slot indices (then padding: slot 0).
struct Gathered {
  alignas(32) std::uint32_t slot[kLaneRecords + kLanes];
  std::size_t n = 0;
};

/// Records as lanes, eight to a batch: batch j holds records 8j to 8j + 7.
template <int B>
struct Lanes {
  __m256 cx[B], cy[B], cz[B], nx[B], ny[B], nz[B];
  __m256i id[B];

  /// Batch j from the records of eight slots (an 8 x 8 transpose; the padding field is dropped).
  __attribute__((target("avx2"))) void load(int j, const Record* slots, const std::uint32_t* s) {
    const auto at = [slots, s](int k) { return reinterpret_cast<const float*>(slots + s[k]); };
    const __m256 r0 = _mm256_load_ps(at(0)), r1 = _mm256_load_ps(at(1)), r2 = _mm256_load_ps(at(2)),
                 r3 = _mm256_load_ps(at(3)), r4 = _mm256_load_ps(at(4)), r5 = _mm256_load_ps(at(5)),
                 r6 = _mm256_load_ps(at(6)), r7 = _mm256_load_ps(at(7));
    const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1), t2 = _mm256_unpacklo_ps(r2, r3),
                 t3 = _mm256_unpackhi_ps(r2, r3), t4 = _mm256_unpacklo_ps(r4, r5), t5 = _mm256_unpackhi_ps(r4, r5),
                 t6 = _mm256_unpacklo_ps(r6, r7), t7 = _mm256_unpackhi_ps(r6, r7);
    // u_k: field k (low halves) and field k + 4 (high halves) of records 0-3, then of records 4-7.
    const __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE),
                 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE),
                 u4 = _mm256_shuffle_ps(t4, t6, 0x44), u5 = _mm256_shuffle_ps(t4, t6, 0xEE),
                 u6 = _mm256_shuffle_ps(t5, t7, 0x44), u7 = _mm256_shuffle_ps(t5, t7, 0xEE);
    cx[j] = _mm256_permute2f128_ps(u0, u4, 0x20);
    cy[j] = _mm256_permute2f128_ps(u1, u5, 0x20);
    cz[j] = _mm256_permute2f128_ps(u2, u6, 0x20);
    nx[j] = _mm256_permute2f128_ps(u3, u7, 0x20);
    ny[j] = _mm256_permute2f128_ps(u0, u4, 0x31);
    nz[j] = _mm256_permute2f128_ps(u1, u5, 0x31);
    id[j] = _mm256_castps_si256(_mm256_permute2f128_ps(u2, u6, 0x31));
  }
};

__attribute__((target("avx2"))) inline float minLane(__m256 v) {
  v = _mm256_min_ps(v, _mm256_permute2f128_ps(v, v, 1));
  v = _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0x4E));
  v = _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0xB1));
  return _mm256_cvtss_f32(v);
}

__attribute__((target("avx2"))) inline __m256 select(__m256 mask, __m256 a, __m256 b) {
  return _mm256_blendv_ps(b, a, mask);  // mask ? a : b
}

/// min(a, b) of signed 64-bit lanes.
__attribute__((target("avx2"))) inline __m256i min64(__m256i a, __m256i b) {
  return _mm256_blendv_epi8(a, b, _mm256_cmpgt_epi64(a, b));
}

/// The lane of the lowest rank (d2, index) among those `eligible` (rank() of the portable code): d2 >= 0 and
/// not NaN, so its bits order as its values do, and (bits << 32 | index) is one positive 64-bit key; an
/// ineligible lane's key has bits 0x7fffffff, above any float's. The indices are a map's surfels, one record
/// each: the lane is unique. Returns 8 batch + lane, -1 if no lane is eligible.
template <int B>
__attribute__((target("avx2"))) inline int lowestRank(const __m256i* id, const __m256* d2, const __m256* eligible) {
  const __m256i never = _mm256_set1_epi32(0x7fffffff);
  __m256i lo = _mm256_set1_epi64x(std::numeric_limits<std::int64_t>::max());
  for (int j = 0; j < B; ++j) {
    const __m256i bits = _mm256_blendv_epi8(never, _mm256_castps_si256(d2[j]), _mm256_castps_si256(eligible[j]));
    lo = min64(lo, min64(_mm256_unpacklo_epi32(id[j], bits), _mm256_unpackhi_epi32(id[j], bits)));
  }
  lo = min64(lo, _mm256_permute2x128_si256(lo, lo, 1));
  lo = min64(lo, _mm256_shuffle_epi32(lo, 0x4E));
  const std::uint64_t key = static_cast<std::uint64_t>(_mm256_extract_epi64(lo, 0));
  if ((key >> 32) == 0x7fffffffu) return -1;
  const __m256i best_id = _mm256_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(key)));
  std::uint64_t hits = 0;  // bit 8 j + lane: that lane holds the index
  for (int j = 0; j < B; ++j)
    hits |= static_cast<std::uint64_t>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(id[j], best_id))) &
                                       _mm256_movemask_ps(eligible[j]))
            << (kLanes * j);
  return hits ? __builtin_ctzll(hits) : -1;
}

/// One query's three passes over B batches of its gathered records (lanes from g.n on are padding), in its
/// two dependent halves.
template <int B>
struct Query {
  const MapImpl& m;
  const Eigen::Vector3d& line;
  const Eigen::Vector3f& p;
  const Gathered& g;
  Lanes<B> r;
  __m256 ex[B], ey[B], lat2[B], z[B], held[B];
  Eigen::Vector3d followed;
  float followed_z = 0.f;  // followed's z in the local frame, m.toLocal(followed).z()

  Query(const MapImpl& m_, const Eigen::Vector3d& line_, const Eigen::Vector3f& p_, const Gathered& g_)
      : m(m_), line(line_), p(p_), g(g_) {}

  /// Passes 1 and 2 (surfaceNear's): each record's lateral distance, its layer's height at p (MapImpl::layerZ)
  /// and that height's distance from p; the least distance among the records within r_s; within that layer
  /// (layer_gap deep) the horizontally nearest record gives the followed height. False where none does (not
  /// reached: the record of the least distance is one).
  __attribute__((target("avx2"))) bool followSurface() {
    const float r2 = m.reach * m.reach;
    const float held_lat2 = 1.01f * (r2 + m.half_thickness * m.half_thickness);  // as the portable code
    const __m256 px = _mm256_set1_ps(p.x()), py = _mm256_set1_ps(p.y()), pz = _mm256_set1_ps(p.z());
    const __m256 inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
    const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256d oz = _mm256_set1_pd(m.origin.z());
    __m256 dz[B], within[B], round_trip[B];
    __m256 least_dz = inf;
    for (int j = 0; j < B; ++j) {
      r.load(j, m.slots.data(), g.slot + j * kLanes);
      const __m256 real = _mm256_castsi256_ps(
          _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(g.n) - j * kLanes), lane));  // not padding
      const __m256 dx = _mm256_sub_ps(r.cx[j], px), dy = _mm256_sub_ps(r.cy[j], py);         // lateral2: centre - p
      lat2[j] = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy));
      held[j] = _mm256_and_ps(real, _mm256_cmp_ps(lat2[j], _mm256_set1_ps(held_lat2), _CMP_NGT_UQ));
      within[j] = _mm256_and_ps(real, _mm256_cmp_ps(lat2[j], _mm256_set1_ps(r2), _CMP_NGT_UQ));
      ex[j] = _mm256_sub_ps(px, r.cx[j]);  // layerZ's x - e.x and axial's q: p - centre
      ey[j] = _mm256_sub_ps(py, r.cy[j]);
      const __m256 tilt = _mm256_add_ps(_mm256_mul_ps(r.nx[j], ex[j]), _mm256_mul_ps(r.ny[j], ey[j]));
      const __m256 steep = _mm256_cmp_ps(r.nz[j], _mm256_set1_ps(MapImpl::kSteepLayerNormalZ), _CMP_LT_OQ);
      z[j] = select(steep, r.cz[j], _mm256_sub_ps(r.cz[j], _mm256_div_ps(tilt, r.nz[j])));
      dz[j] = _mm256_and_ps(_mm256_sub_ps(z[j], pz), abs_mask);
      // Each height as the followed point would carry it, to the world frame (double) and back:
      // toLocal(toWorld(z)), worked out for every lane here, off the path from the choice to pass 3.
      const __m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(z[j])),
                    hi = _mm256_cvtps_pd(_mm256_extractf128_ps(z[j], 1));
      round_trip[j] = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_sub_pd(_mm256_add_pd(hi, oz), oz)),
                                      _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_add_pd(lo, oz), oz)));
      least_dz = _mm256_min_ps(least_dz, select(within[j], dz[j], inf));
    }
    const float best_dz = minLane(least_dz);
    followed = line;
    followed_z = p.z();
    if (!std::isfinite(best_dz)) return true;  // nothing within r_s: the line's own height
    const __m256 bound = _mm256_set1_ps(best_dz + m.layer_gap);
    __m256 in_layer[B];
    for (int j = 0; j < B; ++j) in_layer[j] = _mm256_and_ps(within[j], _mm256_cmp_ps(dz[j], bound, _CMP_NGT_UQ));
    const int k = lowestRank<B>(r.id, lat2, in_layer);
    if (k < 0) return false;
    alignas(32) float zs[kLanes], local[kLanes];
    _mm256_store_ps(zs, z[k / kLanes]);
    _mm256_store_ps(local, round_trip[k / kLanes]);
    followed.z() = m.toWorld(Eigen::Vector3f(p.x(), p.y(), zs[k % kLanes])).z();
    followed_z = local[k % kLanes];
    return true;
  }

  /// Pass 3 (occupant's): among the held records whose volume (|h| <= half along the normal, within r_s of
  /// its axis) holds the point on that layer, the nearest axis, as NearestAxis::result() gives it (none: an
  /// empty SurfacePoint). axial(): h = q . n, rho^2 = max(0, |q|^2 - h^2), each a sum in Eigen's order for
  /// three terms, q0 + (q1 + q2); the occupant's layer height at p is pass 1's.
  __attribute__((target("avx2"))) SurfacePoint occupant() const {
    const float r2 = m.reach * m.reach;
    const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256 qz_at = _mm256_set1_ps(followed_z), half = _mm256_set1_ps(m.half_thickness);
    const __m256 zero = _mm256_setzero_ps();
    __m256 h[B], rho2[B], eligible[B];
    for (int j = 0; j < B; ++j) {
      const __m256 qz = _mm256_sub_ps(qz_at, r.cz[j]);
      h[j] = _mm256_add_ps(_mm256_mul_ps(ex[j], r.nx[j]),
                           _mm256_add_ps(_mm256_mul_ps(ey[j], r.ny[j]), _mm256_mul_ps(qz, r.nz[j])));
      const __m256 q2 =
          _mm256_add_ps(_mm256_mul_ps(ex[j], ex[j]), _mm256_add_ps(_mm256_mul_ps(ey[j], ey[j]), _mm256_mul_ps(qz, qz)));
      rho2[j] = _mm256_max_ps(_mm256_sub_ps(q2, _mm256_mul_ps(h[j], h[j])), zero);  // std::max(0, x): 0 for NaN, +0
      eligible[j] =
          _mm256_and_ps(held[j], _mm256_and_ps(_mm256_cmp_ps(rho2[j], _mm256_set1_ps(r2), _CMP_NGT_UQ),
                                               _mm256_cmp_ps(_mm256_and_ps(h[j], abs_mask), half, _CMP_NGT_UQ)));
    }
    SurfacePoint out;
    const int k = lowestRank<B>(r.id, rho2, eligible);
    if (k < 0) return out;
    alignas(32) float lane_h[kLanes], lane_rho2[kLanes], lane_z[kLanes];
    _mm256_store_ps(lane_h, h[k / kLanes]);
    _mm256_store_ps(lane_rho2, rho2[k / kLanes]);
    _mm256_store_ps(lane_z, z[k / kLanes]);
    out.surfel = m.slots[g.slot[k]].id;
    out.position = m.toWorld(Eigen::Vector3f(p.x(), p.y(), lane_z[k % kLanes]));
    out.position.head<2>() = followed.head<2>();
    out.lateral_m = std::sqrt(lane_rho2[k % kLanes]);
    out.offset_m = lane_h[k % kLanes];
    return out;
  }
};

/// Slot indices appended run by run to a Gathered, then a batch of padding. Without a branch per record: a run
/// of up to eight records is written as one vector of slot indices.
struct SlotAppender {
  Gathered& g;
  std::size_t n = 0;
  bool fits = true;

  /// The records [first, first + count); once they overflow kLaneRecords, nothing more.
  __attribute__((target("avx2"))) void add(std::uint32_t first, std::size_t count) {
    if (!fits || count > kLaneRecords - n) {
      fits = false;
      return;
    }
    if (count <= static_cast<std::size_t>(kLanes)) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.slot + n),
                          _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(first)),
                                           _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
    } else {
      for (std::size_t k = 0; k < count; ++k) g.slot[n + k] = first + static_cast<std::uint32_t>(k);
    }
    n += count;
  }
  /// The padding after the records; false where they overflowed.
  __attribute__((target("avx2"))) bool finish() {
    if (!fits) return false;
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.slot + n), _mm256_setzero_si256());
    g.n = n;
    return true;
  }
};

/// The records of the columns the r_s disc around p touches (every one: no z-window), as the portable code
/// walks them; false where they are more than kLaneRecords.
__attribute__((target("avx2"), flatten)) bool gather(const MapImpl& m, const Eigen::Vector3f& p, Gathered& g) {
  SlotAppender out{g};
  m.surfel_grid.forEachColumnRun(p.x(), p.y(), m.reach, [&](const std::uint32_t* starts, int columns)
                                                            __attribute__((target("avx2"))) {
    out.add(starts[0], starts[columns] - starts[0]);
  });
  return out.finish();
}

/// The records occupant() reads: those of the columns the r_s disc around p touches whose tiles meet the
/// z-window [zlo, zhi] (MapImpl::forEachRecordRun: a state far above or below every surface reads none);
/// false where they are more than kLaneRecords.
__attribute__((target("avx2"), flatten)) bool gatherWindow(const MapImpl& m, const Eigen::Vector3f& p, float zlo,
                                                           float zhi, Gathered& g) {
  SlotAppender out{g};
  const Record* const first = m.slots.data();
  m.forEachRecordRun(p.x(), p.y(), m.reach, zlo, zhi, [&](const Record* b, const Record* e)
                                                          __attribute__((target("avx2"))) {
    out.add(static_cast<std::uint32_t>(b - first), static_cast<std::size_t>(e - b));
  });
  return out.finish();
}

template <int B>
__attribute__((target("avx2"))) bool one(const MapImpl& m, const Eigen::Vector3d& line, const Eigen::Vector3f& p,
                                         const Gathered& g, Eigen::Vector3d& on, SurfacePoint& occupant) {
  Query<B> q(m, line, p, g);
  if (!q.followSurface()) return false;
  occupant = q.occupant();
  on = q.followed;
  return true;
}

__attribute__((target("avx2"))) bool lanes(const MapImpl& m, const Eigen::Vector3d& line, Eigen::Vector3d& on,
                                           SurfacePoint& occupant) {
  const Eigen::Vector3f p = m.toLocal(line);
  Gathered g;
  if (!gather(m, p, g)) return false;
  // As few batches as hold the records, each count its own code (no loop of unknown length).
  switch ((g.n + kLanes - 1) / kLanes) {
    case 0:
    case 1: return one<1>(m, line, p, g, on, occupant);
    case 2: return one<2>(m, line, p, g, on, occupant);
    case 3: return one<3>(m, line, p, g, on, occupant);
    case 4: return one<4>(m, line, p, g, on, occupant);
    default:
      for (std::size_t k = g.n + kLanes; k < kLaneRecords; ++k) g.slot[k] = 0;
      return one<kBatches>(m, line, p, g, on, occupant);
  }
}

/// occupant()'s choice over B batches of gathered records (NearestAxis): q = p - centre, h = q . n,
/// rho^2 = max(0, |q|^2 - h^2), each sum in Eigen's order for three terms, q0 + (q1 + q2); a record is eligible
/// unless rho^2 > r_s^2 or |h| > half (NaN: eligible, as the portable test); the lowest rank (rho^2, index) wins.
/// The result as NearestAxis::result() gives it, the chosen lane's h and rho^2 being the portable ones.
template <int B>
__attribute__((target("avx2"))) SurfacePoint nearestAxis(const MapImpl& m, const Eigen::Vector3d& pw,
                                                         const Eigen::Vector3f& p, float half_depth,
                                                         const Gathered& g) {
  Lanes<B> r;
  const __m256 px = _mm256_set1_ps(p.x()), py = _mm256_set1_ps(p.y()), pz = _mm256_set1_ps(p.z());
  const __m256 r2 = _mm256_set1_ps(m.reach * m.reach), half = _mm256_set1_ps(half_depth);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 zero = _mm256_setzero_ps();
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  __m256 h[B], rho2[B], eligible[B];
  for (int j = 0; j < B; ++j) {
    r.load(j, m.slots.data(), g.slot + j * kLanes);
    const __m256 real = _mm256_castsi256_ps(
        _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(g.n) - j * kLanes), lane));  // not padding
    const __m256 qx = _mm256_sub_ps(px, r.cx[j]), qy = _mm256_sub_ps(py, r.cy[j]), qz = _mm256_sub_ps(pz, r.cz[j]);
    h[j] = _mm256_add_ps(_mm256_mul_ps(qx, r.nx[j]),
                         _mm256_add_ps(_mm256_mul_ps(qy, r.ny[j]), _mm256_mul_ps(qz, r.nz[j])));
    const __m256 q2 =
        _mm256_add_ps(_mm256_mul_ps(qx, qx), _mm256_add_ps(_mm256_mul_ps(qy, qy), _mm256_mul_ps(qz, qz)));
    rho2[j] = _mm256_max_ps(_mm256_sub_ps(q2, _mm256_mul_ps(h[j], h[j])), zero);  // std::max(0, x): 0 for NaN, +0
    eligible[j] = _mm256_and_ps(real, _mm256_and_ps(_mm256_cmp_ps(rho2[j], r2, _CMP_NGT_UQ),
                                                    _mm256_cmp_ps(_mm256_and_ps(h[j], abs_mask), half, _CMP_NGT_UQ)));
  }
  SurfacePoint out;
  const int k = lowestRank<B>(r.id, rho2, eligible);
  if (k < 0) return out;
  alignas(32) float lane_h[kLanes], lane_rho2[kLanes];
  _mm256_store_ps(lane_h, h[k / kLanes]);
  _mm256_store_ps(lane_rho2, rho2[k / kLanes]);
  const Record& best = m.slots[g.slot[k]];
  out.surfel = best.id;
  out.position = m.toWorld(Eigen::Vector3f(p.x(), p.y(), MapImpl::layerZ(best.centre, best.normal, p.x(), p.y())));
  out.position.head<2>() = pw.head<2>();
  out.lateral_m = std::sqrt(lane_rho2[k % kLanes]);
  out.offset_m = lane_h[k % kLanes];
  return out;
}

__attribute__((target("avx2"))) bool occupantByLanes(const MapImpl& m, const Eigen::Vector3d& pw, float half,
                                                     float win, SurfacePoint& occupant) {
  const Eigen::Vector3f p = m.toLocal(pw);
  Gathered g;
  if (!gatherWindow(m, p, p.z() - win, p.z() + win, g)) return false;
  switch ((g.n + kLanes - 1) / kLanes) {
    case 0: occupant = SurfacePoint(); return true;  // no record near: most states far from every surface
    case 1: occupant = nearestAxis<1>(m, pw, p, half, g); return true;
    case 2: occupant = nearestAxis<2>(m, pw, p, half, g); return true;
    case 3: occupant = nearestAxis<3>(m, pw, p, half, g); return true;
    case 4: occupant = nearestAxis<4>(m, pw, p, half, g); return true;
    default:
      for (std::size_t k = g.n + kLanes; k < kLaneRecords; ++k) g.slot[k] = 0;
      occupant = nearestAxis<kBatches>(m, pw, p, half, g);
      return true;
  }
}

}  // namespace

bool occupantOnSurfaceLanes(const MapImpl& m, const Eigen::Vector3d& line, Eigen::Vector3d& on,
                            SurfacePoint& occupant) {
  return haveOccupantLanes() && lanes(m, line, on, occupant);
}

bool occupantLanes(const MapImpl& m, const Eigen::Vector3d& p, float half, float win, SurfacePoint& occupant) {
  return haveOccupantLanes() && occupantByLanes(m, p, half, win, occupant);
}

#endif

}  // namespace detail
}  // namespace surfel_nav
