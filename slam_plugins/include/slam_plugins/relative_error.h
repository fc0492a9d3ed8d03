#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "slam_plugins/error_stats.h"
#include "slam_plugins/relations.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/json_object.h"

namespace slam_plugins {

// Everything RelativeError computes.
struct RelativeErrorResult {
  std::size_t relations = 0;  // relations given
  std::size_t used = 0;       // relations with an estimated pose at both stamps
  std::size_t skipped = 0;    // relations without: relations = used + skipped
  std::size_t reversed = 0;   // used relations with t2 < t1
  // Indices (into the relations given) of the skipped ones.
  std::vector<std::size_t> skipped_indices;

  // Per used relation, in input order.
  std::vector<double> trans_errors;    // m
  std::vector<double> rot_errors_deg;  // deg, in [0, 180]

  ErrorStats trans;     // m
  ErrorStats rot;       // deg
  ErrorStats trans_sq;  // m²: the squared variant of the paper
  ErrorStats rot_sq;    // deg²

  // {"relations", "used", "skipped", "reversed", "trans_m": {...}, "rot_deg": {...},
  //  "trans_sq_m2": {...}, "rot_sq_deg2": {...}} (each {...} an ErrorStats::json()).
  wheelchair_hw::JsonObject json() const;
};

// The relative (motion) error of Kümmerle et al. 2009, "On measuring the
// accuracy of SLAM algorithms" (the dissertation's eqs. 4.7-4.8).
//
// For a relation (t1, t2, δ_ref), the estimated poses nearest in time to t1
// and t2 (within Options::tolerance_s) give the estimated motion
//   δ* = pose(t1)⁻¹ ⊕ pose(t2)
// and the error is the composition
//   e = δ_ref⁻¹ ⊕ δ*      (the error motion, in the frame of δ_ref's end pose)
// with translational error |(e.x, e.y)| (m) and rotational error |e.theta|
// (deg). In 2D, |(e.x, e.y)| = |t* − t_ref| (a rotation keeps lengths) and
// |e.theta| = |wrap(θ* − θ_ref)|, so this equals the plain difference
// δ* ⊖ δ_ref of the motions' components; it is also exactly evo's RPE error
// E = Q_rel⁻¹ · P_rel (translation_part, rotation angle). Relations whose
// stamps have no estimated pose within the tolerance are skipped and counted,
// never dropped unseen. Statistics: ErrorStats (population std, as evo).
// Note the naming: the dissertation writes δ*_ij for the ground truth and
// δ_ij for the SLAM's; here δ_ref is the reference and δ* the estimate, as in
// Kümmerle et al.
class RelativeError {
 public:
  struct Options {
    // Largest |stamp − pose stamp| accepted when looking up a pose (s).
    double tolerance_s = 0.1;
    // Spacing of the relations made from a ground truth (s): the
    // dissertation's relations every 0.5 s of ground truth.
    double delta_s = 0.5;
    // Interpolate the estimate at the relation stamps (between its two poses
    // around the stamp, when at most max_gap_s apart), falling back to the
    // nearest pose within tolerance_s (e.g. just past either end). For a
    // SLAM that only outputs a pose per processed scan (after its motion
    // gate) while the relations name every scan. Off: nearest pose only.
    bool interpolate = false;
    double max_gap_s = 2.0;
  };

  RelativeError() : RelativeError(Options()) {}
  explicit RelativeError(Options options) : options_(options) {}

  // (a) Against the relations of a relations file.
  RelativeErrorResult evaluate(const std::vector<Relation>& relations, const Trajectory& estimate) const;
  // (b) Against relations made from a ground truth (relationsFromGroundTruth
  // with Options::delta_s and Options::tolerance_s).
  RelativeErrorResult evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const;

  // Relations between ground-truth poses `delta_s` apart, consecutive and
  // not overlapping (like evo's RPE without --all_pairs): from pose i, the
  // first pose j with t_j >= t_i + delta_s (1 µs slack for rounded stamps);
  // then on from j. When t_j overshoots t_i + delta_s by more than
  // `max_overshoot_s` (a gap in the ground truth), no relation is made and
  // the next one starts at j.
  static std::vector<Relation> relationsFromGroundTruth(const Trajectory& ground_truth, double delta_s = 0.5,
                                                        double max_overshoot_s = 0.1);

 private:
  std::optional<wheelchair_hw::Pose2D> lookUp(const Trajectory& estimate, double stamp) const;

  Options options_;
};

}  // namespace slam_plugins
