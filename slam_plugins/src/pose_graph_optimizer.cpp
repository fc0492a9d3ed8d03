#include "slam_plugins/pose_graph_optimizer.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace slam_plugins {

namespace {

double scalarPart(double v) { return v; }
template <int N>
double scalarPart(const ceres::Jet<double, N>& v) {
  return v.a;
}

// e = (pose(a)⁻¹ ⊕ pose(b)) ⊖ z, scaled by 1/σ. The angle error is wrapped by
// a constant multiple of 2π (chosen on the value), which leaves derivatives alone.
class RelativePoseError {
 public:
  RelativePoseError(const wheelchair_hw::Pose2D& z, double sigma_xy, double sigma_theta)
      : z_(z), inv_xy_(1.0 / sigma_xy), inv_theta_(1.0 / sigma_theta) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::cos;
    using std::sin;
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    r[0] = (c * dx + s * dy - T(z_.x)) * T(inv_xy_);
    r[1] = (-s * dx + c * dy - T(z_.y)) * T(inv_xy_);
    T dt = b[2] - a[2] - T(z_.theta);
    const double wraps = std::round(scalarPart(dt) / (2.0 * M_PI));
    dt -= T(wraps * 2.0 * M_PI);
    r[2] = dt * T(inv_theta_);
    return true;
  }

 private:
  wheelchair_hw::Pose2D z_;
  double inv_xy_, inv_theta_;
};

}  // namespace

bool PoseGraphOptimizer::validLoss(const std::string& name) {
  return name == "squared" || name == "huber" || name == "cauchy";
}

PoseGraphOptimizer::PoseGraphOptimizer(const Options& options) : options_(options) {
  if (!validLoss(options_.loss)) throw std::invalid_argument("PoseGraphOptimizer: unknown loss '" + options_.loss + "'");
  if (!(options_.loss_scale > 0.0)) throw std::invalid_argument("PoseGraphOptimizer: loss_scale must be > 0");
}

PoseGraphOptimizer::Summary PoseGraphOptimizer::optimize(PoseGraph& graph) const {
  const auto t0 = std::chrono::steady_clock::now();
  Summary out;
  const std::size_t n = graph.size();
  if (n == 0 || graph.constraints().empty()) {
    out.solved = true;
    return out;
  }
  std::vector<double> x(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const wheelchair_hw::Pose2D& p = graph.pose(i);
    x[3 * i] = p.x;
    x[3 * i + 1] = p.y;
    x[3 * i + 2] = p.theta;
  }
  ceres::Problem::Options problem_options;
  // One loss object for all robust constraints, owned here.
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  std::unique_ptr<ceres::LossFunction> loss;
  if (options_.loss == "huber") loss.reset(new ceres::HuberLoss(options_.loss_scale));
  if (options_.loss == "cauchy") loss.reset(new ceres::CauchyLoss(options_.loss_scale));
  std::vector<char> used(n, 0);
  for (const PoseGraph::Constraint& c : graph.constraints()) {
    if (c.from >= n || c.to >= n || c.from == c.to) continue;
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 3, 3, 3>(
        new RelativePoseError(c.relative, c.sigma_xy, c.sigma_theta));
    problem.AddResidualBlock(cost, c.robust ? loss.get() : nullptr, &x[3 * c.from], &x[3 * c.to]);
    used[c.from] = used[c.to] = 1;
    ++out.residuals;
  }
  bool any_fixed = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    ++out.parameters;
    if (graph.fixed(i)) {
      problem.SetParameterBlockConstant(&x[3 * i]);
      any_fixed = true;
    }
  }
  if (!any_fixed) {
    // Gauge freedom: hold the first constrained node.
    for (std::size_t i = 0; i < n; ++i) {
      if (used[i]) {
        problem.SetParameterBlockConstant(&x[3 * i]);
        break;
      }
    }
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else {
    so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  }
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.num_threads = options_.threads;
  so.minimizer_progress_to_stdout = false;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.solved = summary.IsSolutionUsable();
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  if (out.solved) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i] || graph.fixed(i)) continue;
      const double px = x[3 * i], py = x[3 * i + 1], pt = x[3 * i + 2];
      if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pt)) continue;
      graph.setPose(i, {px, py, wheelchair_hw::normalizeAngle(pt)});
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace slam_plugins
