// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/map/traversability.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <queue>
#include <system_error>
#include <thread>

#include "map/build_stages.hpp"
#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"

namespace surfel_nav {
std::string Validity::describe() const {
  switch (reason) {
    case InvalidReason::None: return "valid";
    case InvalidReason::OutOfBounds: return "outside the map bounds";
    case InvalidReason::OffSurface: return "off the surface (not inside any surfel's occupancy volume)";
    case InvalidReason::NonTraversable: return "non-traversable surfel (" + CostCritics::describe(failed_critics) + ")";
    case InvalidReason::BodyCollision: return "the robot body collides with the cloud (low ceiling or obstacle)";
  }
  return "?";
}

Traversability::Traversability(std::shared_ptr<const SurfelMap> map, const RobotModel& robot)
    : map_(std::move(map)), robot_(robot) {
  if (!map_) throw ParameterError("the map pointer is null");
  robot_.validate();
  if (std::abs(map_->params().elevation_m - robot_.elevation_m) > 1e-9)
    throw ParameterError("the map's elevation d_e (" + std::to_string(map_->params().elevation_m) +
                         " m) differs from the robot's (" + std::to_string(robot_.elevation_m) +
                         " m): build the map with robot.mapParams()");
  if (robot_.height_m > map_->params().headroomSearch() + 1e-9)
    throw ParameterError("the robot (height_m " + std::to_string(robot_.height_m) +
                         " m) is taller than the headroom the map measured (" +
                         std::to_string(map_->params().headroomSearch()) + " m): build the map with robot.mapParams()");
  const CostCritics critics(robot_.critics);
  const std::size_t n = map_->size();
  failed_.resize(n);
  traversable_bits_.assign((n + 63) / 64, 0);
  cost_.resize(n);
  footprint_.resize(n);
  const detail::MapImpl& m = detail::MapAccess::data(*map_);
  for (std::size_t i = 0; i < n; ++i) {
    // The horizontal reach of surfel i's occupancy volume: surfaceReach() plus half its thickness x sin(tilt).
    const float nz = std::min(1.f, std::abs(m.surfels[i].normal.z()));
    footprint_[i] = m.reach + m.half_thickness * std::sqrt(std::max(0.f, 1.f - nz * nz));
    // The same judgement as the build's for its own robot, with this robot's ranges, weights and height.
    const detail::Judgement j = detail::judgeSurfel(map_->surfel(i), critics, robot_.height_m);
    failed_[i] = j.failed;
    cost_[i] = j.cost;
    if (!failed_[i]) {
      traversable_.push_back(static_cast<std::uint32_t>(i));
      traversable_bits_[i >> 6] |= std::uint64_t{1} << (i & 63);
    }
  }
  max_step_between_checks_ =
      robot_.max_step_m + robot_.motion_resolution_m * std::tan(robot_.maxTiltDeg() * M_PI / 180.0);
  // regions()' neighbour search: the largest two footprints and a check apart; within the slope over that and
  // two steps in z.
  float max_radius = 0.f;
  for (std::uint32_t i : traversable_) max_radius = std::max(max_radius, footprint_[i]);
  join_window_ = 2.f * max_radius + static_cast<float>(robot_.motion_resolution_m);
  join_dz_ =
      static_cast<float>(join_window_ * std::tan(robot_.maxTiltDeg() * M_PI / 180.0) + 2.0 * max_step_between_checks_);
}

Validity Traversability::stateValidity(const Eigen::Vector3d& p, double yaw) const {
  if (!p.allFinite() || !std::isfinite(yaw)) return {InvalidReason::OutOfBounds, 0, SurfacePoint::kNone};
  return judge(occupant(p), yaw);
}

Validity Traversability::followedStateValidity(double x, double y, double z_line, double yaw, double& z) const {
  Eigen::Vector3d on;
  const SurfacePoint occ = map_->occupantOnSurface({x, y, z_line}, on);
  z = on.z();
  if (!on.allFinite() || !std::isfinite(yaw)) return {InvalidReason::OutOfBounds, 0, SurfacePoint::kNone};
  return judge(occ, yaw);
}

Validity Traversability::judge(const SurfacePoint& occ, double yaw) const {
  Validity v;
  if (!occ) return {InvalidReason::OffSurface, 0, SurfacePoint::kNone};
  v.surfel = occ.surfel;
  if (!traversable(occ.surfel)) {
    v.reason = InvalidReason::NonTraversable;
    v.failed_critics = failed(occ.surfel);
    return v;
  }
  if (robot_.check_body) {
    // Body box: footprint x [ground clearance, height] above the ground under the state, axes = (heading
    // projected on the surfel plane, normal x heading, normal).
    const Eigen::Vector3d n = map_->surfel(occ.surfel).normal.cast<double>();
    const Eigen::Vector3d ground = occ.position - robot_.elevation_m * n;
    const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
    Eigen::Vector3d ax = h - h.dot(n) * n;
    if (ax.norm() < 1e-9) ax = Eigen::Vector3d::UnitX();
    ax.normalize();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = ax;
    pose.linear().col(1) = n.cross(ax);
    pose.linear().col(2) = n;
    const double clearance = robot_.groundClearance(), body = robot_.height_m - clearance;
    pose.translation() = ground + n * (clearance + 0.5 * body);
    if (map_->anyPointInBox(pose, {0.5 * robot_.length_m, 0.5 * robot_.width_m, 0.5 * body}))
      v.reason = InvalidReason::BodyCollision;
  }
  return v;
}

double Traversability::followSurface(double x, double y, double z_line) const {
  const SurfacePoint sp = map_->surfaceNear({x, y, z_line}, std::numeric_limits<double>::infinity());
  return sp ? sp.position.z() : z_line;
}

unsigned int Traversability::motionSteps(double planar_m, double dz_m) const {
  const double len = std::max(planar_m, std::abs(dz_m));
  return std::max(1u, static_cast<unsigned int>(std::ceil(len / robot_.motion_resolution_m)));
}

double Traversability::costAt(const Eigen::Vector3d& p) const {
  const SurfacePoint s = occupant(p);
  return s ? cost_[s.surfel] : robot_.critics.max_cost;
}

bool Traversability::traversableAt(const Eigen::Vector3d& p) const {
  const SurfacePoint s = occupant(p);
  return s && traversable(s.surfel);
}

bool Traversability::transitionAllowed(std::uint32_t i, std::uint32_t j, const Eigen::Vector3f& at) const {
  // A motion's consecutive checked states on surfel i's and surfel j's layers, both near `at`: within one
  // step of each other in z (the states' z is their layer's, ElevationStateSpace::interpolate).
  const detail::MapImpl& m = detail::MapAccess::data(*map_);
  return std::abs(m.layerZ(i, at.x(), at.y()) - m.layerZ(j, at.x(), at.y())) <=
         static_cast<float>(max_step_between_checks_);
}

namespace {
/// route() goes up to this much further [m] to avoid a join that leaves a seam between the layers (one the
/// motions may not cross: between the rings of a lidar scan, say), and takes it where no way round is shorter.
constexpr float kSeamDetour_m = 20.f;
}  // namespace

bool Traversability::surelyJoined(std::uint32_t i, std::uint32_t j) const {
  // On its own plane a surfel's occupancy volume reaches at least reach x |n_z| horizontally; the two meet
  // within half a check, so a motion between the centres crosses no seam wider than SurfelMotionValidator's.
  const detail::MapImpl& m = detail::MapAccess::data(*map_);
  const float on_plane = m.reach * (std::abs(m.surfels[i].normal.z()) + std::abs(m.surfels[j].normal.z())) +
                         0.5f * static_cast<float>(robot_.motion_resolution_m);
  return (m.elevated(j) - m.elevated(i)).head<2>().squaredNorm() <= on_plane * on_plane;
}

template <class Skip, class F>
void Traversability::forEachJoined(std::uint32_t i, Skip&& skip, F&& f) const {
  const detail::MapImpl& m = detail::MapAccess::data(*map_);
  const Eigen::Vector3f e = m.elevated(i);
  const float ri = footprint_[i], res = static_cast<float>(robot_.motion_resolution_m);
  m.forEachSurfelNear(e.x(), e.y(), join_window_, e.z() - join_dz_, e.z() + join_dz_,
                      [&](const detail::MapImpl::SlotSurfel& rec) {
                        const std::uint32_t j = rec.id;
                        if (j == i || failed_[j]) return;
                        const float reach = ri + footprint_[j] + res;
                        if ((rec.centre - e).head<2>().squaredNorm() > reach * reach || skip(j)) return;
                        if (transitionAllowed(i, j, 0.5f * (e + rec.centre))) f(j);
                      });
}

const std::vector<std::int32_t>& Traversability::regions() const {
  std::call_once(regions_once_, [this] {
    const std::size_t n = map_->size();
    // Union-find shared by the threads, lock-free: a root only ever gets a parent of a smaller index (CAS on
    // the root), a path is only ever shortened to an ancestor. The components do not depend on the order of
    // the joins, and the labels are numbered in map order below: the same regions for any thread count.
    std::vector<std::atomic<std::uint32_t>> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i].store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
    const auto find = [&](std::uint32_t a) {
      for (;;) {
        const std::uint32_t p = parent[a].load(std::memory_order_relaxed);
        if (p == a) return a;
        const std::uint32_t g = parent[p].load(std::memory_order_relaxed);
        if (g != p) {  // path halving: a's parent becomes its grandparent
          std::uint32_t expected = p;
          parent[a].compare_exchange_weak(expected, g, std::memory_order_relaxed);
        }
        a = g;
      }
    };
    const auto unite = [&](std::uint32_t a, std::uint32_t b) {
      for (;;) {
        a = find(a);
        b = find(b);
        if (a == b) return;
        if (a < b) std::swap(a, b);  // the smaller index becomes the root
        std::uint32_t expected = a;
        if (parent[a].compare_exchange_strong(expected, b, std::memory_order_relaxed)) return;
      }
    };
    // Surfel i's occupancy volume reaches footprint_[i] horizontally from its centre; a motion passes from
    // i's volume to j's between two checked states (motion_resolution apart) only where the volumes come that
    // close, and only if the layers there are within one step (transitionAllowed). Those pairs are joined.
    // On std::threads, not OpenMP: a query-time call must also work in a fork()ed child of a process that
    // used OpenMP (libgomp's pool does not survive fork; bench_planners runs each planner in such a child).
    constexpr std::size_t kChunk = 1024;
    std::atomic<std::size_t> next_chunk{0};
    const auto work = [&] {
      for (std::size_t b; (b = next_chunk.fetch_add(kChunk, std::memory_order_relaxed)) < traversable_.size();)
        for (std::size_t k = b, e = std::min(traversable_.size(), b + kChunk); k < e; ++k) {
          const std::uint32_t i = traversable_[k];
          forEachJoined(
              i, [&](std::uint32_t j) { return j < i || find(i) == find(j); },  // each pair once; joined already
              [&](std::uint32_t j) { unite(i, j); });
        }
    };
    const std::size_t threads =
        std::min<std::size_t>({std::max(1u, std::thread::hardware_concurrency()), 8, traversable_.size() / kChunk + 1});
    std::vector<std::thread> workers;
    try {
      for (std::size_t t = 1; t < threads; ++t) workers.emplace_back(work);
    } catch (const std::system_error&) {  // no thread to be had: fewer do the work
    }
    work();
    for (std::thread& w : workers) w.join();
    regions_.assign(n, -1);
    std::vector<std::int32_t> label(n, -1);
    std::int32_t next = 0;
    for (std::uint32_t i : traversable_) {
      const std::uint32_t r = find(i);
      if (label[r] < 0) label[r] = next++;
      regions_[i] = label[r];
    }
  });
  return regions_;
}

std::vector<std::int32_t> Traversability::regionsAt(const Eigen::Vector3d& p) const {
  const auto& reg = regions();
  const detail::MapImpl& m = detail::MapAccess::data(*map_);
  std::vector<std::int32_t> out;
  const SurfacePoint occ = occupant(p);
  if (!occ || !traversable(occ.surfel)) return out;
  out.push_back(reg[occ.surfel]);
  // The surfels a motion from p can pass to: their volumes within one check of p, their layer within a step.
  const Eigen::Vector3f q = m.toLocal(p);
  const float res = static_cast<float>(robot_.motion_resolution_m), window = 2.f * m.reach + res + 1.f;
  m.forEachSurfelNear(q.x(), q.y(), window, q.z() - window, q.z() + window,
                      [&](const detail::MapImpl::SlotSurfel& rec) {
                        const std::uint32_t j = rec.id;
                        if (failed_[j] || std::find(out.begin(), out.end(), reg[j]) != out.end()) return;
                        const float reach = footprint_[j] + res;
                        if ((rec.centre - q).head<2>().squaredNorm() > reach * reach) return;
                        if (transitionAllowed(occ.surfel, j, q)) out.push_back(reg[j]);
                      });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint32_t> Traversability::route(std::uint32_t from, std::uint32_t to) const {
  const std::size_t n = map_->size();
  if (from >= n || to >= n || failed_[from] || failed_[to]) return {};
  const auto& reg = regions();
  if (reg[from] != reg[to]) return {};
  const detail::MapImpl& m = detail::MapAccess::data(*map_);
  constexpr std::uint32_t kNone = SurfacePoint::kNone;
  std::vector<float> g(n, std::numeric_limits<float>::infinity());
  std::vector<std::uint32_t> came(n, kNone);
  const Eigen::Vector3f goal = m.elevated(to);
  using Entry = std::pair<float, std::uint32_t>;  // f = g + h, surfel; ties by index: deterministic
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g[from] = 0.f;
  open.emplace((m.elevated(from) - goal).norm(), from);
  while (!open.empty()) {
    const float f = open.top().first;
    const std::uint32_t i = open.top().second;  // not a structured binding: lambdas below capture it (C++17)
    open.pop();
    if (i == to) break;
    if (f > g[i] + (m.elevated(i) - goal).norm() + 1e-4f) continue;  // a stale entry
    forEachJoined(
        i, [](std::uint32_t) { return false; },
        [&](std::uint32_t j) {
          const float gj = g[i] + (m.elevated(j) - m.elevated(i)).norm() + (surelyJoined(i, j) ? 0.f : kSeamDetour_m);
          if (gj < g[j]) {
            g[j] = gj;
            came[j] = i;
            open.emplace(gj + (m.elevated(j) - goal).norm(), j);
          }
        });
  }
  if (from != to && came[to] == kNone) return {};
  std::vector<std::uint32_t> chain{to};
  while (chain.back() != from) chain.push_back(came[chain.back()]);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

std::vector<std::uint32_t> Traversability::corridor(const std::vector<std::uint32_t>& chain, double radius_m) const {
  const std::size_t n = map_->size();
  const detail::MapImpl& m = detail::MapAccess::data(*map_);
  // Dijkstra from every surfel of the chain at once, over the sure joins, no further than radius_m.
  std::vector<float> dist(n, std::numeric_limits<float>::infinity());
  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  for (std::uint32_t i : chain)
    if (i < n && !failed_[i] && dist[i] > 0.f) {
      dist[i] = 0.f;
      open.emplace(0.f, i);
    }
  const float radius = static_cast<float>(radius_m);
  std::vector<std::uint32_t> out;
  while (!open.empty()) {
    const float d = open.top().first;
    const std::uint32_t i = open.top().second;
    open.pop();
    if (d > dist[i]) continue;
    out.push_back(i);
    forEachJoined(
        i, [](std::uint32_t) { return false; },
        [&](std::uint32_t j) {
          const float dj = d + (m.elevated(j) - m.elevated(i)).norm();
          if (dj <= radius && dj < dist[j] && surelyJoined(i, j)) {
            dist[j] = dj;
            open.emplace(dj, j);
          }
        });
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint32_t> Traversability::regionMembers(std::int32_t r) const {
  const auto& reg = regions();
  std::vector<std::uint32_t> out;
  for (std::uint32_t i : traversable_)
    if (reg[i] == r) out.push_back(i);
  return out;
}

}  // namespace surfel_nav
