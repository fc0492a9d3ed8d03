// slam_metrics_tool: scores an estimated trajectory (TUM file) against a
// ground truth (TUM file) and/or a Kümmerle relations file, and prints one
// JSON line with every metric of the slam_metrics library.
#include <cstdlib>
#include <iostream>
#include <string>

#include "slam_plugins/ate.h"
#include "slam_plugins/global_error.h"
#include "slam_plugins/placement_objective.h"
#include "slam_plugins/relations.h"
#include "slam_plugins/relative_error.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"

using namespace slam_plugins;

namespace {

int usage() {
  std::cerr << "usage: slam_metrics_tool --est EST.tum [--gt GT.tum] [--relations FILE]\n"
               "         [--delta S] [--tolerance S] [--max-diff S] [--objective KIND] [--min-coverage F]\n"
               "         [--interpolate] [--no-align-origin] [--global-every S]\n"
               "  --gt:        relative error from ground-truth relations every --delta s (0.5),\n"
               "               global error, ATE (association --max-diff, 0.01 s) and the objective\n"
               "  --relations: relative error against a relations file (--interpolate: the estimate\n"
               "               interpolated at the relation stamps, poses up to 2 s apart)\n"
               "  --tolerance: pose look-up tolerance for relative and global errors (0.1 s)\n"
               "  --objective: eq4_11 (default), rpe, ate_rmse, weighted\n"
               "  --no-align-origin: global error with the estimate as it is (default: its first\n"
               "               pose put on the ground truth's pose at that stamp)\n"
               "  --global-every: objective's global term over one estimated pose per S s (0: all)\n";
  return 2;
}

bool number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && out == out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string gt_file, est_file, relations_file;
  PlacementObjective::Options objective;
  bool interpolate = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    double v = 0.0;
    if (a == "--gt" && has_value) {
      gt_file = argv[++i];
    } else if (a == "--est" && has_value) {
      est_file = argv[++i];
    } else if (a == "--relations" && has_value) {
      relations_file = argv[++i];
    } else if (a == "--no-align-origin") {
      objective.align_origin = false;
    } else if (a == "--interpolate") {
      interpolate = true;
    } else if (a == "--objective" && has_value) {
      objective.kind = argv[++i];
    } else if (a == "--delta" && has_value && number(argv[i + 1], v)) {
      objective.relation_delta_s = v;
      ++i;
    } else if (a == "--tolerance" && has_value && number(argv[i + 1], v)) {
      objective.tolerance_s = v;
      ++i;
    } else if (a == "--max-diff" && has_value && number(argv[i + 1], v)) {
      objective.ate_max_diff_s = v;
      ++i;
    } else if (a == "--global-every" && has_value && number(argv[i + 1], v)) {
      objective.global_every_s = v;
      ++i;
    } else if (a == "--min-coverage" && has_value && number(argv[i + 1], v)) {
      objective.min_coverage = v;
      ++i;
    } else {
      std::cerr << "slam_metrics_tool: bad argument '" << a << "'\n";
      return usage();
    }
  }
  if (est_file.empty() || (gt_file.empty() && relations_file.empty())) return usage();
  try {
    const PlacementObjective placement(objective);  // checks the options first
    const Trajectory est = Trajectory::fromTumFile(est_file);
    wheelchair_hw::JsonObject out;
    out.add("est", est_file).add("est_poses", static_cast<uint64_t>(est.size()));
    out.add("est_backward_steps", static_cast<uint64_t>(est.backwardSteps()));
    if (!relations_file.empty()) {
      RelativeError::Options ro;
      ro.tolerance_s = objective.tolerance_s;
      ro.interpolate = interpolate;
      const auto relations = RelationsFile::read(relations_file);
      out.add("relations_file", relations_file);
      out.addRaw("relations_error", RelativeError(ro).evaluate(relations, est).json().str());
    }
    if (!gt_file.empty()) {
      const Trajectory gt = Trajectory::fromTumFile(gt_file);
      out.add("gt", gt_file).add("gt_poses", static_cast<uint64_t>(gt.size()));
      out.add("gt_backward_steps", static_cast<uint64_t>(gt.backwardSteps()));
      const ObjectiveResult r = placement.evaluate(gt, est);
      out.add("delta_s", objective.relation_delta_s).add("tolerance_s", objective.tolerance_s);
      out.add("max_diff_s", objective.ate_max_diff_s);
      out.addRaw("relative", r.relative.json().str());
      out.addRaw("global", r.global.json().str());
      out.addRaw("ate", r.ate.json().str());
      out.addRaw("objective", r.json().str());
    }
    std::cout << out.str() << std::endl;
  } catch (const wheelchair_hw::ConfigError& e) {
    std::cerr << "slam_metrics_tool: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "slam_metrics_tool: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
