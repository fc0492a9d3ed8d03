#include "slam_plugins/placement_objective.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "wheelchair_hw/config_error.h"

namespace slam_plugins {

using wheelchair_hw::ConfigError;

const std::vector<std::string>& PlacementObjective::kinds() {
  static const std::vector<std::string> names = {"eq4_11", "rpe", "ate_rmse", "weighted"};
  return names;
}

PlacementObjective::PlacementObjective(Options options) : options_(std::move(options)) {
  const auto& k = kinds();
  if (std::find(k.begin(), k.end(), options_.kind) == k.end()) {
    std::string known;
    for (const auto& n : k) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("", "kind", "unknown objective '" + options_.kind + "' (known: " + known + ")");
  }
  auto positive = [](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError("", key, "must be a positive number");
  };
  auto non_negative = [](const char* key, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw ConfigError("", key, "must be a finite number >= 0");
  };
  positive("relation_delta_s", options_.relation_delta_s);
  positive("tolerance_s", options_.tolerance_s);
  positive("ate_max_diff_s", options_.ate_max_diff_s);
  non_negative("min_coverage", options_.min_coverage);
  non_negative("global_every_s", options_.global_every_s);
  if (options_.min_coverage > 1.0) throw ConfigError("", "min_coverage", "must be in [0, 1]");
  non_negative("w_relative", options_.w_relative);
  non_negative("w_rotation", options_.w_rotation);
  non_negative("w_global", options_.w_global);
  non_negative("w_ate", options_.w_ate);
}

ObjectiveResult PlacementObjective::evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const {
  ObjectiveResult r;
  r.kind = options_.kind;
  r.align_origin = options_.align_origin;
  RelativeError::Options ro;
  ro.delta_s = options_.relation_delta_s;
  ro.tolerance_s = options_.tolerance_s;
  r.relative = RelativeError(ro).evaluate(ground_truth, estimate);
  GlobalError::Options go;
  go.tolerance_s = options_.tolerance_s;
  go.align_origin = options_.align_origin;
  if (options_.global_every_s > 0.0) {
    std::vector<wheelchair_hw::StampedPose> kept;
    for (const auto& p : estimate.poses()) {
      if (kept.empty() || p.stamp >= kept.back().stamp + options_.global_every_s - 1e-6) kept.push_back(p);
    }
    r.global = GlobalError(go).evaluate(ground_truth, Trajectory(std::move(kept)));
  } else {
    r.global = GlobalError(go).evaluate(ground_truth, estimate);
  }
  AbsoluteTrajectoryError::Options ao;
  ao.max_diff_s = options_.ate_max_diff_s;
  r.ate = AbsoluteTrajectoryError(ao).evaluate(ground_truth, estimate);

  r.relative_term = 0.5 * r.relative.trans.sum;
  r.global_term = 0.5 * r.global.euclidean.sum;
  r.coverage = r.relative.relations > 0
                   ? static_cast<double>(r.relative.used) / static_cast<double>(r.relative.relations)
                   : 0.0;

  if (r.relative.relations == 0) {
    r.reason = "the ground truth gives no relations (shorter than relation_delta_s?)";
  } else if (r.relative.used == 0 || r.coverage < options_.min_coverage) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "the estimate covers %zu of %zu relations (%.1f%% < min_coverage %.1f%%)",
                  r.relative.used, r.relative.relations, 100.0 * r.coverage, 100.0 * options_.min_coverage);
    r.reason = buf;
  } else if (options_.kind == "ate_rmse" && r.ate.pairs == 0) {
    r.reason = "no estimated pose within ate_max_diff_s of a ground-truth pose";
  } else {
    r.valid = true;
  }
  if (!r.valid) {
    r.value = INFINITY;
    return r;
  }

  if (options_.kind == "eq4_11") {
    r.value = r.relative_term + r.global_term;
  } else if (options_.kind == "rpe") {
    r.value = r.relative.trans.mean;
  } else if (options_.kind == "ate_rmse") {
    r.value = r.ate.aligned.rmse;
  } else {  // weighted
    const double ate = r.ate.pairs > 0 ? r.ate.aligned.rmse : 0.0;
    r.value = options_.w_relative * r.relative.trans.sum + options_.w_rotation * r.relative.rot.sum +
              options_.w_global * r.global.euclidean.sum + options_.w_ate * ate;
  }
  return r;
}

wheelchair_hw::JsonObject ObjectiveResult::json() const {
  const char* f = "%.12g";
  wheelchair_hw::JsonObject j;
  j.add("kind", kind)
      .add("value", value, f)
      .add("valid", valid)
      .add("reason", reason)
      .add("align_origin", align_origin)
      .add("relative_term_m", relative_term, f)
      .add("global_term_m", global_term, f)
      .add("coverage", coverage, f)
      .add("rpe_trans_mean_m", relative.trans.mean, f)
      .add("rpe_rot_mean_deg", relative.rot.mean, f)
      .add("global_mean_m", global.euclidean.mean, f)
      .add("ate_rmse_m", ate.aligned.rmse, f)
      .add("ate_rmse_unaligned_m", ate.unaligned.rmse, f)
      .add("relations", static_cast<uint64_t>(relative.relations))
      .add("relations_used", static_cast<uint64_t>(relative.used))
      .add("poses_used", static_cast<uint64_t>(global.used));
  return j;
}

}  // namespace slam_plugins
