#pragma once

#include <string>

#include "slam_plugins/pose_graph.h"

namespace slam_plugins {

// Sparse pose adjustment of a PoseGraph with Ceres (Levenberg-Marquardt,
// sparse normal Cholesky): minimises
//   Σ_c ρ_c( |(e_xy / σ_xy, e_θ / σ_θ)|² )
// over the free node poses, where e is the constraint's error in the from
// node's frame, ρ_c the robust loss for robust constraints (Huber or Cauchy,
// scale in units of σ) and the identity for the others. Nodes without any
// constraint are left where they are; fixed nodes do not move. At least one
// node of every connected part should be fixed (the caller fixes the first).
class PoseGraphOptimizer {
 public:
  struct Options {
    int max_iterations = 20;
    std::string loss = "huber";  // for robust constraints: squared | huber | cauchy
    double loss_scale = 3.0;     // in standard deviations: errors beyond it are down-weighted
    double function_tolerance = 1e-6;
    int threads = 1;
  };

  struct Summary {
    bool solved = false;  // Ceres ran and returned a usable solution
    int iterations = 0;
    double initial_cost = 0.0;
    double final_cost = 0.0;
    double seconds = 0.0;
    int residuals = 0;
    int parameters = 0;
  };

  PoseGraphOptimizer() : PoseGraphOptimizer(Options()) {}
  // Throws std::invalid_argument on an unknown loss.
  explicit PoseGraphOptimizer(const Options& options);
  const Options& options() const { return options_; }

  // Moves the graph's free poses to the optimum (angles wrapped to (-π, π]).
  Summary optimize(PoseGraph& graph) const;

  // "squared", "huber" and "cauchy".
  static bool validLoss(const std::string& name);

 private:
  Options options_;
};

}  // namespace slam_plugins
