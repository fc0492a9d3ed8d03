#include "slam_plugins/slam_evaluation.h"

#include <sys/resource.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "slam_plugins/relations.h"
#include "slam_plugins/resource_sampler.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/make_directories.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_hw/map_picture.h"
#include "wheelchair_hw/tum_file.h"

namespace slam_plugins {

using wheelchair_hw::JsonObject;
using wheelchair_hw::StampedPose;

namespace {
// User + system CPU seconds used so far by every thread of this process.
double processCpuSeconds() {
  struct rusage usage;
  if (::getrusage(RUSAGE_SELF, &usage) != 0) return NAN;
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// The headline numbers of a relative error (null when nothing was used).
void addRelative(JsonObject& j, const RelativeErrorResult& r, const std::string& prefix) {
  j.add(prefix + "trans_mean", r.trans.mean, "%.6g")
      .add(prefix + "trans_std", r.trans.std, "%.6g")
      .add(prefix + "rot_mean_deg", r.rot.mean, "%.6g")
      .add(prefix + "rot_std_deg", r.rot.std, "%.6g");
}

void writeOutputs(const SlamBackend& backend, const Dataset& data, const SlamEvaluation::Result& r,
                  const std::string& dir, const std::string& metrics_json, const std::string& resources_csv) {
  wheelchair_hw::makeDirectories(dir);
  const std::string base = dir + "/";
  wheelchair_hw::TumFile::write(base + "trajectory.tum", r.revised);
  wheelchair_hw::TumFile::write(base + "trajectory_online.tum", r.online);
  wheelchair_hw::TumFile::write(base + "odometry.tum", data.odometry_track);
  if (!data.ground_truth.empty()) wheelchair_hw::TumFile::write(base + "ground_truth.tum", data.ground_truth);
  const wheelchair_hw::OccupancyGrid map = backend.map();
  if (map.width() > 0) {
    wheelchair_hw::MapFile::save(map, base + "map");
    wheelchair_hw::MapPicture(map).write(base + "map.png");
    // Drawn in the SLAM map frame (odometry's frame at the start).
    const wheelchair_hw::Pose2D to_map = r.anchor.inverse();
    auto inMap = [&](const std::vector<StampedPose>& poses) {
      std::vector<StampedPose> out = poses;
      for (StampedPose& p : out) p.pose = to_map * p.pose;
      return out;
    };
    wheelchair_hw::MapPicture path(map);
    path.drawPath(data.odometry_track, wheelchair_hw::MapPicture::kOdometry);
    if (!data.ground_truth.empty()) path.drawPath(inMap(data.ground_truth), wheelchair_hw::MapPicture::kGroundTruth);
    path.drawPath(inMap(r.revised), wheelchair_hw::MapPicture::kSlam);
    path.write(base + "path.png");
  }
  wheelchair_hw::AtomicFile::write(base + "metrics.json", metrics_json + "\n");
  wheelchair_hw::AtomicFile::write(base + "resources.csv", resources_csv);
}
}  // namespace

SlamEvaluation::Result SlamEvaluation::run(SlamBackend& backend, const std::string& plugin, const Dataset& data,
                                           const Options& options) {
  // Read the relations before spending minutes on SLAM: a bad file fails fast.
  std::vector<Relation> relations;
  if (!options.relations_file.empty()) relations = RelationsFile::read(options.relations_file);

  Result r;
  r.data_s = data.duration();
  ResourceSampler::Options sampler_options;
  sampler_options.period_s = options.resource_period_s;
  ResourceSampler sampler(sampler_options);
  sampler.start();
  r.online.reserve(data.scans.size());
  const double cpu0 = processCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < data.scans.size(); ++i) {
    backend.addScan(data.scans[i], data.odometry[i]);
    r.online.push_back({data.scans[i].stamp, backend.pose()});
  }
  r.revised = backend.trajectory();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_s = processCpuSeconds() - cpu0;
  sampler.stop();
  r.peak_rss_mb = sampler.peakRssMb();
  r.mean_cpu_percent = sampler.meanCpuPercent();

  const Trajectory revised(r.revised), online(r.online);
  RelativeError::Options rel_options;
  rel_options.tolerance_s = options.tolerance_s;
  rel_options.delta_s = options.rpe_delta_s;
  const RelativeError relative(rel_options);
  if (!relations.empty()) {
    r.has_relations = true;
    r.relations = relative.evaluate(relations, revised);
    r.relations_online = relative.evaluate(relations, online);
  }
  if (!data.ground_truth.empty() && !r.revised.empty()) {
    r.has_ground_truth = true;
    const Trajectory truth(data.ground_truth);
    // The SLAM map frame starts where the chair started; the ground truth is in
    // the world frame. Anchor the estimate at the true start pose so that the
    // global (unaligned) errors compare like with like, as the dissertation's
    // runs did by starting at the world origin.
    const wheelchair_hw::StampedPose* start = truth.nearest(r.revised.front().stamp, options.tolerance_s);
    if (start) {
      r.anchor = start->pose * r.revised.front().pose.inverse();
      for (StampedPose& p : r.revised) p.pose = r.anchor * p.pose;
      for (StampedPose& p : r.online) p.pose = r.anchor * p.pose;
    }
    const Trajectory revised(r.revised), online(r.online);
    r.ate = AbsoluteTrajectoryError().evaluate(truth, revised);
    GlobalError::Options global_options;
    global_options.tolerance_s = options.tolerance_s;
    r.global = GlobalError(global_options).evaluate(truth, revised);
    r.rpe = relative.evaluate(truth, revised);
    if (!r.has_relations) {
      r.relations = r.rpe;
      r.relations_online = relative.evaluate(truth, online);
    }
  }

  const CostSummary cost = backend.cost();
  JsonObject line;
  line.add("plugin", plugin).add("dataset", data.name);
  const bool scored = r.has_relations || r.has_ground_truth;
  if (scored) {
    addRelative(line, r.relations, "");
    line.add("trans_sq", r.relations.trans_sq.mean, "%.6g")
        .add("rot_sq", r.relations.rot_sq.mean, "%.6g")
        .add("relations_used", static_cast<uint64_t>(r.relations.used))
        .add("relations_skipped", static_cast<uint64_t>(r.relations.skipped));
  } else {
    for (const char* k : {"trans_mean", "trans_std", "rot_mean_deg", "rot_std_deg", "trans_sq", "rot_sq"}) {
      line.add(k, NAN);
    }
    line.add("relations_used", 0).add("relations_skipped", 0);
  }
  line.add("data_s", r.data_s, "%.2f")
      .add("wall_s", r.wall_s, "%.3f")
      .add("rtf", r.wall_s > 0.0 ? r.data_s / r.wall_s : NAN, "%.1f")
      .add("cpu_s", r.cpu_s, "%.3f")
      .add("rtf_cpu", r.cpu_s > 0.0 ? r.data_s / r.cpu_s : NAN, "%.1f")
      .add("peak_rss_mb", r.peak_rss_mb, "%.1f");
  if (r.has_ground_truth) {
    line.add("ate_rmse", r.ate.aligned.rmse, "%.6g")
        .add("ate_rmse_unaligned", r.ate.unaligned.rmse, "%.6g")
        .add("global_x_mean", r.global.x.mean, "%.6g")
        .add("global_y_mean", r.global.y.mean, "%.6g");
  }
  if (scored) addRelative(line, r.relations_online, "online_");
  line.add("scans", cost.scans)
      .add("integrations", cost.integrations)
      .add("rejected_scans", cost.rejected_scans)
      .add("skipped_scans", static_cast<uint64_t>(data.skipped_scans))
      .add("mean_cpu_percent", r.mean_cpu_percent, "%.1f")
      .add("backend_memory_mb", cost.memory_bytes / 1048576.0, "%.1f")
      .add("max_update_s", cost.max_update_s, "%.4f");
  r.json = line.str();

  if (!options.out_dir.empty()) {
    JsonObject full;
    full.addRaw("summary", r.json);
    if (r.has_relations) {
      full.addRaw("relations", r.relations.json().str()).addRaw("relations_online", r.relations_online.json().str());
    }
    if (r.has_ground_truth) {
      full.addRaw("ate", r.ate.json().str()).addRaw("global", r.global.json().str()).addRaw("rpe", r.rpe.json().str());
    }
    full.addRaw("resources", sampler.summaryJson().str());
    std::string notes = "[";
    for (std::size_t i = 0; i < data.notes.size(); ++i) notes += (i ? ", " : "") + JsonObject::quote(data.notes[i]);
    full.addRaw("dataset_notes", notes + "]");
    writeOutputs(backend, data, r, options.out_dir, full.str(), sampler.csv());
  }
  return r;
}

}  // namespace slam_plugins
