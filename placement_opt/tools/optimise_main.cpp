// optimise: searches for the best LiDAR placement of an optimisation config
// (placement_opt/config/use_case_*.yaml), storing every evaluation in
// DIR/evaluations.sqlite so that a killed run resumes where it stopped, and
// writes the report (DIR/report.md with plots, CSVs, best.yaml, best.urdf).
// The last stdout line is one JSON object. Bad input: a message naming the
// file, key or option, exit 2.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "placement_opt/optimisation_run.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/usage_error.h"
#include "wheelchair_hw/sensor_config.h"

#ifndef PLACEMENT_REPORT_SCRIPT
#define PLACEMENT_REPORT_SCRIPT ""
#endif

using wheelchair_hw::UsageError;

namespace {
const char* const kUsage =
    "usage: optimise --config FILE --out DIR [--budget N] [--workers N] [--no-report]\n"
    "  --config   optimisation YAML (placement_opt/config/use_case_1.yaml ... use_case_6.yaml)\n"
    "  --out      output folder; run again with the same folder to resume\n"
    "  --budget   distinct evaluations per optimiser (default: the config's)\n"
    "  --workers  evaluations in parallel (default 1); results do not depend on it\n"
    "  --no-report  skip report.md and its plots\n";


placement_opt::OptimisationRun* g_run = nullptr;
void onSignal(int) {
  if (g_run) g_run->stop();
}

std::string clock(double s) {
  if (!(s >= 0.0)) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%02ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

// A bar redrawn in place on a terminal; plain lines (on each new best and
// every 10% of the budget) otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter() : tty_(isatty(STDERR_FILENO)) {}
  void operator()(const placement_opt::OptimisationRun::Progress& p) {
    const std::string best = p.has_best ? wheelchair_hw::JsonObject::number(p.best_value, "%.4f") : "-";
    const std::string head = "[" + std::to_string(p.optimiser_index + 1) + "/" + std::to_string(p.optimiser_count) +
                             " " + p.optimiser + "] ";
    if (tty_) {
      const int width = 30;
      const int filled = p.budget ? static_cast<int>(width * std::min<double>(1.0, double(p.used) / p.budget)) : 0;
      std::fprintf(stderr, "\r%s[%s%s] %zu/%zu  best %s  elapsed %s  eta %s ", head.c_str(),
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), p.used, p.budget,
                   best.c_str(), clock(p.elapsed_s).c_str(), clock(p.eta_s).c_str());
      if (p.used == p.budget) std::fprintf(stderr, "\n");
      return;
    }
    const bool new_best = p.has_best && (!had_best_ || p.best_value < last_best_ || index_ != p.optimiser_index);
    const std::size_t tenth = p.budget >= 10 ? p.budget / 10 : 1;
    if (new_best || p.used % tenth == 0 || p.used == p.budget) {
      std::fprintf(stderr, "%s%zu/%zu evaluations (%zu computed, %zu from the store), best %s%s, elapsed %s, eta %s\n",
                   head.c_str(), p.used, p.budget, p.computed, p.from_store, best.c_str(),
                   p.has_best ? (" at " + p.best.describe()).c_str() : "", clock(p.elapsed_s).c_str(),
                   clock(p.eta_s).c_str());
    }
    had_best_ = p.has_best;
    last_best_ = p.best_value;
    index_ = p.optimiser_index;
  }

 private:
  bool tty_;
  bool had_best_ = false;
  double last_best_ = 0.0;
  std::size_t index_ = 0;
};

// Runs the report script on DIR; returns its exit status.
int writeReport(const std::string& dir) {
  const std::string script = PLACEMENT_REPORT_SCRIPT;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    dup2(STDERR_FILENO, STDOUT_FILENO);  // the tool's own stdout ends with its JSON line
    execl("/usr/bin/python3", "python3", script.c_str(), dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace placement_opt;
  std::string config_file;
  OptimisationRun::Options options;
  bool report = true;
  OptimiseConfig config;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw UsageError(a + " needs a value");
        return argv[++i];
      };
      if (a == "--config") {
        config_file = value();
      } else if (a == "--out") {
        options.out_dir = value();
      } else if (a == "--budget") {
        options.budget = static_cast<std::size_t>(UsageError::integer(a, value(), 1));
      } else if (a == "--workers") {
        options.workers = static_cast<int>(UsageError::integer(a, value(), 1));
      } else if (a == "--no-report") {
        report = false;
      } else if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else {
        throw UsageError("unknown option '" + a + "'");
      }
    }
    if (config_file.empty()) throw UsageError("--config is required");
    if (options.out_dir.empty()) throw UsageError("--out is required");
    config = OptimiseConfig::load(config_file);
  } catch (const UsageError& e) {
    std::cerr << "optimise: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const wheelchair_hw::ConfigError& e) {
    std::cerr << "optimise: " << e.what() << "\n";
    return 2;
  }

  std::unique_ptr<OptimisationRun> run;
  try {
    run.reset(new OptimisationRun(config, options));
  } catch (const std::exception& e) {  // bad optimiser keys, worlds, a store of another config
    std::cerr << "optimise: " << e.what() << "\n";
    return 2;
  }
  g_run = run.get();
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);

  ProgressPrinter printer;
  bool completed = false;
  try {
    completed = run->run([&](const OptimisationRun::Progress& p) { printer(p); });
    run->finish();
  } catch (const std::exception& e) {
    std::cerr << "optimise: " << e.what() << "\n";
    return 1;
  }
  g_run = nullptr;
  if (!completed) std::cerr << "optimise: interrupted; run again with --out " << options.out_dir << " to resume\n";

  int report_status = 0;
  if (report && completed) {
    report_status = writeReport(options.out_dir);
    if (report_status != 0) std::cerr << "optimise: the report script failed (status " << report_status << ")\n";
  }

  PlacementState best;
  Score score;
  const bool have_best = run->best(best, score);
  std::size_t computed = 0, from_store = 0;
  for (const auto& r : run->results()) {
    computed += r.computed;
    from_store += r.from_store;
  }
  if (have_best) {
    std::cout << "best placement (objective " << score.value << " ± " << score.ci95 << "): " << best.describe() << "\n";
  } else {
    std::cout << "no evaluation succeeded\n";
  }
  wheelchair_hw::JsonObject j;
  j.add("best_value", have_best ? score.value : NAN)
      .add("ci95", have_best ? score.ci95 : NAN)
      .add("best", have_best ? best.key() : std::string())
      .add("completed", completed)
      .add("computed", static_cast<uint64_t>(computed))
      .add("from_store", static_cast<uint64_t>(from_store))
      .add("out", options.out_dir)
      .add("report", report && completed && report_status == 0 ? options.out_dir + "/report.md" : std::string());
  std::cout << j.str() << std::endl;
  return completed ? (report_status == 0 ? 0 : 1) : 130;
}
