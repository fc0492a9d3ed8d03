// Our ATE and RPE against evo's (evo_ape / evo_rpe 1.38.1, from the
// virtualenv `make setup` makes), on TUM files both read. Fails, never
// skips, when evo is missing.
//
// What is compared, to 1e-6 (and why it must agree):
// - ATE without alignment = evo_ape tum gt est (translation_part): both
//   associate by nearest stamp within 0.01 s, the shorter trajectory driving
//   (the estimate on a tie), and take |p_est − p_gt|.
// - ATE with SE(2) alignment = evo_ape ... -a: evo's SE(3) Umeyama without
//   scale on planar data (z = 0) is a rotation about z, the same least-squares
//   fit as our closed-form SE(2) one.
// - RPE = evo_rpe ... --delta 5 --delta_unit f (translation_part and
//   angle_deg): on a 10 Hz trajectory 5 frames are our 0.5 s; both use
//   consecutive non-overlapping pairs and E = Q_rel⁻¹ · P_rel, whose
//   translation length and rotation angle are our trans and rot errors.
//   evo's rmse² is our mean of squared errors (trans_sq, rot_sq).
// - Global error (Euclidean) = evo_ape without alignment when estimate and
//   ground truth share their stamps (both then pair every pose with itself).
// evo has no per-axis global error, no squared-error std and no relations
// files; those are checked by hand-computed tests only.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "slam_plugins/ate.h"
#include "slam_plugins/global_error.h"
#include "slam_plugins/relative_error.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_hw/tum_file.h"

using namespace slam_plugins;
using wheelchair_hw::Pose2D;
using wheelchair_hw::StampedPose;

namespace {

const std::string kVenv = EVO_VENV;

// A deterministic normal generator (SplitMix64 + Box-Muller), the same on
// every platform.
class Noise {
 public:
  explicit Noise(uint64_t seed) : state_(seed) {}
  double normal(double sigma) {
    const double u1 = (static_cast<double>(next() >> 11) + 0.5) / 9007199254740992.0;
    const double u2 = static_cast<double>(next() >> 11) / 9007199254740992.0;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(next() >> 11) / 9007199254740992.0); }

 private:
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  uint64_t state_;
};

// A wheelchair-like ground truth: 0.4 m/s, turning rate 0.3·sin(0.2 t) rad/s,
// exact arcs, `rate_hz` poses per second for `duration_s`, from stamp 1000.
std::vector<StampedPose> groundTruth(double rate_hz, double duration_s) {
  std::vector<StampedPose> out;
  Pose2D p(1.0, -2.0, 0.3);
  const int n = static_cast<int>(std::lround(duration_s * rate_hz));
  const double dt = 1.0 / rate_hz;
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    out.push_back({1000.0 + t, p});
    const double v = 0.4, w = 0.3 * std::sin(0.2 * (t + 0.5 * dt));
    const double dth = w * dt;
    const double chord = std::fabs(dth) < 1e-12 ? v * dt : 2.0 * v / w * std::sin(0.5 * dth);
    p = p * Pose2D(chord * std::cos(0.5 * dth), chord * std::sin(0.5 * dth), dth);
  }
  return out;
}

// Odometry-like estimate: starts `offset` off the ground truth's start and
// composes every true increment with Gaussian noise and a small yaw bias.
std::vector<StampedPose> drifting(const std::vector<StampedPose>& gt, const Pose2D& offset, uint64_t seed) {
  Noise noise(seed);
  std::vector<StampedPose> out{{gt[0].stamp, gt[0].pose * offset}};
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const Pose2D step = gt[i - 1].pose.between(gt[i].pose);
    const Pose2D err(noise.normal(0.004), noise.normal(0.004), 0.0008 + noise.normal(0.003));
    out.push_back({gt[i].stamp, out.back().pose * step * err});
  }
  return out;
}

struct Process {
  int status = -1;
  std::string out;
};

Process run(const std::string& cmd) {
  Process r;
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs an evo app ("evo_ape" / "evo_rpe") with --save_results and returns
// its statistics (rmse, mean, median, std, min, max, sse, count).
std::map<std::string, double> evo(const std::string& dir, const std::string& app, const std::string& args) {
  static int n = 0;
  const std::string zip = dir + "/" + app + "_" + std::to_string(n++) + ".zip";
  // HOME: evo keeps its settings in ~/.evo; give it the scratch folder.
  const std::string env = "HOME=" + dir + " MPLBACKEND=Agg ";
  const Process p = run(env + kVenv + "/bin/" + app + " tum " + dir + "/gt.tum " + dir + "/est.tum " + args +
                        " --no_warnings --save_results " + zip);
  EXPECT_EQ(p.status, 0) << app << " " << args << ":\n" << p.out;
  const Process s = run(kVenv + "/bin/python " + EVO_STATS_PY + " " + zip);
  EXPECT_EQ(s.status, 0) << s.out;
  std::map<std::string, double> stats;
  std::istringstream lines(s.out);
  std::string name;
  double value;
  while (lines >> name >> value) stats[name] = value;
  EXPECT_EQ(stats.size(), 8u) << s.out;
  return stats;
}

// One compared quantity; printed as a JSON line (the figures of the report).
void same(const std::string& what, double ours, double theirs, double tol = 1e-6) {
  wheelchair_hw::JsonObject j;
  j.add("quantity", what).add("ours", ours, "%.12g").add("evo", theirs, "%.12g").add("diff", ours - theirs, "%.3g");
  std::cout << j.str() << std::endl;
  EXPECT_NEAR(ours, theirs, tol * std::max(1.0, std::fabs(theirs))) << what;
}

void sameStats(const std::string& what, const ErrorStats& ours, const std::map<std::string, double>& evo) {
  same(what + ".count", static_cast<double>(ours.count), evo.at("count"), 0.0);
  same(what + ".rmse", ours.rmse, evo.at("rmse"));
  same(what + ".mean", ours.mean, evo.at("mean"));
  same(what + ".median", ours.median, evo.at("median"));
  same(what + ".std", ours.std, evo.at("std"));
  same(what + ".min", ours.min, evo.at("min"));
  same(what + ".max", ours.max, evo.at("max"));
  same(what + ".sse", ours.sse, evo.at("sse"));
}

class EvoCrossCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::access((kVenv + "/bin/evo_ape").c_str(), X_OK), 0)
        << "evo is missing: " << kVenv << "/bin/evo_ape (run `make setup`)";
    ASSERT_EQ(::access((kVenv + "/bin/evo_rpe").c_str(), X_OK), 0) << "evo_rpe missing (run `make setup`)";
    const Process v = run(kVenv + "/bin/python -c 'import importlib.metadata as m; print(m.version(\"evo\"))'");
    ASSERT_EQ(v.status, 0) << v.out;
    ASSERT_EQ(v.out, "1.38.1\n") << "the numbers below were checked against evo 1.38.1";
    dir_ = wheelchair_hw::testing::scratchDir();
  }
  // Writes the files both read, and reads them back: both see the same digits.
  void write(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est) {
    wheelchair_hw::TumFile::write(dir_ + "/gt.tum", gt);
    wheelchair_hw::TumFile::write(dir_ + "/est.tum", est);
    gt_ = Trajectory::fromTumFile(dir_ + "/gt.tum");
    est_ = Trajectory::fromTumFile(dir_ + "/est.tum");
  }
  std::string dir_;
  Trajectory gt_, est_;
};

}  // namespace

// Same stamps, 10 Hz, 120 s, drifting estimate with an offset start: ATE
// (both ways), RPE at 0.5 s (translation and angle), global error.
TEST_F(EvoCrossCheck, DriftingEstimateAtTheGroundTruthStamps) {
  const auto gt = groundTruth(10.0, 120.0);
  write(gt, drifting(gt, Pose2D(0.4, -0.25, 0.15), 11));

  const AteResult ate = AbsoluteTrajectoryError().evaluate(gt_, est_);
  ASSERT_EQ(ate.pairs, gt.size());
  sameStats("A.ate_unaligned_m", ate.unaligned, evo(dir_, "evo_ape", ""));
  sameStats("A.ate_aligned_m", ate.aligned, evo(dir_, "evo_ape", "-a"));

  RelativeError::Options ro;
  ro.delta_s = 0.5;
  const RelativeErrorResult rpe = RelativeError(ro).evaluate(gt_, est_);
  ASSERT_EQ(rpe.skipped, 0u);
  const auto evo_trans = evo(dir_, "evo_rpe", "--delta 5 --delta_unit f -r trans_part");
  const auto evo_rot = evo(dir_, "evo_rpe", "--delta 5 --delta_unit f -r angle_deg");
  sameStats("A.rpe_trans_m", rpe.trans, evo_trans);
  sameStats("A.rpe_rot_deg", rpe.rot, evo_rot);
  same("A.rpe_trans_sq_mean_m2", rpe.trans_sq.mean, evo_trans.at("rmse") * evo_trans.at("rmse"));
  same("A.rpe_rot_sq_mean_deg2", rpe.rot_sq.mean, evo_rot.at("rmse") * evo_rot.at("rmse"));
  // RPE does not change under a rigid motion of the whole estimate.
  const auto evo_rot_aligned = evo(dir_, "evo_rpe", "--delta 5 --delta_unit f -r angle_deg -a");
  same("A.rpe_rot_deg.mean (evo -a)", rpe.rot.mean, evo_rot_aligned.at("mean"));

  const GlobalErrorResult global = GlobalError().evaluate(gt_, est_);
  const auto evo_ape = evo(dir_, "evo_ape", "");
  same("A.global_euclidean_m.mean", global.euclidean.mean, evo_ape.at("mean"));
  same("A.global_euclidean_m.std", global.euclidean.std, evo_ape.at("std"));
  same("A.global_euclidean_m.max", global.euclidean.max, evo_ape.at("max"));
}

// Ground truth at 100 Hz with a 2.5 s gap, estimate at about 7 Hz with stamps
// jittered by up to 6 ms (up to 1 ms from the middle between two ground-truth
// stamps): the estimate drives; its poses in the gap have no partner.
TEST_F(EvoCrossCheck, SparseJitteredEstimate) {
  const auto dense = groundTruth(100.0, 60.0);
  const auto drift = drifting(dense, Pose2D(-0.3, 0.2, -0.1), 5);
  std::vector<StampedPose> gt;
  for (const auto& p : dense) {
    if (p.stamp < 1020.0 || p.stamp >= 1022.5) gt.push_back(p);
  }
  Noise jitter(99);
  std::vector<StampedPose> est;
  for (std::size_t i = 7; i < dense.size(); i += 14) {
    est.push_back({dense[i].stamp + jitter.uniform(-0.006, 0.006), drift[i].pose});
  }
  write(gt, est);
  const AteResult ate = AbsoluteTrajectoryError().evaluate(gt_, est_);
  EXPECT_LT(ate.pairs, est.size() - 10);
  EXPECT_GT(ate.pairs, est.size() * 9 / 10);
  sameStats("B.ate_unaligned_m", ate.unaligned, evo(dir_, "evo_ape", ""));
  sameStats("B.ate_aligned_m", ate.aligned, evo(dir_, "evo_ape", "-a"));
}

// Ground truth sparser (5 Hz) than the estimate (20 Hz, 2 ms late): the
// ground truth drives the association.
TEST_F(EvoCrossCheck, SparseGroundTruth) {
  const auto dense = groundTruth(20.0, 90.0);
  const auto drift = drifting(dense, Pose2D(0.1, 0.1, 0.05), 3);
  std::vector<StampedPose> gt, est;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (i % 4 == 0) gt.push_back(dense[i]);
    est.push_back({dense[i].stamp + 0.002, drift[i].pose});
  }
  write(gt, est);
  const AteResult ate = AbsoluteTrajectoryError().evaluate(gt_, est_);
  EXPECT_EQ(ate.pairs, gt.size());
  sameStats("C.ate_unaligned_m", ate.unaligned, evo(dir_, "evo_ape", ""));
  sameStats("C.ate_aligned_m", ate.aligned, evo(dir_, "evo_ape", "-a"));
}
