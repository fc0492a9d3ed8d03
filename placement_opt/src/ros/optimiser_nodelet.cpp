// The Optimiser nodelet: one OptimisationRun (the `optimise` tool's) in a
// thread of its own, with its progress and its best placement on topics for
// rviz. All of the optimisation is in placement_core; this file reads
// parameters, runs the thread and publishes.
//
// Parameters (private):
//   ~config    an optimisation YAML (placement_opt/config/use_case_*.yaml), required
//   ~out_dir   the output folder (store and report, OptimisationRun), required;
//              starting again on the same folder resumes
//   ~budget    evaluations per optimiser (default 0: the config's)
//   ~workers   evaluations in parallel (default 1); results do not depend on it
//   ~frame_id  the frame of ~best_markers (default base_link)
// Publishes:
//   ~progress      std_msgs/String (latched): a JSON line after each new score
//                  (progressJson: optimiser, used, budget, best_value, best, eta_s, ...)
//   ~best_markers  visualization_msgs/MarkerArray (latched): the chair's footprint
//                  and perimeter, and per sensor of the best placement so far an
//                  arrow and its FOV wedge; again whenever the best improves
//   ~done          std_msgs/Bool (latched): false while running, true once every
//                  optimiser has run and the report files are written
// A bad parameter or configuration is logged (NODELET_ERROR, naming the
// parameter or the file and key) and the nodelet does nothing more.
// Unloaded (or its manager shut down) while running, it stops within the
// evaluations in hand and writes no report: the store keeps every
// evaluation, and starting again on the same ~out_dir resumes.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <memory>
#include <string>
#include <thread>

#include "optimiser_messages.h"
#include "optimiser_parameters.h"
#include "placement_opt/optimisation_run.h"
#include "placement_opt/optimise_config.h"
#include "placement_opt/state_space.h"

namespace placement_opt {

class OptimiserNodelet : public nodelet::Nodelet {
 public:
  ~OptimiserNodelet() override;

 private:
  void onInit() override;
  // Everything that can fail on a bad parameter or configuration; throws.
  void configure();
  void work();
  void onProgress(const OptimisationRun::Progress& progress);
  void publishMarkers(const PlacementState* best);

  OptimiserParameters params_;
  std::unique_ptr<StateSpace> space_;
  std::unique_ptr<OptimisationRun> run_;
  ros::Publisher progress_pub_, markers_pub_, done_pub_;
  std::thread thread_;

  // Only touched by the optimisation thread (and onInit before it starts).
  bool has_best_ = false;
  double best_value_ = 0.0;
};

// Stops and joins the thread before the members it uses go.
OptimiserNodelet::~OptimiserNodelet() {
  if (run_) run_->stop();
  if (thread_.joinable()) thread_.join();
}

void OptimiserNodelet::configure() {
  params_ = OptimiserParameters::read(getPrivateNodeHandle());
  const OptimiseConfig config = OptimiseConfig::load(params_.config);
  space_ = std::make_unique<StateSpace>(config.space, config.objective.model);
  OptimisationRun::Options options;
  options.out_dir = params_.out_dir;
  options.budget = static_cast<std::size_t>(params_.budget);
  options.workers = params_.workers;
  run_ = std::make_unique<OptimisationRun>(config, options);
}

void OptimiserNodelet::onInit() {
  try {
    configure();
  } catch (const std::exception& e) {
    // No throw: the manager stays up and nothing restarts this nodelet in a loop.
    NODELET_ERROR("Optimiser: %s", e.what());
    run_.reset();
    return;
  }
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  progress_pub_ = pnh.advertise<std_msgs::String>("progress", 10, true);
  markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("best_markers", 1, true);
  done_pub_ = pnh.advertise<std_msgs::Bool>("done", 1, true);
  std_msgs::Bool done;
  done.data = false;
  done_pub_.publish(done);
  publishMarkers(nullptr);  // the chair alone until there is a best
  NODELET_INFO("Optimiser: %s, budget %zu per optimiser, %d worker(s), into %s", params_.config.c_str(),
               run_->budget(), params_.workers, params_.out_dir.c_str());
  thread_ = std::thread(&OptimiserNodelet::work, this);
}

void OptimiserNodelet::work() {
  try {
    const bool complete = run_->run([this](const OptimisationRun::Progress& p) { onProgress(p); });
    if (!complete) {
      // No report: it costs simulations that would hold up the unload.
      NODELET_INFO("Optimiser: stopped; %s keeps every evaluation (start again to resume)", run_->storePath().c_str());
      return;
    }
    run_->finish();
    PlacementState state;
    Score score;
    if (run_->best(state, score)) {
      NODELET_INFO("Optimiser: done; best %.4f at %s; report in %s", score.value, state.describe().c_str(),
                   params_.out_dir.c_str());
    } else {
      NODELET_WARN("Optimiser: done, but no evaluation succeeded; report in %s", params_.out_dir.c_str());
    }
    std_msgs::Bool done;
    done.data = true;
    done_pub_.publish(done);
  } catch (const std::exception& e) {
    NODELET_ERROR("Optimiser: the optimisation failed: %s", e.what());
  }
}

void OptimiserNodelet::onProgress(const OptimisationRun::Progress& progress) {
  std_msgs::String msg;
  msg.data = progressJson(progress);
  progress_pub_.publish(msg);
  // The best over every optimiser so far (each optimiser reports its own).
  if (progress.has_best && (!has_best_ || progress.best_value < best_value_)) {
    has_best_ = true;
    best_value_ = progress.best_value;
    publishMarkers(&progress.best);
  }
}

void OptimiserNodelet::publishMarkers(const PlacementState* best) {
  const OptimiseConfig& config = run_->config();
  std::vector<wheelchair_hw::SensorMount> mounts;
  if (best) mounts = space_->mounts(*best, config.objective.sensor);
  PlacementMarkerOptions options;
  options.frame_id = params_.frame_id;
  markers_pub_.publish(placementMarkers(config.objective.model, mounts, options));
}

}  // namespace placement_opt

PLUGINLIB_EXPORT_CLASS(placement_opt::OptimiserNodelet, nodelet::Nodelet)
