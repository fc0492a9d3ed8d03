#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam_plugins/distance_field.h"
#include "slam_plugins/point_cloud.h"
#include "slam_plugins/robust_loss.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// Scan-to-map matching on a distance field: finds the map pose (x, y, θ) of
// base_link that minimises  Σ_i ρ(D(T p_i)) + e^T Ω e  where p_i are the
// returns in base_link, D the bilinear distance field, ρ a robust loss and
// the optional prior term pulls towards a given pose (e = pose - prior).
// Levenberg-Marquardt on iteratively re-weighted Gauss-Newton steps; fully
// deterministic, no allocation per call once the point buffer exists.
//
// The result carries what a caller needs to judge the match: the
// information matrix J^T W J (its smallest eigenvalue exposes a degenerate
// corridor), a covariance estimate, and the share of points that lie within
// inlier_distance of the map.
class ScanMatcher {
 public:
  struct Options {
    RobustLoss loss{RobustLoss::Kind::kCauchy, 0.05};
    int max_iterations = 20;
    // Converged when a step moves less than these (m, rad).
    double translation_tolerance = 1e-4;
    double rotation_tolerance = 1e-4;
    // Starting Levenberg-Marquardt damping (relative to the diagonal).
    double initial_damping = 1e-4;
    // A point lies on the map when its distance is below this (m).
    double inlier_distance = 0.1;
    // Before refining, try headings within ±rotation_search (rad) of each
    // start, every 2 rotation_search_step and then the two fine neighbours
    // of the best, scored (Geman-McClure at the loss scale) on every
    // search_stride-th point, and refine the best: odometry that gets a
    // turn wrong by more than the field's basin is then still caught.
    // 0: no search (with several starts, the best-scoring start is refined).
    double rotation_search = 0.0;
    double rotation_search_step = 0.05;
    int search_stride = 4;
    // With several starts, the best heading of every start scoring within
    // refine_ratio of the lowest score is refined, and a later start must
    // end with a cost this share below the earlier ones to be preferred:
    // where the map cannot tell them apart, the first start (the odometry)
    // wins. refine_ratio 1: refine only the best-scoring start.
    double start_margin = 0.0;
    double refine_ratio = 1.0;
    // No search at all when the first start's mean score is already below
    // this share of the most a point can score (loss scale²): the common
    // case of a good prediction costs one evaluation. 0: always search.
    double search_skip_score = 0.3;
  };

  struct Prior {
    wheelchair_hw::Pose2D pose;
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // on (x, y, θ), per m² / rad²
  };

  struct Result {
    wheelchair_hw::Pose2D pose;
    bool converged = false;
    int iterations = 0;           // accepted and rejected steps
    int points = 0;
    double cost = 0.0;            // final robust cost (sum over points, m²)
    double inlier_fraction = 0.0; // share of points within inlier_distance
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // J^T W J at the result
    // An estimate of the pose covariance: information⁻¹ scaled by the
    // residual variance (zero when the information is singular).
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    // Smallest eigenvalue of the translational block of `information`
    // (per m²): small means the match is free to slide along some direction.
    double min_translation_information = 0.0;
    int start = 0;  // index of the start the refinement began from
  };

  ScanMatcher() : ScanMatcher(Options()) {}
  explicit ScanMatcher(const Options& options) : options_(options) {}
  const Options& options() const { return options_; }

  // Refines `initial`. `points` are in base_link.
  Result match(const DistanceField& field, const std::vector<wheelchair_hw::Point2D>& points,
               const wheelchair_hw::Pose2D& initial, const Prior* prior = nullptr) const;
  // Starts from whichever of `starts` (each with the rotation search around
  // it) scores best; Result::start says which one that was.
  Result match(const DistanceField& field, const std::vector<wheelchair_hw::Point2D>& points,
               const std::vector<wheelchair_hw::Pose2D>& starts, const Prior* prior = nullptr) const;

  // Cost, inliers and information at a pose, without moving it.
  Result evaluate(const DistanceField& field, const std::vector<wheelchair_hw::Point2D>& points,
                  const wheelchair_hw::Pose2D& pose) const;

  // The returns of a cloud, thinned so that consecutive kept points of a
  // group are at least min_spacing apart (0: keep all), then strided down to
  // at most max_points (0: no limit). Reuses `out`'s storage.
  static void collectPoints(const PointCloud& cloud, double min_spacing, std::size_t max_points,
                            std::vector<wheelchair_hw::Point2D>& out);

 private:
  struct Normal {
    double cost = 0.0, inliers = 0.0;
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double weighted_squares = 0.0, weights = 0.0;
  };
  void accumulate(const DistanceField& field, const std::vector<wheelchair_hw::Point2D>& points,
                  const wheelchair_hw::Pose2D& pose, const Prior* prior, Normal& out) const;
  void finish(const Normal& n, std::size_t points, Result& r) const;
  // Levenberg-Marquardt from `initial`.
  Result refine(const DistanceField& field, const std::vector<wheelchair_hw::Point2D>& points,
                const wheelchair_hw::Pose2D& initial, const Prior* prior) const;
  double searchScore(const DistanceField& field, const std::vector<wheelchair_hw::Point2D>& points,
                     const wheelchair_hw::Pose2D& pose, int stride, const Prior* prior) const;

  Options options_;
};

}  // namespace slam_plugins
