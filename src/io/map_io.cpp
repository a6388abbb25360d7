// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Saved-map format (little endian): "SNAVMAP1", u32 version, params, origin, stats, surfels, points, and a
// checksum of everything before it, so that truncated or corrupted files are refused: XXH64 since version 3,
// FNV-1a 64 in version 2 (still read; the two versions differ in nothing else).
#include "surfel_nav/io/map_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>
#include <sys/stat.h>
#include <unistd.h>

#include "io/checksum.hpp"
#include "io/path_util.hpp"
#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/io/atomic_file.hpp"
#include "surfel_nav/io/cloud_io.hpp"

namespace surfel_nav {

namespace {

constexpr char kMagic[8] = {'S', 'N', 'A', 'V', 'M', 'A', 'P', '1'};
constexpr std::uint32_t kVersion = 3;  // 2: layer gap, headroom, height-difference mode, z quantum; 3: XXH64
constexpr std::uint32_t kOldestVersion = 2;

/// Appends raw little-endian values to a fixed buffer (a copy per value, no per-value string operation) and
/// passes each full buffer to the stream, so that a file of any size costs one buffer's memory: a buffer the
/// size of a big map (22 MB for the bridge demo's) would be fresh memory, dearer to touch than writing it.
/// Keeps the checksum (XXH64) of what it has written.
class Writer {
public:
  explicit Writer(std::ostream& out) : out_(out), buf_(kBytes) {}
  void append(const void* p, std::size_t k) {
    const char* c = static_cast<const char*>(p);
    while (k > kBytes - n_) {  // fill the buffer, pass it on
      const std::size_t part = kBytes - n_;
      std::memcpy(buf_.data() + n_, c, part);
      n_ = kBytes;
      flush();
      c += part;
      k -= part;
    }
    std::memcpy(buf_.data() + n_, c, k);
    n_ += k;
  }
  template <class T>
  void put(const T& v) {
    append(&v, sizeof(T));
  }
  /// The checksum of every byte appended so far.
  std::uint64_t checksum() const {
    detail::Xxh64 h = sum_;
    h.update(buf_.data(), n_);
    return h.digest();
  }
  /// Writes what the buffer holds.
  void flush() {
    sum_.update(buf_.data(), n_);
    out_.write(buf_.data(), static_cast<std::streamsize>(n_));
    n_ = 0;
  }

private:
  static constexpr std::size_t kBytes = std::size_t{1} << 18;  // 256 KiB: in L2, a few page faults
  std::ostream& out_;
  std::vector<char> buf_;
  std::size_t n_ = 0;
  detail::Xxh64 sum_;  // of the bytes flushed
};

class Reader {
public:
  Reader(const std::string& b, const std::string& path) : buf_(b), path_(path), end_(b.size()) {}
  template <class T>
  T get() {
    if (pos_ + sizeof(T) > end_) fail("truncated");
    T v;
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void setEnd(std::size_t e) { end_ = e; }
  std::size_t remaining() const { return end_ - pos_; }
  [[noreturn]] void fail(const std::string& why) const { throw IoError("cannot load map '" + path_ + "': " + why); }

private:
  const std::string& buf_;
  std::string path_;
  std::size_t pos_ = 0, end_;
};

void putRange(Writer& w, const CriticRange& r) {
  w.put(r.min);
  w.put(r.max);
}
CriticRange getRange(Reader& r) {
  CriticRange c;
  c.min = r.get<double>();
  c.max = r.get<double>();
  return c;
}

void putParams(Writer& w, const SurfelMapParams& p) {
  w.put(p.preprocess.voxel_leaf_m);
  w.put(static_cast<std::int32_t>(p.preprocess.sor_k));
  w.put(p.preprocess.sor_stddev);
  w.put(p.sampling_voxel_m);
  w.put(p.neighbor_radius_m);
  w.put(p.disc_radius_m);
  w.put(static_cast<std::int32_t>(p.min_neighbors));
  w.put(static_cast<std::uint8_t>(p.plane_fit));
  w.put(p.ransac_threshold_m);
  w.put(static_cast<std::int32_t>(p.ransac_max_iterations));
  w.put(p.ransac_confidence);
  putRange(w, p.critics.tilt_deg);
  putRange(w, p.critics.roughness_m);
  putRange(w, p.critics.height_diff_m);
  putRange(w, p.critics.clearance_m);
  w.put(p.critics.w_tilt);
  w.put(p.critics.w_roughness);
  w.put(p.critics.w_height_diff);
  w.put(p.critics.w_clearance);
  w.put(p.critics.max_cost);
  w.put(p.elevation_m);
  w.put(p.waffle_step_m);
  w.put(p.volume_thickness_m);
  w.put(p.surface_reach_m);
  w.put(static_cast<std::uint8_t>(p.height_diff));
  w.put(p.layer_gap_m);
  w.put(p.min_headroom_m);
}

SurfelMapParams getParams(Reader& r) {
  SurfelMapParams p;
  p.preprocess.voxel_leaf_m = r.get<double>();
  p.preprocess.sor_k = r.get<std::int32_t>();
  p.preprocess.sor_stddev = r.get<double>();
  p.sampling_voxel_m = r.get<double>();
  p.neighbor_radius_m = r.get<double>();
  p.disc_radius_m = r.get<double>();
  p.min_neighbors = r.get<std::int32_t>();
  const auto fit = r.get<std::uint8_t>();
  if (fit > 1) r.fail("unknown plane fit method " + std::to_string(fit));
  p.plane_fit = static_cast<PlaneFit>(fit);
  p.ransac_threshold_m = r.get<double>();
  p.ransac_max_iterations = r.get<std::int32_t>();
  p.ransac_confidence = r.get<double>();
  p.critics.tilt_deg = getRange(r);
  p.critics.roughness_m = getRange(r);
  p.critics.height_diff_m = getRange(r);
  p.critics.clearance_m = getRange(r);
  p.critics.w_tilt = r.get<double>();
  p.critics.w_roughness = r.get<double>();
  p.critics.w_height_diff = r.get<double>();
  p.critics.w_clearance = r.get<double>();
  p.critics.max_cost = r.get<double>();
  p.elevation_m = r.get<double>();
  p.waffle_step_m = r.get<double>();
  p.volume_thickness_m = r.get<double>();
  p.surface_reach_m = r.get<double>();
  const auto hd = r.get<std::uint8_t>();
  if (hd > static_cast<std::uint8_t>(HeightDiff::ZRange))
    r.fail("unknown height-difference mode " + std::to_string(hd));
  p.height_diff = static_cast<HeightDiff>(hd);
  p.layer_gap_m = r.get<double>();
  p.min_headroom_m = r.get<double>();
  return p;
}

}  // namespace

SurfelMap buildMapFromFile(const std::string& cloud_path, const SurfelMapParams& params) {
  params.validate();  // report bad parameters before reading a large file
  return SurfelMap::build(loadCloud(cloud_path), params);
}

void saveMap(const SurfelMap& map, const std::string& path) {
  const detail::MapImpl& m = detail::MapAccess::data(map);
  writeFileAtomically(path, [&](std::ostream& out) {
    Writer w(out);
    w.append(kMagic, sizeof(kMagic));
    w.put(kVersion);
    putParams(w, m.params);
    for (int k = 0; k < 3; ++k) w.put(m.origin[k]);
    w.put(static_cast<std::uint64_t>(m.stats.points_in));
    w.put(static_cast<std::uint64_t>(m.stats.points_used));
    w.put(0.0);  // build_seconds is a property of a build, not of the map: identical maps give identical files
    w.put(m.stats.z_quantum_m);
    w.put(static_cast<std::uint64_t>(m.surfels.size()));
    for (const Surfel& s : m.surfels) {
      for (int k = 0; k < 3; ++k) w.put(s.center[k]);
      for (int k = 0; k < 3; ++k) w.put(s.normal[k]);
      w.put(s.tilt_deg);
      w.put(s.roughness_m);
      w.put(s.height_diff_m);
      w.put(s.clearance_m);
      w.put(s.cost);
      w.put(s.num_neighbors);
      w.put(s.failed);
      w.put(s.headroom_m);
    }
    w.put(static_cast<std::uint64_t>(m.points.size()));
    for (std::uint32_t s = 0; s < m.points.size(); ++s)
      for (int k = 0; k < 3; ++k) w.put(m.points.point(s)[k]);
    w.put(w.checksum());
    w.flush();
  });
}

SurfelMap loadMap(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw IoError("cannot load map '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IoError("cannot load map '" + path + "': it is a directory");
  std::string buf;
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError("cannot load map '" + path + "': " + std::strerror(errno));
    // One read of the size stat() gave, then whatever follows (a file that grew meanwhile): no byte-wise copy.
    buf.resize(static_cast<std::size_t>(st.st_size));
    in.read(&buf[0], static_cast<std::streamsize>(buf.size()));
    buf.resize(static_cast<std::size_t>(in.gcount()));
    if (!in.eof()) buf.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw IoError("cannot load map '" + path + "': read error");
  } catch (const std::ios_base::failure& e) {
    throw IoError("cannot load map '" + path + "': " + e.what());
  }
  Reader r(buf, path);
  if (buf.size() < sizeof(kMagic) + 12 || std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0)
    r.fail("not a surfel_nav map file (bad magic)");
  for (std::size_t k = 0; k < sizeof(kMagic); ++k) r.get<char>();
  const auto version = r.get<std::uint32_t>();
  if (version < kOldestVersion || version > kVersion) r.fail("unsupported format version " + std::to_string(version));
  std::uint64_t stored;
  std::memcpy(&stored, buf.data() + buf.size() - 8, 8);
  const std::size_t summed = buf.size() - 8;
  if (stored != detail::mapFileChecksum(version, buf.data(), summed))
    r.fail("checksum mismatch (truncated or corrupted file)");
  r.setEnd(summed);
  auto impl = std::make_shared<detail::MapImpl>();
  impl->params = getParams(r);
  try {
    impl->params.validate();
  } catch (const ParameterError& e) {
    r.fail(std::string("invalid parameters: ") + e.what());
  }
  for (int k = 0; k < 3; ++k) impl->origin[k] = r.get<double>();
  if (!impl->origin.allFinite()) r.fail("non-finite origin");
  impl->stats.points_in = r.get<std::uint64_t>();
  impl->stats.points_used = r.get<std::uint64_t>();
  impl->stats.build_seconds = r.get<double>();
  impl->stats.z_quantum_m = r.get<double>();
  if (!(impl->stats.z_quantum_m >= 0.0 && impl->stats.z_quantum_m <= detail::kMaxLocalExtent))
    r.fail("invalid z quantum");
  const auto ns = r.get<std::uint64_t>();
  constexpr std::size_t kSurfelBytes = 3 * 8 + 3 * 4 + 5 * 4 + 4 + 1 + 4;
  if (ns > r.remaining() / kSurfelBytes) r.fail("surfel count exceeds the file size");
  detail::reserveLarge(impl->surfels, ns);
  impl->surfels.resize(ns);
  for (Surfel& s : impl->surfels) {
    for (int k = 0; k < 3; ++k) s.center[k] = r.get<double>();
    for (int k = 0; k < 3; ++k) s.normal[k] = r.get<float>();
    s.tilt_deg = r.get<float>();
    s.roughness_m = r.get<float>();
    s.height_diff_m = r.get<float>();
    s.clearance_m = r.get<float>();
    s.cost = r.get<float>();
    s.num_neighbors = r.get<std::uint32_t>();
    s.failed = r.get<std::uint8_t>();
    s.headroom_m = r.get<float>();
    if (!s.center.allFinite() || !s.normal.allFinite() || !std::isfinite(s.cost)) r.fail("non-finite surfel");
    // What the builder guarantees, so that a loaded map is as good as a built one: a unit normal pointing up
    // (n_z >= 0), finite non-negative critics, a cost in [0, M], a centre inside the local frame.
    if (std::abs(s.normal.norm() - 1.0f) > 1e-3f || s.normal.z() < 0.0f)
      r.fail("surfel normal is not a unit up vector");
    if (!(s.tilt_deg >= 0.0f && s.roughness_m >= 0.0f && s.height_diff_m >= 0.0f && s.clearance_m >= 0.0f) ||
        !std::isfinite(s.tilt_deg + s.roughness_m + s.height_diff_m + s.clearance_m))
      r.fail("surfel critic values are not finite and non-negative");
    if (!(s.cost >= 0.0f && s.cost <= impl->params.critics.max_cost)) r.fail("surfel cost outside [0, max_cost]");
    if (!(s.headroom_m >= 0.0f && s.headroom_m <= impl->params.headroomSearch() * (1 + 1e-6)))
      r.fail("surfel headroom outside [0, the map's headroom search height]");
    if (s.failed >= 2 * kNoHeadroom) r.fail("unknown surfel critic flags " + std::to_string(s.failed));
    if (!((s.center - impl->origin).cwiseAbs().maxCoeff() <= detail::kMaxLocalExtent))
      r.fail("surfel centre outside the map's local frame");
  }
  const auto np = r.get<std::uint64_t>();
  if (np > r.remaining() / 12) r.fail("point count exceeds the file size");
  std::vector<Eigen::Vector3f> pts(np);
  for (auto& p : pts) {
    for (int k = 0; k < 3; ++k) p[k] = r.get<float>();
    if (!p.allFinite()) r.fail("non-finite point");
  }
  if (r.remaining() != 0) r.fail("trailing bytes after the points");
  try {
    impl->points.build(pts, detail::pointColumnSize(impl->params), detail::maxColumns(pts.size()), /*keep_ids=*/false);
    detail::finalize(*impl);
  } catch (const CloudError& e) {
    r.fail(e.what());
  }
  return detail::MapAccess::wrap(std::move(impl));
}

Eigen::Matrix<std::uint8_t, 3, 1> costColor(const Surfel& s, double max_cost) {
  if (!s.traversable()) return {255, 0, 0};
  // Traversable: green (cost 0) -> yellow (M/2) -> orange (M); red is reserved for non-traversable.
  const double u = std::clamp(static_cast<double>(s.cost) / max_cost, 0.0, 1.0);
  const double r = u < 0.5 ? 510.0 * u : 255.0;
  const double g = u < 0.5 ? 200.0 + 110.0 * u : 255.0 - 230.0 * (u - 0.5);
  return {static_cast<std::uint8_t>(std::lround(r)), static_cast<std::uint8_t>(std::lround(g)), 0};
}

void exportCostCloud(const SurfelMap& map, const std::string& path) {
  const std::string ext = detail::extensionOf(path);
  const double max_cost = map.params().critics.max_cost;
  const std::vector<Surfel>& surfels = map.surfels();
  if (ext == "pcd") {
    // PCD v0.7 as PCL writes it; rgb is the packed 0x00RRGGBB word PCL's PointXYZRGB uses. float precision.
    writeFileAtomically(path, [&](std::ostream& out) {
      out << "# .PCD v0.7 - surfel_nav cost-coloured surfels\nVERSION 0.7\n"
          << "FIELDS x y z rgb normal_x normal_y normal_z cost\nSIZE 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F\n"
          << "COUNT 1 1 1 1 1 1 1 1\nWIDTH " << surfels.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
          << surfels.size() << "\nDATA binary\n";
      Writer w(out);
      for (const Surfel& s : surfels) {
        for (int k = 0; k < 3; ++k) w.put(static_cast<float>(s.center[k]));
        const auto c = costColor(s, max_cost);
        w.put(static_cast<std::uint32_t>((c[0] << 16) | (c[1] << 8) | c[2]));
        for (int k = 0; k < 3; ++k) w.put(s.normal[k]);
        w.put(s.cost);
      }
      w.flush();
    });
    return;
  }
  if (ext != "ply") throw IoError("cannot export '" + path + "': the extension must be .pcd or .ply");
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\n"
        << "comment surfel_nav cost-coloured surfels; cost in [0, " << max_cost
        << "], traversable 0/1; failed: CriticFlag bits (1 tilt, 2 roughness, 4 height difference, 8 ground "
           "clearance, 16 too few points, 32 no headroom)\n"
        << "element vertex " << surfels.size() << "\n"
        << "property double x\nproperty double y\nproperty double z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        << "property float nx\nproperty float ny\nproperty float nz\n"
        << "property float cost\nproperty float tilt_deg\nproperty float roughness_m\n"
        << "property float height_diff_m\nproperty float clearance_m\nproperty uchar traversable\n"
        << "property float headroom_m\nproperty uchar failed\n"
        << "end_header\n";
    Writer w(out);
    for (const Surfel& s : surfels) {
      for (int k = 0; k < 3; ++k) w.put(s.center[k]);
      const auto rgb = costColor(s, max_cost);
      for (int k = 0; k < 3; ++k) w.put(rgb[k]);
      for (int k = 0; k < 3; ++k) w.put(s.normal[k]);
      w.put(s.cost);
      w.put(s.tilt_deg);
      w.put(s.roughness_m);
      w.put(s.height_diff_m);
      w.put(s.clearance_m);
      w.put(static_cast<std::uint8_t>(s.traversable()));
      w.put(s.headroom_m);
      w.put(s.failed);
    }
    w.flush();
  });
}

}  // namespace surfel_nav
