// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Multi-layer spatial queries of SurfelMap: every query reads the column grid of elevated surfels within a
// z-window, so surfaces stacked over one x, y (a deck and the road under it) are found and kept apart.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "map/occupant_lanes.hpp"
#include "map/surfel_map_impl.hpp"

namespace surfel_nav {
namespace {

/// Vertical extent a query must add to a z-window so that surfels up to ~63 deg tilt whose plane passes
/// through the window are found within `reach` horizontally.
float slopeMargin(float reach) { return 2.f * reach; }

using Record = detail::MapImpl::SlotSurfel;

/// c ? a : b without a branch (compilers branch on a float select): the choices below depend on the data,
/// a coin toss to the branch predictor per record.
inline float pick(bool c, float a, float b) {
  std::uint32_t ia, ib;
  std::memcpy(&ia, &a, sizeof ia);
  std::memcpy(&ib, &b, sizeof ib);
  const std::uint32_t mask = 0u - static_cast<std::uint32_t>(c);
  const std::uint32_t r = (ia & mask) | (ib & ~mask);
  float out;
  std::memcpy(&out, &r, sizeof out);
  return out;
}

/// Squared horizontal distance of p from rec's elevated centre.
inline float lateral2(const Record& rec, const Eigen::Vector3f& p) {
  return (rec.centre.head<2>() - p.head<2>()).squaredNorm();
}

/// A choice's rank: squared distance d2 (>= 0, not NaN: its float bits order as its values do), then surfel
/// index, as one integer, all ones when not eligible; the lowest wins (the nearer, the lower index on a tie).
/// Taking the minimum of ranks is a compare and a conditional move: a chain of one cycle or two per candidate,
/// where comparing the floats, then the indices, then selecting each field is several.
inline std::uint64_t rank(float d2, std::uint32_t i, bool eligible) {
  std::uint32_t bits;
  std::memcpy(&bits, &d2, sizeof bits);
  return ((static_cast<std::uint64_t>(bits) << 32) | i) | (std::uint64_t{0} - static_cast<std::uint64_t>(!eligible));
}
constexpr std::uint64_t kNoRank = ~std::uint64_t{0};
inline float rankDistance2(std::uint64_t r) {
  const std::uint32_t bits = static_cast<std::uint32_t>(r >> 32);
  float d2;
  std::memcpy(&d2, &bits, sizeof d2);
  return d2;
}

/// surfaceNear's pass 1 for one record: a surfel within r_s of p horizontally (lat2, lateral2() <= r_s^2), its
/// layer's height at p's x, y.
struct LayerCandidate {
  const Record* rec;
  float lat2, z, dz;
  LayerCandidate() = default;
  LayerCandidate(const Record& rec_, const Eigen::Vector3f& p, float lat2_)
      : rec(&rec_),
        lat2(lat2_),
        z(detail::MapImpl::layerZ(rec_.centre, rec_.normal, p.x(), p.y())),
        dz(std::abs(z - p.z())) {}
};

/// surfaceNear's pass 2: within the layer best_dz found (layer_gap deep), the horizontally nearest surfel
/// (the lower index on a tie) gives the plane.
struct NearestInLayer {
  float best_dz, layer_gap;
  std::uint64_t best = kNoRank;  // rank(lat2, surfel) of the best so far
  const Record* best_rec = nullptr;
  /// Without branches on the data: ranks and conditional moves.
  void consider(const LayerCandidate& c) {
    const std::uint64_t r = rank(c.lat2, c.rec->id, !(c.dz > best_dz + layer_gap));
    const bool better = r < best;
    best = better ? r : best;
    best_rec = better ? c.rec : best_rec;
  }
  std::uint32_t surfel() const { return static_cast<std::uint32_t>(best); }  // kNone if none
  /// The chosen surfel's layer height at p (LayerCandidate::z, the same arithmetic; needs a choice).
  float z(const Eigen::Vector3f& p) const {
    return detail::MapImpl::layerZ(best_rec->centre, best_rec->normal, p.x(), p.y());
  }
  /// The SurfacePoint for query pw (p: local).
  SurfacePoint result(const detail::MapImpl& m, const Eigen::Vector3d& pw, const Eigen::Vector3f& p) const {
    SurfacePoint out;
    if (best == kNoRank) return out;
    out.surfel = surfel();
    out.position = m.toWorld(Eigen::Vector3f(p.x(), p.y(), z(p)));
    out.position.head<2>() = pw.head<2>();
    out.lateral_m = std::sqrt(rankDistance2(best));
    out.offset_m = pw.z() - out.position.z();
    return out;
  }
};

/// Offset along the normal n and squared distance from the normal axis of q, a point relative to an elevated
/// surfel centre.
inline void axial(const Eigen::Vector3f& q, const Eigen::Vector3f& n, float& h, float& rho2) {
  h = q.dot(n);
  rho2 = std::max(0.f, q.squaredNorm() - h * h);
}

/// occupant's choice: among the records whose occupancy volume (|h| <= half along the normal, within r_s of
/// its axis) holds p, the nearest axis (the lower index on a tie).
struct NearestAxis {
  Eigen::Vector3f p;
  float r2, half;
  std::uint64_t best_rank = kNoRank;  // rank(rho2, surfel) of the best so far
  const Record* best = nullptr;
  /// Without branches on the data: ranks and conditional moves.
  void consider(const Record& rec) {
    float hr, rr;
    axial(p - rec.centre, rec.normal, hr, rr);
    const std::uint64_t r = rank(rr, rec.id, !((rr > r2) | (std::abs(hr) > half)));
    const bool better = r < best_rank;
    best_rank = better ? r : best_rank;
    best = better ? &rec : best;
  }
  SurfacePoint result(const detail::MapImpl& m, const Eigen::Vector3d& pw) const {
    SurfacePoint out;
    if (!best) return out;
    float h, rho2;
    axial(p - best->centre, best->normal, h, rho2);  // what consider() computed for it
    out.surfel = best->id;
    out.position =
        m.toWorld(Eigen::Vector3f(p.x(), p.y(), detail::MapImpl::layerZ(best->centre, best->normal, p.x(), p.y())));
    out.position.head<2>() = pw.head<2>();
    out.lateral_m = std::sqrt(rho2);
    out.offset_m = h;
    return out;
  }
};

}  // namespace

SurfacePoint SurfelMap::surfaceNear(const Eigen::Vector3d& pw, double max_vertical_m) const {
  const Impl& m = *impl_;
  if (m.surfels.empty() || !pw.allFinite() || !(max_vertical_m >= 0.0)) return {};
  const Eigen::Vector3f p = m.toLocal(pw);
  const float mv = static_cast<float>(max_vertical_m), win = mv + slopeMargin(m.reach), r2 = m.reach * m.reach;
  // Pass 1: the layer whose plane passes nearest to p vertically. The candidates (within r_s horizontally) are
  // kept for pass 2, so that the grid is walked once (again only when there are more than kCandidates).
  constexpr std::size_t kCandidates = 64;
  LayerCandidate cand[kCandidates];
  std::size_t count = 0;
  float best_dz = std::numeric_limits<float>::infinity();
  m.forEachSurfelNear(p.x(), p.y(), m.reach, p.z() - win, p.z() + win, [&](const Record& rec) {
    const float lat2 = lateral2(rec, p);
    if (lat2 > r2) return;
    const LayerCandidate c(rec, p, lat2);
    best_dz = std::min(best_dz, c.dz);
    if (count < kCandidates) cand[count] = c;
    ++count;
  });
  if (!std::isfinite(best_dz) || !(best_dz <= mv)) return {};  // nothing under p, or too far
  // Pass 2: within that layer, the horizontally nearest surfel gives the plane.
  NearestInLayer layer{best_dz, m.layer_gap};
  if (count <= kCandidates) {
    for (std::size_t k = 0; k < count; ++k) layer.consider(cand[k]);
  } else {
    m.forEachSurfelNear(p.x(), p.y(), m.reach, p.z() - win, p.z() + win, [&](const Record& rec) {
      const float lat2 = lateral2(rec, p);
      if (lat2 <= r2) layer.consider(LayerCandidate(rec, p, lat2));
    });
  }
  return layer.result(m, pw, p);
}

SurfacePoint SurfelMap::occupantOnSurface(const Eigen::Vector3d& line, Eigen::Vector3d& on) const {
  const Impl& m = *impl_;
  on = line;
  if (m.surfels.empty() || !line.allFinite()) return {};
  SurfacePoint occupant;
  if (detail::occupantOnSurfaceLanes(m, line, on, occupant)) return occupant;
  return detail::occupantOnSurfacePortable(*this, line, on);
}

namespace detail {
SurfacePoint occupantOnSurfacePortable(const SurfelMap& map, const Eigen::Vector3d& line, Eigen::Vector3d& on) {
  const MapImpl& m = MapAccess::data(map);
  on = line;
  if (m.surfels.empty() || !line.allFinite()) return {};
  const Eigen::Vector3f p = m.toLocal(line);
  const float r2 = m.reach * m.reach;
  // One walk over every record of the columns the r_s disc touches (surfaceNear's window is unbounded): both
  // queries read the same columns, and occupant's z-window only drops records its exact test rejects. That
  // test holds only within sqrt(r_s^2 + half^2) of the centre (|q|^2 = h^2 + rho^2), so records horizontally
  // farther (1 % margin for rounding) are not kept for it.
  const float held_lat2 = 1.01f * (r2 + m.half_thickness * m.half_thickness);
  constexpr std::size_t kCandidates = 64;
  const Record* held[kCandidates + 1];  // for occupant (the last entry: where the ones beyond are written)
  float held_lat[kCandidates + 1];
  LayerCandidate cand[kCandidates];  // for surfaceNear, within r_s: a subset of `held`
  std::size_t nheld = 0, count = 0;
  float best_dz = std::numeric_limits<float>::infinity();
  // The columns as runs of one row (ColumnGrid::forEachColumnRun, the records of a run contiguous): with no
  // z-window, no tile or tall column is skipped or cut, and a motion's next state reads what its last one did.
  // Without branches on the data: each record is written, and counted if held.
  m.surfel_grid.forEachColumnRun(p.x(), p.y(), m.reach, [&](const std::uint32_t* starts, int columns) {
    const Record* const e = m.slots.data() + starts[columns];
    for (const Record* rec = m.slots.data() + starts[0]; rec != e; ++rec) {
      const float lat2 = lateral2(*rec, p);
      const std::size_t at = std::min(nheld, kCandidates);
      held[at] = rec;
      held_lat[at] = lat2;
      nheld += !(lat2 > held_lat2);
    }
  });
  if (nheld > kCandidates) {  // a tall stack of layers: the two queries
    const SurfacePoint s = map.surfaceNear(line, std::numeric_limits<double>::infinity());
    if (s) on.z() = s.position.z();
    return map.occupant(on);
  }
  for (std::size_t k = 0; k < nheld; ++k) {  // surfaceNear's candidates: within r_s
    const bool within = !(held_lat[k] > r2);
    cand[count] = LayerCandidate(*held[k], p, held_lat[k]);
    best_dz = std::min(best_dz, pick(within, cand[count].dz, std::numeric_limits<float>::infinity()));
    count += within;
  }
  if (std::isfinite(best_dz)) {
    NearestInLayer layer{best_dz, m.layer_gap};
    for (std::size_t k = 0; k < count; ++k) layer.consider(cand[k]);
    on.z() = m.toWorld(Eigen::Vector3f(p.x(), p.y(), layer.z(p))).z();  // layer.result()'s z
  }
  NearestAxis axis{m.toLocal(on), r2, m.half_thickness};
  for (std::size_t k = 0; k < nheld; ++k) axis.consider(*held[k]);
  return axis.result(m, on);
}
}  // namespace detail

std::vector<SurfacePoint> SurfelMap::layersAt(double x, double y) const {
  std::vector<SurfacePoint> layers;
  layersAt(x, y, layers);
  return layers;
}

void SurfelMap::layersAt(double x, double y, std::vector<SurfacePoint>& layers) const {
  const Impl& m = *impl_;
  layers.clear();
  if (m.surfels.empty() || !std::isfinite(x) || !std::isfinite(y)) return;
  const Eigen::Vector3f p = m.toLocal(Eigen::Vector3d(x, y, m.origin.z()));
  struct Cand {
    std::uint64_t key;  // (z, i) as one integer: z's bits made to order as its values, then the surfel index
    float z, lat2;
    std::uint32_t i() const { return static_cast<std::uint32_t>(key); }
  };
  // On the stack up to kOnStack candidates (no allocation per query), on the heap beyond. Without branches on
  // the data: each record is written (the last entry takes the ones beyond), and counted if within r_s.
  constexpr std::size_t kOnStack = 64;
  Cand stack[kOnStack + 1];
  std::vector<Cand> heap;
  std::size_t count = 0;
  const float r2 = m.reach * m.reach, inf = std::numeric_limits<float>::infinity();
  const auto candidate = [&](const Record& rec, float lat2) {
    const float z = detail::MapImpl::layerZ(rec.centre, rec.normal, p.x(), p.y()) + 0.f;  // + 0: no -0
    std::uint32_t bits;
    std::memcpy(&bits, &z, sizeof bits);
    bits ^= (bits >> 31) ? 0xffffffffu : 0x80000000u;  // negative: all bits flipped; else the sign bit
    return Cand{(static_cast<std::uint64_t>(bits) << 32) | rec.id, z, lat2};
  };
  m.forEachRecordRun(p.x(), p.y(), m.reach, -inf, inf, [&](const Record* b, const Record* e) {
    for (const Record* rec = b; rec != e; ++rec) {
      const float lat2 = lateral2(*rec, p);
      stack[std::min(count, kOnStack)] = candidate(*rec, lat2);
      count += !(lat2 > r2);
    }
  });
  if (count > kOnStack) {  // a tall stack of layers: the candidates again, onto the heap
    heap.reserve(count);
    m.forEachSurfelNear(p.x(), p.y(), m.reach, -inf, inf, [&](const Record& rec) {
      const float lat2 = lateral2(rec, p);
      if (!(lat2 > r2)) heap.push_back(candidate(rec, lat2));
    });
  }
  Cand* const c = count <= kOnStack ? stack : heap.data();
  std::sort(c, c + count, [](const Cand& a, const Cand& b) { return a.key < b.key; });  // by z, then index
  for (std::size_t k = 0; k < count;) {
    std::size_t best = k, j = k + 1;
    while (j < count && c[j].z - c[j - 1].z <= m.layer_gap) {
      if (c[j].lat2 < c[best].lat2) best = j;
      ++j;
    }
    SurfacePoint sp;
    sp.surfel = c[best].i();
    sp.position = Eigen::Vector3d(x, y, m.toWorld(Eigen::Vector3f(p.x(), p.y(), c[best].z)).z());
    sp.lateral_m = std::sqrt(c[best].lat2);
    sp.offset_m = 0.0;
    layers.push_back(sp);
    k = j;
  }
}

SurfacePoint SurfelMap::snap(const Eigen::Vector3d& pw, double tolerance_m,
                             const std::function<bool(std::uint32_t)>& accept) const {
  const Impl& m = *impl_;
  SurfacePoint out;
  if (m.surfels.empty() || !pw.allFinite() || !(tolerance_m >= 0.0)) return out;
  const Eigen::Vector3f p = m.toLocal(pw);
  const float tol = static_cast<float>(tolerance_m), r = tol + m.reach, r2 = m.reach * m.reach;
  float best = std::numeric_limits<float>::infinity();
  Eigen::Vector3f best_q = Eigen::Vector3f::Zero();
  float best_lat2 = 0.f;
  m.forEachSurfelNear(
      p.x(), p.y(), r, p.z() - r - slopeMargin(m.reach), p.z() + r + slopeMargin(m.reach),
      [&](const detail::MapImpl::SlotSurfel& rec) {
        const std::uint32_t i = rec.id;
        if (accept && !accept(i)) return;
        const Eigen::Vector3f e = rec.centre;
        const float lat2 = (e.head<2>() - p.head<2>()).squaredNorm();
        const Eigen::Vector3f q =
            lat2 <= r2 ? Eigen::Vector3f(p.x(), p.y(), detail::MapImpl::layerZ(e, rec.normal, p.x(), p.y())) : e;
        const float d = (q - p).norm();
        if (d < best || (d == best && i < out.surfel)) {
          best = d;
          best_q = q;
          best_lat2 = lat2;
          out.surfel = i;
        }
      });
  if (!(best <= tol)) return SurfacePoint{};
  out.position = m.toWorld(best_q);
  if (best_lat2 <= r2) out.position.head<2>() = pw.head<2>();
  out.lateral_m = std::sqrt(best_lat2);
  out.offset_m = pw.z() - out.position.z();
  return out;
}

std::vector<std::uint32_t> SurfelMap::nearestSurfels(const Eigen::Vector3d& pw, std::size_t k,
                                                     double max_radius_m) const {
  const Impl& m = *impl_;
  std::vector<std::pair<float, std::uint32_t>> c;
  if (m.surfels.empty() || k == 0 || !pw.allFinite() || !(max_radius_m >= 0.0)) return {};
  const Eigen::Vector3f p = m.toLocal(pw);
  const float r = static_cast<float>(max_radius_m), r2 = r * r;
  m.forEachSurfelNear(p.x(), p.y(), r, p.z() - r, p.z() + r, [&](const detail::MapImpl::SlotSurfel& rec) {
    const float d2 = (rec.centre - p).squaredNorm();
    if (d2 <= r2) c.emplace_back(d2, rec.id);
  });
  const std::size_t kk = std::min(k, c.size());
  std::partial_sort(c.begin(), c.begin() + kk, c.end());
  std::vector<std::uint32_t> out(kk);
  for (std::size_t j = 0; j < kk; ++j) out[j] = c[j].second;
  return out;
}

namespace {

/// axial() for p and elevated surfel i.
inline void axial(const detail::MapImpl& m, std::uint32_t i, const Eigen::Vector3f& p, float& h, float& rho2) {
  const detail::MapImpl::SlotSurfel& r = m.slots[m.slot_of[i]];
  axial(p - r.centre, r.normal, h, rho2);
}

}  // namespace

bool SurfelMap::inCylinder(std::size_t i, const Eigen::Vector3d& pw) const {
  const Impl& m = *impl_;
  float h, rho2;
  axial(m, static_cast<std::uint32_t>(i), m.toLocal(pw), h, rho2);
  return rho2 <= m.reach * m.reach && std::abs(h) <= m.half_thickness;
}

bool SurfelMap::inWaffle(std::size_t i, const Eigen::Vector3d& pw) const {
  const Impl& m = *impl_;
  float h, rho2;
  axial(m, static_cast<std::uint32_t>(i), m.toLocal(pw), h, rho2);
  // Stacked discs at offsets k * s_size, |k| <= floor(t / 2s), each standing for a slab s_size thick.
  return rho2 <= m.reach * m.reach && std::abs(h) <= m.waffle_half;
}

SurfacePoint SurfelMap::occupant(const Eigen::Vector3d& pw, VolumeModel model) const {
  const Impl& m = *impl_;
  if (m.surfels.empty() || !pw.allFinite()) return {};
  SurfacePoint occupant;
  const float half = model == VolumeModel::Cylinder ? m.half_thickness : m.waffle_half;
  if (detail::occupantLanes(m, pw, half, half + slopeMargin(m.reach), occupant)) return occupant;
  return detail::occupantPortable(*this, pw, model);
}

SurfacePoint detail::occupantPortable(const SurfelMap& map, const Eigen::Vector3d& pw, VolumeModel model) {
  const MapImpl& m = MapAccess::data(map);
  if (m.surfels.empty() || !pw.allFinite()) return {};
  const float half = model == VolumeModel::Cylinder ? m.half_thickness : m.waffle_half;
  NearestAxis axis{m.toLocal(pw), m.reach * m.reach, half};
  const float win = half + slopeMargin(m.reach);
  const Eigen::Vector3f& p = axis.p;
  // forEachSurfelNear's records, without its z test: a record that fails it fails consider()'s, which holds
  // only within sqrt(r_s^2 + half^2) < win of the centre.
  m.forEachRecordRun(p.x(), p.y(), m.reach, p.z() - win, p.z() + win, [&](const Record* b, const Record* e) {
    for (const Record* rec = b; rec != e; ++rec) axis.consider(*rec);
  });
  return axis.result(m, pw);
}

bool SurfelMap::anyPointInBox(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) const {
  const Impl& m = *impl_;
  if (m.points.size() == 0) return false;
  const Eigen::Vector3f c = m.toLocal(pose.translation());
  const Eigen::Matrix3f rot = pose.linear().cast<float>(), rt = rot.transpose();
  const Eigen::Vector3f hf = half.cast<float>();
  // Candidates: the points within the box's reach horizontally (its farthest corner) and within its extent
  // in z (|R_z| . half), both no more than the bounding sphere's radius |half|; the exact test is in the box
  // frame. A body box over the ground starts a clearance above it, so on open ground the window holds few or
  // no points, where the sphere took in every ground point under the footprint. The margin (0.1 mm) keeps
  // every point the float test can accept: its rounding is ~1e-7 m.
  constexpr float kMargin = 1e-4f;
  const float r = hf.norm();
  float reach2 = 0.f;
  for (int k = 0; k < 4; ++k) {  // the corners (+-hx, +-hy, +-hz) pair up: (x, y) and (-x, -y) are as far
    const Eigen::Vector3f corner(hf.x(), k & 1 ? hf.y() : -hf.y(), k & 2 ? hf.z() : -hf.z());
    reach2 = std::max(reach2, (rot * corner).head<2>().squaredNorm());
  }
  const float reach = std::min(r, std::sqrt(reach2) + kMargin);
  const float extent_z = std::min(r, rot.row(2).cwiseAbs().dot(hf) + kMargin);
  bool hit = false;
  m.points.forEachNear(c.x(), c.y(), reach, c.z() - extent_z, c.z() + extent_z, [&](std::uint32_t slot) {
    if (hit) return;
    const Eigen::Vector3f q = rt * (m.points.point(slot) - c);
    hit = std::abs(q.x()) <= hf.x() && std::abs(q.y()) <= hf.y() && std::abs(q.z()) <= hf.z();
  });
  return hit;
}

}  // namespace surfel_nav
