#include "slam_plugins/mrpt_icp_options.h"

namespace slam_plugins {

MrptIcpOptions MrptIcpOptions::read(const wheelchair_hw::ConfigReader& r, const MrptIcpOptions& defaults) {
  MrptIcpOptions o = defaults;
  o.algorithm = r.text("icp_algorithm", o.algorithm);
  o.max_iterations = r.integer("icp_max_iterations", o.max_iterations);
  o.threshold_dist = r.number("icp_threshold_dist", o.threshold_dist);
  o.threshold_ang = r.number("icp_threshold_ang", o.threshold_ang);
  o.alfa = r.number("icp_alfa", o.alfa);
  o.smallest_threshold_dist = r.number("icp_smallest_threshold_dist", o.smallest_threshold_dist);
  o.only_unique_robust = r.boolean("icp_only_unique_robust", o.only_unique_robust);
  o.decimation = r.integer("icp_decimation", o.decimation);
  if (o.algorithm != "classic" && o.algorithm != "levenberg_marquardt") {
    r.fail("icp_algorithm", "must be classic or levenberg_marquardt");
  }
  if (o.max_iterations < 1 || o.max_iterations > 10000) r.fail("icp_max_iterations", "must be in [1, 10000]");
  if (!(o.threshold_dist > 0.0)) r.fail("icp_threshold_dist", "must be > 0");
  if (!(o.threshold_ang >= 0.0 && o.threshold_ang < 1.0)) r.fail("icp_threshold_ang", "must be in [0, 1) rad");
  if (!(o.alfa > 0.0 && o.alfa < 1.0)) r.fail("icp_alfa", "must be in (0, 1)");
  if (!(o.smallest_threshold_dist > 0.0 && o.smallest_threshold_dist <= o.threshold_dist)) {
    r.fail("icp_smallest_threshold_dist", "must be in (0, icp_threshold_dist]");
  }
  if (o.decimation < 1 || o.decimation > 1000) r.fail("icp_decimation", "must be in [1, 1000]");
  return o;
}

}  // namespace slam_plugins
