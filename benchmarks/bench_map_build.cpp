// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers

// bench_map_build: times SurfelMap::build() against a reference pipeline written with plain PCL calls the way
// the paper's published implementation (vox_nav) builds its surfels (paper Sec. III-A), on the same synthetic
// terrain, and compares their peak memory and the accuracy of their normals.
//
// Sizes: 0.1 M, 1 M and 4 M points by default (--sizes adds 10 M, --points picks one); --cloud FILE benchmarks a
// real cloud too (map parameters from its density unless --voxel / --radius, as bench_common's autoParams; normal
// errors are only reported against the synthetic terrain's analytic normals).
//
// Each pipeline runs in its own fork()ed child, so the peak RSS of one does not leak into the other; the
// parent generates the cloud once before forking and reads each child's ru_maxrss with wait4(). Before its
// clock starts each child has read the cloud once (the library's child every page of it, the reference's while
// converting it to a PCL cloud), as a process that loaded the cloud itself has.

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench_common.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/scenes/scenes.hpp"
#include "surfel_nav/version.hpp"
#include "terrain.hpp"

namespace {

using surfel_nav::CriticValues;
using surfel_nav::SurfelMap;
using surfel_nav::SurfelMapParams;
using Clock = std::chrono::steady_clock;

constexpr double kRadToDeg = 57.29577951308232;
constexpr double kKiBPerMiB = 1024.0;

// ----------------------------------------------------------------------------------------------------------
// Parameters and results
// ----------------------------------------------------------------------------------------------------------

/// d_s and r_s of the cloud being benchmarked: 0.2 m and 0.6 m for the synthetic terrain; per cloud otherwise.
double g_voxel_m = 0.2;
double g_radius_m = 0.6;

/// The map parameters both pipelines use: library defaults, d_s = g_voxel_m (0.2 m), r_s = g_radius_m (0.6 m).
SurfelMapParams benchParams(int threads) {
  SurfelMapParams p;
  p.sampling_voxel_m = g_voxel_m;
  p.neighbor_radius_m = g_radius_m;
  p.num_threads = threads;
  return p;
}

/// Whether the cloud is the synthetic terrain (whose analytic normals give the normal error).
bool g_analytic = true;

/// What a child reports back through its pipe (plain data: it is written as raw bytes).
struct PipelineResult {
  bool ok = false;
  double seconds = 0.0;           ///< Wall time of the timed pipeline.
  std::uint64_t surfels = 0;      ///< Surfels produced (the library counts TooFewPoints surfels too).
  std::uint64_t fitted = 0;       ///< Surfels with a fitted plane, over which the normal error is averaged.
  double normal_error_deg = 0.0;  ///< Mean angle between fitted and analytic normals, |dot| (orientation-free).
  char error[256] = {};
};

/// A PipelineResult plus the child's peak resident set size, as the parent measured it.
struct Measured {
  PipelineResult result;
  double peak_rss_mb = 0.0;
};

/// One line of the report.
struct Row {
  std::string source = "synthetic terrain";  ///< "synthetic terrain" or the cloud file
  double voxel_m = 0.2, radius_m = 0.6;
  std::size_t points = 0;
  double baseline_rss_mb = 0.0;  ///< Parent RSS before the cloud was generated (program and shared libraries).
  double cloud_rss_mb = 0.0;     ///< Parent RSS right after the cloud was generated.
  Measured library;              ///< The run with the median build time of the --repeat runs.
  /// One more run that hands the cloud over (SurfelMap::build(std::move(cloud))): released once gridded.
  std::optional<Measured> handed;
  std::vector<double> library_runs_s;  ///< Build time of every library run, in run order.
  std::optional<Measured> reference;   ///< Empty when skipped.
  std::string reference_note;          ///< Why the reference was skipped or failed.
};

/// Angle between a fitted normal and the analytic one, ignoring orientation [deg].
double normalErrorDeg(const Eigen::Vector3d& fitted, const Eigen::Vector3d& center) {
  const Eigen::Vector3d truth = surfel_nav::bench::terrainNormal(center.x(), center.y());
  const double c = std::min(1.0, std::abs(fitted.normalized().dot(truth)));
  return std::acos(c) * kRadToDeg;
}

// ----------------------------------------------------------------------------------------------------------
// (a) The library
// ----------------------------------------------------------------------------------------------------------

/// Reads one value of every page of the cloud. A fork()ed child's first access to each page it inherited costs
/// a fault here (a hypervisor exit on these VMs, even for a read: 0.25 s for the 240 MB of 10 M points, measured
/// by building in a forked child and in the process that made the cloud). The process that loads or records a
/// cloud has its pages mapped, and the reference's timed part reads the PCL cloud its child has just made.
void touchPages(const std::vector<Eigen::Vector3d>& points) {
  const double* d = points.empty() ? nullptr : points.front().data();
  const std::size_t n = 3 * points.size(), per_page = 4096 / sizeof(double);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; i += per_page) sum += d[i];
  volatile double sink = sum;
  (void)sink;
}

/// `hand_over` (null: none) is the same cloud as `points`, handed over to the build (in a child: the child's copy).
PipelineResult runLibrary(const std::vector<Eigen::Vector3d>& points, int threads,
                          std::vector<Eigen::Vector3d>* hand_over = nullptr) {
  PipelineResult r;
  touchPages(points);  // not timed: as the process that made the cloud has it (see touchPages)
  const auto t0 = Clock::now();
  const SurfelMap map = hand_over ? SurfelMap::build(std::move(*hand_over), benchParams(threads))
                                  : SurfelMap::build(points, benchParams(threads));
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  double sum = 0.0;
  for (const surfel_nav::Surfel& s : map.surfels()) {
    if (!g_analytic) break;                              // a real cloud: no ground truth
    if (s.failed & surfel_nav::kTooFewPoints) continue;  // no plane fitted: its normal is a placeholder
    sum += normalErrorDeg(s.normal.cast<double>(), s.center);
    ++r.fitted;
  }
  r.surfels = map.size();
  r.normal_error_deg = r.fitted > 0 ? sum / static_cast<double>(r.fitted) : 0.0;
  r.ok = true;
  return r;
}

// ----------------------------------------------------------------------------------------------------------
// (b) The reference: plain PCL, single-threaded, structured like vox_nav's surfel construction
// ----------------------------------------------------------------------------------------------------------

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// One reference surfel: centre, plane, critics and cost.
struct ReferenceSurfel {
  Eigen::Vector3f center;
  Eigen::Vector4f plane;  ///< (A, B, C, D), unit (A, B, C), C >= 0.
  CriticValues critics;
  double cost = 0.0;
};

Cloud::Ptr toPcl(const std::vector<Eigen::Vector3d>& points) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (const auto& p : points)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return cloud;
}

/// P_S: pcl::UniformSampling with leaf d_s keeps, in each voxel, the point nearest the voxel centre.
Cloud::Ptr uniformSample(const Cloud::Ptr& cloud, double leaf) {
  pcl::UniformSampling<pcl::PointXYZ> sampling;
  sampling.setInputCloud(cloud);
  sampling.setRadiusSearch(leaf);
  Cloud::Ptr centres(new Cloud);
  sampling.filter(*centres);
  return centres;
}

/// RANSAC plane fit of one neighbourhood (eq. 1); a fresh SACSegmentation per surfel, as vox_nav does.
/// Returns false when PCL finds no plane.
bool fitPlane(const Cloud::Ptr& patch, const SurfelMapParams& p, Eigen::Vector4f* plane) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);  // least-squares refinement on the inliers, like the library's fit
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(p.ransac_threshold_m);
  seg.setMaxIterations(p.ransac_max_iterations);
  seg.setProbability(p.ransac_confidence);
  seg.setInputCloud(patch);
  pcl::ModelCoefficients coefficients;
  pcl::PointIndices inliers;
  seg.segment(inliers, coefficients);
  if (coefficients.values.size() != 4 || inliers.indices.empty()) return false;
  Eigen::Vector4f abcd(coefficients.values[0], coefficients.values[1], coefficients.values[2], coefficients.values[3]);
  const float norm = abcd.head<3>().norm();
  if (!(norm > 0.f)) return false;
  abcd /= norm;
  if (abcd.z() < 0.f) abcd = -abcd;  // orient the normal up, n_z >= 0
  *plane = abcd;
  return true;
}

/// The four critics of one patch against its plane, straight from the paper's equations.
CriticValues referenceCritics(const Eigen::Vector4f& plane, const Cloud& patch) {
  const Eigen::Vector3d n = plane.head<3>().cast<double>();  // unit, so the denominators of eqs. 3, 5 are 1
  const double d = plane.w();
  CriticValues c;
  // eq. 2: t_s = max(|atan2(n_x, n_z)|, |atan2(n_y, n_z)|)
  c.tilt_deg = std::max(std::abs(std::atan2(n.x(), n.z())), std::abs(std::atan2(n.y(), n.z()))) * kRadToDeg;
  double sum_abs = 0.0;
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -std::numeric_limits<double>::infinity();
  double above = -std::numeric_limits<double>::infinity();
  for (const pcl::PointXYZ& q : patch) {
    const double dist = n.x() * q.x + n.y() * q.y + n.z() * q.z + d;  // signed distance (A P + D) / |(A,B,C)|
    sum_abs += std::abs(dist);                                        // eq. 3
    z_min = std::min(z_min, static_cast<double>(q.z));                // eq. 4
    z_max = std::max(z_max, static_cast<double>(q.z));
    above = std::max(above, dist);  // eq. 5
  }
  c.roughness_m = sum_abs / static_cast<double>(patch.size());  // eq. 3: pd_s = 1/j sum |dist|
  c.height_diff_m = z_max - z_min;                              // eq. 4: hd_s = max P_z - min P_z
  c.clearance_m = above;                                        // eq. 5: gc_s = max signed dist
  return c;
}

/// eq. 6: J_s = w_t t_s + w_pd pd_s + w_hd hd_s + w_gc gc_s.
double referenceCost(const CriticValues& c, const surfel_nav::CriticParams& w) {
  return w.w_tilt * c.tilt_deg + w.w_roughness * c.roughness_m + w.w_height_diff * c.height_diff_m +
         w.w_clearance * c.clearance_m;
}

/// The whole reference pipeline on a PCL cloud: sampling, kd-tree, and per centre radius search, copy, RANSAC
/// and critics.
std::vector<ReferenceSurfel> referenceSurfels(const Cloud::Ptr& cloud, const SurfelMapParams& p) {
  const Cloud::Ptr centres = uniformSample(cloud, p.sampling_voxel_m);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);

  std::vector<ReferenceSurfel> surfels;
  std::vector<int> indices;
  std::vector<float> sq_dists;
  for (const pcl::PointXYZ& c : *centres) {
    if (tree.radiusSearch(c, p.neighbor_radius_m, indices, sq_dists) < p.min_neighbors) continue;
    Cloud::Ptr patch(new Cloud);
    patch->reserve(indices.size());
    for (int i : indices) patch->push_back((*cloud)[i]);
    ReferenceSurfel s;
    if (!fitPlane(patch, p, &s.plane)) continue;
    s.center = c.getVector3fMap();
    s.critics = referenceCritics(s.plane, *patch);
    s.cost = referenceCost(s.critics, p.critics);
    surfels.push_back(s);
  }
  return surfels;
}

PipelineResult runReference(const std::vector<Eigen::Vector3d>& points) {
  PipelineResult r;
  const SurfelMapParams p = benchParams(1);
  // Collinear samples of the grid make PCL print "Sample points too similar or collinear!" (as an error,
  // though RANSAC just draws again) tens of times; a fit that really fails shows in reference_surfels.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const Cloud::Ptr cloud = toPcl(points);  // not timed: vox_nav starts from a PCL cloud
  const auto t0 = Clock::now();
  const std::vector<ReferenceSurfel> surfels = referenceSurfels(cloud, p);
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  double sum = 0.0;
  if (g_analytic)
    for (const ReferenceSurfel& s : surfels)
      sum += normalErrorDeg(s.plane.head<3>().cast<double>(), s.center.cast<double>());
  r.surfels = surfels.size();
  r.fitted = g_analytic ? surfels.size() : 0;
  r.normal_error_deg = r.fitted > 0 ? sum / static_cast<double>(r.fitted) : 0.0;
  r.ok = true;
  return r;
}

// ----------------------------------------------------------------------------------------------------------
// Processes and memory
// ----------------------------------------------------------------------------------------------------------

/// Resident set size of this process now [MiB] (/proc/self/statm).
double currentRssMb() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0.0;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

PipelineResult failure(const std::string& what) {
  PipelineResult r;
  std::snprintf(r.error, sizeof(r.error), "%s", what.c_str());
  return r;
}

/// Runs `job` in a fork()ed child and returns its result and its peak RSS (ru_maxrss from wait4). The child
/// starts with the parent's pages (the cloud among them), so the cloud counts in every child's peak.
Measured runInChild(const std::function<PipelineResult()>& job) {
  Measured m;
  int fds[2];
  if (pipe(fds) != 0) {
    m.result = failure(std::string("pipe() failed: ") + std::strerror(errno));
    return m;
  }
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    m.result = failure(std::string("fork() failed: ") + std::strerror(errno));
    return m;
  }
  if (pid == 0) {  // child: run, report, leave without running the parent's atexit handlers
    close(fds[0]);
    PipelineResult r;
    try {
      r = job();
    } catch (const std::exception& e) {
      r = failure(e.what());
    } catch (...) {
      r = failure("unknown exception");
    }
    const char* bytes = reinterpret_cast<const char*>(&r);
    std::size_t done = 0;
    while (done < sizeof(r)) {
      const ssize_t n = write(fds[1], bytes + done, sizeof(r) - done);
      if (n <= 0) _exit(2);
      done += static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(0);
  }

  close(fds[1]);
  PipelineResult r;
  char* bytes = reinterpret_cast<char*>(&r);
  std::size_t got = 0;
  while (got < sizeof(r)) {
    const ssize_t n = read(fds[0], bytes + got, sizeof(r) - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fds[0]);
  int status = 0;
  struct rusage usage {};
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {}
  m.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / kKiBPerMiB;  // Linux: KiB
  if (got == sizeof(r)) {
    m.result = r;
  } else if (WIFSIGNALED(status)) {
    m.result = failure(std::string("child killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
                       strsignal(WTERMSIG(status)) + ")");
  } else {
    m.result = failure("child exited with status " + std::to_string(WEXITSTATUS(status)) + " without a result");
  }
  return m;
}

// ----------------------------------------------------------------------------------------------------------
// Machine description and output
// ----------------------------------------------------------------------------------------------------------

/// bench::machineJson() plus what this benchmark adds: the PCL version and the thread counts compared.
nlohmann::json machineJson(int threads) {
  nlohmann::json m = surfel_nav::bench::machineJson();
  m["pcl"] = PCL_VERSION_PRETTY;
  m["library_threads"] = threads;  // 0 = all cores
  m["reference_threads"] = 1;
  return m;
}

/// A measured number, or null when the pipeline was skipped or failed.
nlohmann::json orNull(const std::optional<Measured>& m, double (*get)(const Measured&)) {
  if (!m || !m->result.ok) return nullptr;
  return get(*m);
}

/// Whether a mean normal error exists: the pipeline ran and fitted at least one plane.
bool hasNormalError(const std::optional<Measured>& m) { return m && m->result.ok && m->result.fitted > 0; }

nlohmann::json normalErrorJson(const std::optional<Measured>& m) {
  return hasNormalError(m) ? nlohmann::json(m->result.normal_error_deg) : nlohmann::json(nullptr);
}

nlohmann::json rowJson(const Row& r) {
  const std::optional<Measured> lib(r.library);
  const double mpoints = static_cast<double>(r.points) / 1e6;
  nlohmann::json j;
  j["source"] = r.source;
  j["voxel_m"] = r.voxel_m;
  j["radius_m"] = r.radius_m;
  j["points"] = r.points;
  j["surfels"] = r.library.result.ok ? nlohmann::json(r.library.result.surfels) : nlohmann::json(nullptr);
  j["build_s"] = orNull(lib, [](const Measured& m) { return m.result.seconds; });
  j["build_s_runs"] = r.library_runs_s;
  j["reference_s"] = orNull(r.reference, [](const Measured& m) { return m.result.seconds; });
  j["speedup_vs_reference"] = (r.library.result.ok && r.reference && r.reference->result.ok)
                                  ? nlohmann::json(r.reference->result.seconds / r.library.result.seconds)
                                  : nlohmann::json(nullptr);
  j["peak_rss_mb"] = orNull(lib, [](const Measured& m) { return m.peak_rss_mb; });
  const auto handed_ok = r.handed && r.handed->result.ok ? r.handed : std::optional<Measured>();
  j["handed_peak_rss_mb"] = orNull(handed_ok, [](const Measured& m) { return m.peak_rss_mb; });
  j["handed_build_s"] = orNull(handed_ok, [](const Measured& m) { return m.result.seconds; });
  j["reference_peak_rss_mb"] = orNull(r.reference, [](const Measured& m) { return m.peak_rss_mb; });
  j["normal_error_deg"] = normalErrorJson(lib);
  j["reference_normal_error_deg"] = normalErrorJson(r.reference);
  j["build_s_per_mpoint"] =
      r.library.result.ok ? nlohmann::json(r.library.result.seconds / mpoints) : nlohmann::json(nullptr);
  j["surfels_per_s"] = r.library.result.ok && r.library.result.seconds > 0.0
                           ? nlohmann::json(static_cast<double>(r.library.result.surfels) / r.library.result.seconds)
                           : nlohmann::json(nullptr);
  j["reference_surfels_per_s"] =
      (r.reference && r.reference->result.ok && r.reference->result.seconds > 0.0)
          ? nlohmann::json(static_cast<double>(r.reference->result.surfels) / r.reference->result.seconds)
          : nlohmann::json(nullptr);
  j["cloud_rss_mb"] = r.cloud_rss_mb;
  j["baseline_rss_mb"] = r.baseline_rss_mb;
  j["reference_surfels"] =
      (r.reference && r.reference->result.ok) ? nlohmann::json(r.reference->result.surfels) : nlohmann::json(nullptr);
  if (!r.library.result.ok) j["error"] = r.library.result.error;
  if (!r.reference_note.empty()) j["reference_note"] = r.reference_note;
  return j;
}

/// A value printed with `precision` decimals, or "-" when it is absent.
std::string cell(bool present, double v, int precision) {
  if (!present) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  return buf;
}

void printHeader() {
  std::printf("%9s %8s %8s %9s %9s %8s %8s %8s %8s %8s %9s %9s\n", "points", "surfels", "build_s", "s/Mpoint", "ref_s",
              "speedup", "rss_MB", "hand_MB", "ref_MB", "cloud_MB", "nerr_deg", "ref_nerr");
}

void printRow(const Row& r) {
  const bool lib = r.library.result.ok;
  const bool ref = r.reference && r.reference->result.ok;
  const PipelineResult& a = r.library.result;
  const double mpoints = static_cast<double>(r.points) / 1e6;
  const bool handed = r.handed && r.handed->result.ok;
  std::printf("%9zu %8s %8s %9s %9s %8s %8s %8s %8s %8.1f %9s %9s\n", r.points,
              lib ? std::to_string(a.surfels).c_str() : "-", cell(lib, a.seconds, 3).c_str(),
              cell(lib, a.seconds / mpoints, 3).c_str(), cell(ref, ref ? r.reference->result.seconds : 0.0, 2).c_str(),
              cell(lib && ref, ref ? r.reference->result.seconds / a.seconds : 0.0, 1).c_str(),
              cell(lib, r.library.peak_rss_mb, 1).c_str(),
              cell(handed, handed ? r.handed->peak_rss_mb : 0.0, 1).c_str(),
              cell(ref, ref ? r.reference->peak_rss_mb : 0.0, 1).c_str(), r.cloud_rss_mb,
              cell(hasNormalError(r.library), a.normal_error_deg, 3).c_str(),
              cell(hasNormalError(r.reference), ref ? r.reference->result.normal_error_deg : 0.0, 3).c_str());
  std::fflush(stdout);
}

// ----------------------------------------------------------------------------------------------------------
// One size
// ----------------------------------------------------------------------------------------------------------

struct Options {
  std::vector<std::size_t> sizes{100000, 1000000, 4000000};
  std::vector<std::string> clouds;       ///< real clouds, benchmarked after the sizes
  std::vector<std::string> scenes;       ///< built-in scenes (d_s 0.2 m, r_s 0.6 m), after the clouds
  double voxel_m = 0.0, radius_m = 0.0;  ///< --voxel / --radius for the clouds (0: automatic)
  bool reference = true;
  std::size_t reference_max_points = 1000000;
  int threads = 0;
  int repeat = 3;  ///< library runs per cloud; the median is reported
  std::uint64_t seed = 20260101;
  std::string json_path;
};

/// One size of the synthetic terrain (cloud empty), one real cloud or one built-in scene ("scene:NAME").
Row benchmarkSize(std::size_t n, const Options& opt, const std::string& cloud_path = std::string()) {
  Row row;
  row.baseline_rss_mb = currentRssMb();
  std::vector<Eigen::Vector3d> cloud;
  const std::string kScene = "scene:";
  if (cloud_path.rfind(kScene, 0) == 0) {
    cloud = surfel_nav::makeScene(cloud_path.substr(kScene.size())).points;  // designed for d_s 0.2, r_s 0.6
    g_voxel_m = 0.2;
    g_radius_m = 0.6;
    g_analytic = false;
    row.source = cloud_path;
    n = cloud.size();
  } else if (cloud_path.empty()) {
    cloud = surfel_nav::bench::makeTerrain(n, opt.seed);
    g_voxel_m = 0.2;
    g_radius_m = 0.6;
    g_analytic = true;
  } else {
    cloud = surfel_nav::loadCloud(cloud_path);
    const surfel_nav::bench::AutoParams a = surfel_nav::bench::autoParams(cloud);
    g_voxel_m = opt.voxel_m > 0.0 ? opt.voxel_m : a.voxel_m;
    g_radius_m = opt.radius_m > 0.0 ? opt.radius_m : a.radius_m;
    g_analytic = false;
    row.source = cloud_path;
    n = cloud.size();
  }
  row.voxel_m = g_voxel_m;
  row.radius_m = g_radius_m;
  row.points = n;
  row.cloud_rss_mb = currentRssMb();

  // A build takes a fraction of a second, so one run on a shared machine is noisy: the library runs --repeat
  // times, each in a fresh child, and the median run is reported (with its peak RSS). The reference, which
  // takes seconds, runs once.
  std::vector<Measured> runs;
  for (int k = 0; k < opt.repeat; ++k) {
    runs.push_back(runInChild([&] { return runLibrary(cloud, opt.threads); }));
    if (!runs.back().result.ok) break;  // a failed build is reported as it is
    row.library_runs_s.push_back(runs.back().result.seconds);
  }
  if (runs.back().result.ok) {
    std::sort(runs.begin(), runs.end(),
              [](const Measured& a, const Measured& b) { return a.result.seconds < b.result.seconds; });
    row.library = runs[runs.size() / 2];
  } else {
    row.library = runs.back();
  }
  if (!row.library.result.ok)
    std::fprintf(stderr, "library build failed at %zu points: %s\n", n, row.library.result.error);
  // The peak when the caller hands the cloud over (the tools' file builds do): in the child, its copy is moved.
  if (row.library.result.ok) row.handed = runInChild([&] { return runLibrary(cloud, opt.threads, &cloud); });

  if (!opt.reference) {
    row.reference_note = "skipped (--no-reference)";
  } else if (n > opt.reference_max_points) {
    row.reference_note = "skipped: " + std::to_string(n) + " points > --reference-max-points " +
                         std::to_string(opt.reference_max_points);
  } else {
    row.reference = runInChild([&] { return runReference(cloud); });
    if (!row.reference->result.ok) {
      row.reference_note = std::string("failed: ") + row.reference->result.error;
      std::fprintf(stderr, "reference failed at %zu points: %s\n", n, row.reference->result.error);
    }
  }
  return row;
}

/// Issue 13's map-build targets, from this run's rows: >= 60x the reference at 1 M points; 10 M points in
/// <= 2 s and <= 600 MB; every real cloud and scene at least half the 1 M-point terrain's surfels per second
/// (its `surfels_per_s_vs_terrain`, added to each row here).
nlohmann::json targetsJson(nlohmann::json& results) {
  nlohmann::json t = nlohmann::json::object();
  const nlohmann::json* terrain = nullptr;
  for (const auto& r : results)
    if (r["source"] == "synthetic terrain" && r["points"] == 1000000 && r["surfels_per_s"].is_number()) terrain = &r;
  if (terrain) {
    const double rate = (*terrain)["surfels_per_s"].get<double>();
    t["terrain_surfels_per_s"] = rate;
    const auto& sp = (*terrain)["speedup_vs_reference"];
    t["speedup_1m"] = {{"target", ">= 60"}, {"value", sp}, {"met", sp.is_number() && sp.get<double>() >= 60.0}};
    nlohmann::json per = nlohmann::json::array();
    for (auto& r : results) {
      if (r["source"] == "synthetic terrain" || !r["surfels_per_s"].is_number()) continue;
      const double ratio = r["surfels_per_s"].get<double>() / rate;
      r["surfels_per_s_vs_terrain"] = ratio;
      per.push_back({{"source", r["source"]}, {"value", ratio}, {"met", ratio >= 0.5}});
    }
    t["half_terrain_rate"] = {{"target", ">= 0.5 x the 1 M-point terrain's surfels/s"}, {"clouds", per}};
  }
  for (const auto& r : results)
    if (r["source"] == "synthetic terrain" && r["points"] == 10000000 && r["build_s"].is_number()) {
      const double s = r["build_s"].get<double>(), mb = r["peak_rss_mb"].get<double>();
      t["build_10m"] = {
          {"target", "<= 2 s, <= 600 MB"}, {"build_s", s}, {"peak_rss_mb", mb}, {"met", s <= 2.0 && mb <= 600.0}};
      if (r["handed_peak_rss_mb"].is_number()) {  // the cloud handed over to the build
        const double handed = r["handed_peak_rss_mb"].get<double>();
        t["build_10m"]["handed_peak_rss_mb"] = handed;
        t["build_10m"]["memory_met_handed"] = handed <= 600.0;
      }
    }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  std::size_t points = 0;
  bool no_reference = false;
  bool no_synthetic = false;

  CLI::App app{
      "Times SurfelMap::build() (d_s 0.2 m, r_s 0.6 m; per cloud for --cloud) against a single-threaded plain-PCL "
      "reference "
      "pipeline in the style of vox_nav, on a synthetic 0.1 m-grid terrain; reports time, speedup, "
      "peak RSS of each (measured in separate child processes) and mean normal error against the "
      "analytic terrain normals."};
  app.add_option("--points", points, "Benchmark only this cloud size (default: 100000, 1000000 and 4000000)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{200000000}));
  app.add_option("--sizes", opt.sizes, "Synthetic cloud sizes, comma-separated (e.g. 100000,1000000,4000000,10000000)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--cloud", opt.clouds, "Also benchmark this point cloud file (PCD / PLY; repeatable)");
  app.add_option("--scene", opt.scenes,
                 "Also benchmark this built-in scene (e.g. car_park, spiral; d_s 0.2 m, r_s 0.6 m; repeatable)");
  app.add_option("--voxel", opt.voxel_m, "d_s for --cloud [m] (default: automatic from the density)")
      ->check(CLI::PositiveNumber);
  app.add_option("--radius", opt.radius_m, "r_s for --cloud [m] (default: automatic from the density)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-synthetic", no_synthetic, "Benchmark only the --cloud files");
  app.add_flag("--no-reference", no_reference, "Skip the (slow) PCL reference pipeline");
  app.add_option("--reference-max-points", opt.reference_max_points,
                 "Skip the reference above this many points (its fields become null)")
      ->capture_default_str();
  app.add_option("--threads", opt.threads, "Library worker threads, 0 = all cores")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app.add_option("--repeat", opt.repeat,
                 "Library builds per cloud, each in its own child process; the median is reported")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--seed", opt.seed, "Seed of the terrain noise")->capture_default_str();
  app.add_option("--json", opt.json_path, "Also write the results to this JSON file");
  CLI11_PARSE(app, argc, argv);
  if (points > 0) opt.sizes = {points};
  if (no_synthetic) opt.sizes.clear();
  opt.reference = !no_reference;

  const nlohmann::json machine = machineJson(opt.threads);
  std::printf("bench_map_build: surfel_nav %s, %s, %u cores, library threads %s, reference 1 thread\n",
              SURFEL_NAV_VERSION_STRING, machine.value("compiler", "unknown").c_str(),
              std::thread::hardware_concurrency(), opt.threads == 0 ? "all" : std::to_string(opt.threads).c_str());
  std::printf("build_s = median of %d library runs (fresh child processes); the reference runs once\n", opt.repeat);
  std::printf(
      "d_s 0.2 m, r_s 0.6 m; MB = 2^20 bytes; rss_MB, ref_MB = peak RSS (ru_maxrss) of the pipeline's own\n"
      "child process, which inherits the cloud; hand_MB = the same for one more build handed the cloud\n"
      "(SurfelMap::build(std::move(cloud)): released once gridded); cloud_MB = parent RSS after generating\n"
      "the cloud, shared library pages included (a child counts only the library pages it touches itself);\n"
      "nerr = mean angle between fitted and analytic normals [deg]\n\n");
  printHeader();

  std::vector<Row> rows;
  bool failed = false;
  for (std::size_t n : opt.sizes) {
    rows.push_back(benchmarkSize(n, opt));
    printRow(rows.back());
    failed = failed || !rows.back().library.result.ok || (rows.back().reference && !rows.back().reference->result.ok);
  }
  std::vector<std::string> inputs = opt.clouds;
  for (const std::string& name : opt.scenes) inputs.push_back("scene:" + name);
  for (const std::string& path : inputs) {
    try {
      rows.push_back(benchmarkSize(0, opt, path));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cannot benchmark %s: %s\n", path.c_str(), e.what());
      failed = true;
      continue;
    }
    std::printf("%s (d_s %.2f m, r_s %.2f m):\n", path.c_str(), rows.back().voxel_m, rows.back().radius_m);
    printRow(rows.back());
    failed = failed || !rows.back().library.result.ok || (rows.back().reference && !rows.back().reference->result.ok);
  }
  for (const Row& r : rows)
    if (!r.reference_note.empty()) std::printf("note: %zu points: reference %s\n", r.points, r.reference_note.c_str());

  if (!opt.json_path.empty()) {
    nlohmann::json out;
    out["benchmark"] = "bench_map_build";
    out["command"] = surfel_nav::bench::commandLine(argc, argv);
    out["machine"] = machine;
    out["results"] = nlohmann::json::array();
    for (const Row& r : rows) out["results"].push_back(rowJson(r));
    out["targets"] = targetsJson(out["results"]);
    try {
      surfel_nav::bench::writeJson(opt.json_path, out);  // paths relative to the repository
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cannot write %s: %s\n", opt.json_path.c_str(), e.what());
      return 1;
    }
  }
  return failed ? 1 : 0;
}
