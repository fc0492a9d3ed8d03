#include "placement_opt/optimisation_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "placement_opt/batch_evaluator.h"
#include "placement_opt/evaluation_store.h"
#include "placement_opt/optimiser.h"
#include "placement_opt/sim_slam_objective.h"
#include "placement_opt/state_space.h"
#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/config_reader.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_hw/map_picture.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_hw/tum_file.h"
#include "wheelchair_hw/urdf_writer.h"

#ifndef PLACEMENT_CONFIG_DIR
#define PLACEMENT_CONFIG_DIR ""
#endif

namespace placement_opt {

using wheelchair_hw::JsonObject;
using wheelchair_hw::SensorMount;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string csvNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::string csvText(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

std::string geneHeader(int sensors) {
  std::string out;
  for (int i = 0; i < sensors; ++i) {
    const std::string n = std::to_string(i);
    out += ",s" + n + ",yaw" + n + "_deg,fov" + n + "_deg,range" + n + "_m,z" + n + "_m,beams_per_deg" + n + ",x" + n +
           ",y" + n;
  }
  return out;
}

// The genes and mount positions of a state, padded to `sensors` columns.
std::string geneColumns(const StateSpace& space, const PlacementState& state, int sensors) {
  std::string out;
  const std::vector<SensorMount> mounts = space.mounts(state, SensorMount());
  for (int i = 0; i < sensors; ++i) {
    if (i >= static_cast<int>(state.sensors.size())) {
      out += ",,,,,,,,";
      continue;
    }
    const SensorGene& g = state.sensors[i];
    out += "," + csvNumber(g.s) + "," + csvNumber(g.yaw_deg) + "," + csvNumber(g.fov_deg) + "," + csvNumber(g.range_m) +
           "," + csvNumber(g.z_m) + "," + csvNumber(g.beams_per_deg) + "," + csvNumber(mounts[i].x) + "," +
           csvNumber(mounts[i].y);
  }
  return out;
}

std::string scoreColumns(const Score& s) {
  return "," + csvNumber(s.value) + "," + csvNumber(s.ci95) + "," + csvNumber(s.rpe_trans) + "," +
         csvNumber(s.rpe_rot_deg) + "," + csvNumber(s.ate_rmse) + "," + csvNumber(s.wall_s) + "," + (s.ok ? "1" : "0") +
         "," + csvText(s.reason);
}

std::string polygonJson(const wheelchair_hw::Polygon& polygon) {
  std::string out = "[";
  for (const auto& v : polygon.vertices()) {
    out += (out.size() > 1 ? ", [" : "[") + JsonObject::number(v.x) + ", " + JsonObject::number(v.y) + "]";
  }
  return out + "]";
}

std::string sensorsJson(const std::vector<SensorMount>& mounts) {
  std::string out = "[";
  for (const SensorMount& m : mounts) {
    JsonObject j;
    j.add("name", m.name)
        .add("x", m.x)
        .add("y", m.y)
        .add("z_m", m.z)
        .add("yaw_deg", m.yaw * 180.0 / M_PI)
        .add("fov_deg", m.fov * 180.0 / M_PI)
        .add("range_m", m.max_range);
    out += (out.size() > 1 ? ", " : "") + j.str();
  }
  return out + "]";
}

JsonObject& addScore(JsonObject& j, const Score& s) {
  return j.add("value", s.ok ? s.value : NAN)
      .add("ci95", s.ci95)
      .add("rpe_trans", s.rpe_trans)
      .add("rpe_rot_deg", s.rpe_rot_deg)
      .add("ate_rmse", s.ate_rmse)
      .add("ok", s.ok)
      .add("reason", s.reason);
}

}  // namespace

struct OptimisationRun::Impl {
  Impl(const OptimiseConfig& config) : space(config.space, config.objective.model), objective(config.objective) {}
  StateSpace space;
  SimSlamObjective objective;
  std::unique_ptr<EvaluationStore> store;
  std::vector<std::unique_ptr<Optimiser>> optimisers;
  double wall_s = 0.0;
};

OptimisationRun::OptimisationRun(const OptimiseConfig& config, const Options& options)
    : config_(config), options_(options) {
  budget_ = options.budget > 0 ? options.budget : config.budget;
  if (options_.out_dir.empty()) throw std::runtime_error("no output folder given");
  if (options_.workers < 1) throw std::runtime_error("workers must be at least 1");
  try {
    impl_.reset(new Impl(config));
  } catch (const std::invalid_argument& e) {
    throw wheelchair_hw::ConfigError(config.file, "space", e.what());
  }
  for (const OptimiseConfig::OptimiserEntry& entry : config.optimisers) {
    std::unique_ptr<Optimiser> o = Optimiser::create(entry.name);
    o->configure(wheelchair_hw::ConfigReader(config.file, entry.options, "optimiser"));
    impl_->optimisers.push_back(std::move(o));
  }
  std::error_code ec;
  std::filesystem::create_directories(options_.out_dir, ec);
  if (ec || !std::filesystem::is_directory(options_.out_dir)) {
    throw std::runtime_error(options_.out_dir + ": cannot create the output folder (" + ec.message() + ")");
  }
  impl_->store.reset(new EvaluationStore(storePath(), impl_->objective.configJson()));
}

OptimisationRun::~OptimisationRun() = default;

std::string OptimisationRun::storePath() const { return options_.out_dir + "/evaluations.sqlite"; }

bool OptimisationRun::run(const ProgressListener& listener) {
  const auto t0 = std::chrono::steady_clock::now();
  results_.clear();
  const StateSpace& space = impl_->space;
  const SimSlamObjective& objective = impl_->objective;
  bool completed = true;
  for (std::size_t k = 0; k < impl_->optimisers.size(); ++k) {
    if (stop_) {  // also when stop() came before run()
      completed = false;
      break;
    }
    Optimiser& optimiser = *impl_->optimisers[k];
    OptimiserResult result;
    result.name = optimiser.name();
    result.seed = config_.optimisers[k].seed;
    const auto started = std::chrono::steady_clock::now();
    BatchEvaluator evaluator([&](const PlacementState& s) { return objective.evaluate(space, s); }, budget_,
                             options_.workers, impl_->store.get());
    Progress progress;
    progress.optimiser = result.name;
    progress.optimiser_index = k;
    progress.optimiser_count = impl_->optimisers.size();
    progress.budget = budget_;
    evaluator.setListener([&](const PlacementState& state, const Score& score, bool) {
      progress.used = evaluator.used();
      progress.computed = evaluator.computed();
      progress.from_store = evaluator.fromStore();
      progress.elapsed_s = seconds(started);
      // Computing is what takes time: the rate of the computed ones gives the ETA.
      const double rate = progress.computed > 0 ? progress.elapsed_s / progress.computed : -1.0;
      progress.eta_s = rate >= 0.0 ? rate * static_cast<double>(budget_ - std::min(budget_, progress.used)) : -1.0;
      if (score.ok && (!progress.has_best || score.value < progress.best_value)) {
        progress.has_best = true;
        progress.best_value = score.value;
        progress.best = state;
      }
      if (listener) listener(progress);
    });
    evaluator.setStop(&stop_);
    try {
      optimiser.run(space, evaluator, result.seed, result.trace);
    } catch (const BatchEvaluator::Stopped&) {
      completed = false;
    }
    result.computed = evaluator.computed();
    result.from_store = evaluator.fromStore();
    result.wall_s = seconds(started);
    results_.push_back(std::move(result));
    if (!completed) break;
  }
  impl_->wall_s = seconds(t0);
  return completed;
}

bool OptimisationRun::best(PlacementState& state, Score& score) const {
  bool found = false;
  for (const OptimiserResult& r : results_) {
    if (!r.trace.hasBest() || !r.trace.bestScore().ok) continue;
    if (!found || r.trace.bestScore().value < score.value) {
      state = r.trace.best();
      score = r.trace.bestScore();
      found = true;
    }
  }
  return found;
}

namespace {

// Saves the SLAM map, paths and picture of one configuration as DIR/<name>_*.
void writeRecording(const SimSlamObjective& objective, const wheelchair_hw::WheelchairModel& model,
                    const std::vector<SensorMount>& mounts, const std::string& base) {
  const SimSlamObjective::Recording r = objective.record(mounts);
  wheelchair_hw::TumFile::write(base + "_slam.tum", r.slam);
  wheelchair_hw::TumFile::write(base + "_truth.tum", r.truth);
  if (r.map.width() == 0 || r.map.height() == 0) return;
  wheelchair_hw::MapFile::save(r.map, base + "_map");
  wheelchair_hw::MapPicture picture(r.map);
  picture.drawPath(r.truth, wheelchair_hw::MapPicture::kGroundTruth);
  picture.drawPath(r.slam, wheelchair_hw::MapPicture::kSlam);
  if (!r.slam.empty()) {
    picture.drawChair(r.slam.back().pose, model.footprint, wheelchair_hw::MapPicture::kChair);
    picture.drawSensors(r.slam.back().pose, mounts, wheelchair_hw::MapPicture::kFieldOfView);
  }
  picture.write(base + ".png");
}

}  // namespace

void OptimisationRun::finish() {
  const StateSpace& space = impl_->space;
  const SimSlamObjective& objective = impl_->objective;
  const std::string dir = options_.out_dir;
  const int sensors = config_.space.sensors;

  // Every evaluation each optimiser looked at, once per optimiser.
  std::ostringstream evaluations;
  evaluations << "optimiser,order,evaluations,state" << geneHeader(sensors)
              << ",value,ci95,rpe_trans,rpe_rot_deg,ate_rmse,wall_s,ok,reason\n";
  std::ostringstream runs;
  runs << "optimiser,run,moves,start_state,end_state,end_value,end_ok" << geneHeader(sensors) << "\n";
  std::ostringstream convergence;
  convergence << "optimiser,evaluations,best_value\n";
  bool have_worst = false;
  PlacementState worst;
  Score worst_score;
  for (const OptimiserResult& r : results_) {
    std::set<std::string> seen;
    std::size_t order = 0;
    for (const Trace::Step& step : r.trace.steps()) {
      const std::string key = step.state.key();
      if (!seen.insert(key).second) continue;
      evaluations << r.name << "," << ++order << "," << step.evaluations << "," << csvText(key)
                  << geneColumns(space, step.state, sensors) << scoreColumns(step.score) << "\n";
      if (step.score.ok && (!have_worst || step.score.value > worst_score.value)) {
        have_worst = true;
        worst = step.state;
        worst_score = step.score;
      }
    }
    std::size_t index = 0;
    for (const Trace::Run& run : r.trace.runs()) {
      runs << r.name << "," << ++index << "," << run.moves << "," << csvText(run.start.key()) << ","
           << csvText(run.end.key()) << "," << csvNumber(run.end_score.value) << "," << (run.end_score.ok ? 1 : 0)
           << geneColumns(space, run.end, sensors) << "\n";
    }
    for (const auto& c : r.trace.convergence()) convergence << r.name << "," << c.first << "," << csvNumber(c.second) << "\n";
  }
  wheelchair_hw::AtomicFile::write(dir + "/evaluations.csv", evaluations.str());
  wheelchair_hw::AtomicFile::write(dir + "/runs.csv", runs.str());
  wheelchair_hw::AtomicFile::write(dir + "/convergence.csv", convergence.str());

  // The best configuration as a sensor file and URDF, and the pictures.
  const wheelchair_hw::WheelchairModel& model = config_.objective.model;
  PlacementState best_state;
  Score best_score;
  const bool have_best = best(best_state, best_score);
  std::string best_optimiser;
  for (const OptimiserResult& r : results_) {
    if (have_best && r.trace.hasBest() && r.trace.best() == best_state) {
      best_optimiser = r.name;
      break;
    }
  }
  std::vector<SensorMount> best_mounts, worst_mounts;
  if (have_best) {
    best_mounts = space.mounts(best_state, config_.objective.sensor);
    wheelchair_hw::AtomicFile::write(dir + "/best.yaml",
                                     "# " + best_state.describe() + ": objective " + csvNumber(best_score.value) + "\n" +
                                         wheelchair_hw::SensorConfig::toYaml(best_mounts));
    wheelchair_hw::AtomicFile::write(dir + "/best.urdf", wheelchair_hw::UrdfWriter::write(model, best_mounts));
    try {
      writeRecording(objective, model, best_mounts, dir + "/best");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "optimise: the best configuration's picture: %s\n", e.what());
    }
  }
  if (have_worst && !(have_best && worst == best_state)) {
    worst_mounts = space.mounts(worst, config_.objective.sensor);
    try {
      writeRecording(objective, model, worst_mounts, dir + "/worst");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "optimise: the worst configuration's picture: %s\n", e.what());
    }
  }

  // The human-designed baseline on the same objective.
  std::string baseline_json = "null";
  const std::string baseline_file = std::string(PLACEMENT_CONFIG_DIR) + "/intellwheels_baseline.yaml";
  if (std::filesystem::exists(baseline_file)) {
    try {
      const std::vector<SensorMount> mounts = wheelchair_hw::SensorConfig::load(baseline_file, model);
      const Score s = objective.evaluateMounts(mounts);
      JsonObject j;
      j.add("name", "Intellwheels two RPLidars");
      addScore(j, s).addRaw("sensors", sensorsJson(mounts));
      baseline_json = j.str();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "optimise: the baseline %s: %s\n", baseline_file.c_str(), e.what());
    }
  }

  // summary.json: what the report shows.
  std::string optimisers = "[";
  for (const OptimiserResult& r : results_) {
    std::size_t below = 0;
    for (const Trace::Run& run : r.trace.runs()) below += run.end_score.ok && run.end_score.value < config_.threshold;
    JsonObject j;
    j.add("name", r.name)
        .add("seed", r.seed)
        .add("evaluations", static_cast<uint64_t>(r.computed + r.from_store))
        .add("computed", static_cast<uint64_t>(r.computed))
        .add("from_store", static_cast<uint64_t>(r.from_store))
        .add("wall_s", r.wall_s)
        .add("best_value", r.trace.hasBest() && r.trace.bestScore().ok ? r.trace.bestScore().value : NAN)
        .add("best_state", r.trace.hasBest() ? r.trace.best().key() : std::string())
        .add("runs", static_cast<uint64_t>(r.trace.runs().size()))
        .add("runs_below_threshold", static_cast<uint64_t>(below));
    optimisers += (optimisers.size() > 1 ? ", " : "") + j.str();
  }
  optimisers += "]";
  auto configuration = [&](const PlacementState& state, const Score& score, const std::vector<SensorMount>& mounts,
                           const std::string& optimiser) {
    JsonObject j;
    j.add("optimiser", optimiser);
    addScore(j, score).add("state", state.key()).add("describe", state.describe()).addRaw("sensors", sensorsJson(mounts));
    return j.str();
  };
  const SimSlamObjective::Options& ob = config_.objective;
  std::string worlds, circuits;
  for (const auto& w : ob.worlds) worlds += (worlds.empty() ? "" : ", ") + w;
  for (const auto& c : ob.circuits) circuits += (circuits.empty() ? "" : ", ") + c;
  JsonObject summary;
  summary.add("description", config_.description)
      .add("config_file", config_.file)
      .add("budget", static_cast<uint64_t>(budget_))
      .add("workers", options_.workers)
      .add("threshold", config_.threshold)
      .add("sensors", sensors)
      .add("wall_s", impl_->wall_s)
      .add("metric", ob.metric.kind)
      .add("world", worlds)
      .add("circuit", circuits)
      .add("plugin", ob.slam.plugin)
      .add("repeats", ob.repeats)
      .addRaw("footprint", polygonJson(model.footprint))
      .addRaw("perimeter", polygonJson(model.perimeter.polygon()))
      .addRaw("optimisers", optimisers)
      .addRaw("best", have_best ? configuration(best_state, best_score, best_mounts, best_optimiser) : "null")
      .addRaw("worst", have_worst ? configuration(worst, worst_score, space.mounts(worst, ob.sensor), "") : "null")
      .addRaw("baseline", baseline_json);
  wheelchair_hw::AtomicFile::write(dir + "/summary.json", summary.str() + "\n");
}

}  // namespace placement_opt
