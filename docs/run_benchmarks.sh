#!/usr/bin/env bash
# Runs the project's benchmarks (each prints one JSON line last) and records
# their output in the markdown file given as $1. Called by `make bench` with
# build/devel/setup.bash sourced.
set -euo pipefail
out=${1:?usage: run_benchmarks.sh OUTPUT.md}
runs=${BENCH_RUNS:-3}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT

{
  echo "# Benchmark record"
  echo
  echo "Written by \`make bench\` on $(date -u +%Y-%m-%dT%H:%MZ)."
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'),"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg). Each benchmark ran $runs times;"
  echo "every run already reports medians of its own repeats. Goals are from the issues."
  echo
} > "$tmp"

bench() {
  local title=$1 goal=$2 notes=$3
  shift 3
  echo "## $title" >> "$tmp"
  echo >> "$tmp"
  echo "Goal: $goal" >> "$tmp"
  echo >> "$tmp"
  echo "$notes" >> "$tmp"
  echo >> "$tmp"
  echo "Command: \`$*\`" >> "$tmp"
  echo >> "$tmp"
  echo '```' >> "$tmp"
  for i in $(seq "$runs"); do
    echo "== $title, run $i" >&2
    "$@" | tee /dev/stderr >> "$tmp"
  done
  echo '```' >> "$tmp"
  echo >> "$tmp"
}

bench "Simulator (wheelchair_sim sim_bench)" \
  "rtf >= 2000 (small-room circuit, one 360-beam 20 m LiDAR at 10 Hz, one core); ray casting >= 2x MRPT's laserScanSimulator; peak RSS < 50 MB" \
  "The rtf and peak RSS come from sim_rtf, a child process without ROS or MRPT, running the circuit
nine times (median). The ray casting ratio is MRPT's time over ours for the same 400 poses x 360
beams, median of 5 alternating rounds. Range agreement: ours is exact for a grid (checked against an
analytic room and a 1/1000-cell march in the unit tests); MRPT marches in 0.8-cell steps, so at
grazing angles it slips past cell corners: the beams that differ by more than a cell are counted
with how far ours is from an exact march on those same beams (0 means MRPT is the one off)." \
  rosrun wheelchair_sim sim_bench

# The SLAM comparison of issue 3 (docs/slam_results.md): every backend on the
# Freiburg datasets and the simulated ones, one run at a time on one thread,
# written to build/slam_compare; its tables go into the record and to stdout.
# It runs once (about 40 minutes: mrpt_rbpf alone takes some 20 of them, 12 on
# Intel); BENCH_SLAM=0 skips it.
if [ "${BENCH_SLAM:-1}" != 0 ]; then
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  slam_out=$root/build/slam_compare
  slam_cmd=(rosrun slam_plugins slam_compare --datasets intel,aces,mit-csail,sim_freiburg079,sim_small_room
            --dataset-config "aces=$root/slam_plugins/config/freiburg_aces.yaml"
            --jobs 1 --threads 1 --out "$slam_out")
  echo "== SLAM comparison (slam_compare), into $slam_out" >&2
  rm -rf "$slam_out"
  "${slam_cmd[@]}" >&2
  {
    echo "## SLAM backends on the Freiburg datasets (slam_plugins slam_compare)"
    echo
    echo "Goal: the best backend at or below Cartographer's relation errors (Intel 0.0229 m / 0.453°,"
    echo "ACES 0.0375 m / 0.373°, MIT CSAIL 0.0319 m / 0.369°) at Intel >= 15x, ACES >= 33x, CSAIL >= 12x"
    echo "real time on one core; likelihood_field >= 1000x on ACES and Intel with ACES <= 0.043 m;"
    echo "particle_filter (30 particles) >= 40x with Intel <= 0.05 m; no backend diverges."
    echo
    echo "One run of every backend on every dataset; the speed by CPU (data s / CPU s of the run) is the"
    echo "one other processes on the machine disturb least. Discussion: docs/slam_results.md."
    echo "Full report with CPU/RAM plots: build/slam_compare/report.md."
    echo
    echo "Command: \`${slam_cmd[*]}\`"
    echo
    # The report's tables, without its plots (binary files stay in build/).
    grep -v '^!\[' "$slam_out/report.md" | sed 's/^### /#### /; s/^## /### /; /^# SLAM backends compared/d'
    echo
  } >> "$tmp"
  grep -v '^!\[' "$slam_out/report.md"
fi

bench "RPLidar decoder (wheelchair_hw rplidar_decoder_bench)" \
  "decoding >= 100x the A3's 16 kHz sample rate on one core; last byte of a revolution to the Scan <= 2 ms" \
  "Synthetic streams of each answer type (standard nodes, express, dense and ultra capsules), decoded
and turned into Scans; latency from the last byte of the packet that completes a revolution." \
  rosrun wheelchair_hw rplidar_decoder_bench

# The Hw nodelet end to end needs a ROS master: one of its own, on a port of its own.
latency_port=11399
ROS_MASTER_URI=http://localhost:$latency_port roscore -p $latency_port > /dev/null 2>&1 &
latency_master=$!
sleep 5
latency_modes() {
  for mode in standard express dense ultra; do
    ROS_MASTER_URI=http://localhost:$latency_port rosrun wheelchair_hw hw_latency_bench --mode "$mode" --scans 200 \
      2> /dev/null | grep '^{'
  done
}
bench "LaserScan latency through the Hw nodelet (wheelchair_hw hw_latency_bench)" \
  "from the last byte of a revolution to the published LaserScan <= 2 ms" \
  "The Hw nodelet loaded in-process (as in a nodelet manager) on a fake RPLidar on a pseudo-terminal, 10 Hz, 360
samples; a subscriber in the same process takes the scans. Latency: from the write of the bytes that close a
revolution (the first node of the next one; for capsules, the capsule after the one holding the boundary, which
the decoder needs for the angles) to the subscriber's callback. 200 scans per mode." \
  latency_modes
kill "$latency_master" 2> /dev/null || true
wait "$latency_master" 2> /dev/null || true

# Navigation (issue 6): the planners on random pairs in the Intel world, the costmap's speed.
bench "Global planners in the Intel world (wheelchair_nav planner_bench)" \
  "the global planner solves >= 95% of random start/goal pairs in the Intel world within 0.5 s each" \
  "100 random pairs, surely feasible for the footprint (the grid path with the chair facing along it, and the
turns at its ends, are collision-free). One JSON line per planner: grid A*, Dijkstra, then the OMPL planners." \
  rosrun wheelchair_nav planner_bench --pairs 100
# The dissertation's first phase (issue 6): every backend explores Freiburg 079,
# Intel and ACES (20, 30, 40 sim-min) and maps one recorded route; once, two
# runs at a time, into build/slam_compare_nav. BENCH_NAV_COMPARE=0 skips it.
if [ "${BENCH_NAV_COMPARE:-1}" != 0 ]; then
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  nav_out=$root/build/slam_compare_nav
  nav_cmd=(rosrun wheelchair_nav slam_compare --jobs 2 --out "$nav_out")
  echo "== SLAM comparison in exploration and on a route (wheelchair_nav slam_compare), into $nav_out" >&2
  rm -rf "$nav_out"
  "${nav_cmd[@]}" >&2 || true
  {
    echo "## SLAM backends in exploration and on a recorded route (wheelchair_nav slam_compare)"
    echo
    echo "Goals: the whole comparison in <= 30 min of wall time on this two-core machine; exploration with"
    echo "particle_filter maps >= 95% of the reachable free area of Freiburg 079 within 20 sim-minutes and"
    echo "of Intel within 30. Discussion: docs/nav_results.md. Maps, path and CPU/RAM plots:"
    echo "build/slam_compare_nav/report.md."
    echo
    echo "Command: \`${nav_cmd[*]}\`"
    echo
    grep -v '^!\[\|^| backend | map\|^|---|---|---|$\|^|---|---|---|---|$\|map.png' "$nav_out/report.md" | sed 's/^### /#### /; s/^## /### /; /^# SLAM backends compared/d'
    echo
  } >> "$tmp"
fi
bench "Costmap and grid planner speed (wheelchair_nav nav_core_bench)" \
  "footprint checks fast enough for the OMPL validity checker (>= 100k/s)" \
  "A synthetic 400 x 400 floor at 0.05 m with the default chair." \
  rosrun wheelchair_nav nav_core_bench

# The placement optimiser of issue 4: one evaluation's wall time (a process of
# its own, one core), use case 1 in full on two workers, and every optimiser
# against Optuna's TPE at 500 evaluations over 5 seeds. BENCH_PLACEMENT=0 skips it.
if [ "${BENCH_PLACEMENT:-1}" != 0 ]; then
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  bench "Placement objective and use case 1 (placement_opt placement_speed)" \
    "one evaluation (small room, back_and_forth, one sensor, likelihood_field, one repeat) <= 0.1 s wall on one core; use case 1 in full (>= 70 restarts) <= 15 min on two cores" \
    "evaluation_wall_s_median (and _cpu_s_, which a loaded machine does not inflate): median of 7 runs of evaluate with the default front sensor. The use-case run is
optimise --config placement_opt/config/use_case_1.yaml --workers 2 (budget 4200 = 70 x 60, into build/bench_use_case_1)." \
    rosrun placement_opt placement_speed --runs 7 --use-case-1 "$root/build/bench_use_case_1"
  ob_out=$root/build/optimiser_benchmark
  rm -rf "$ob_out"
  ob_cmd=(rosrun placement_opt optimiser_benchmark --budget 500 --seeds 1,2,3,4,5 --workers 2 --out "$ob_out")
  [ -n "${BENCH_PYTHON:-}" ] && ob_cmd+=(--python "$BENCH_PYTHON")
  echo "== optimiser benchmark, into $ob_out" >&2
  "${ob_cmd[@]}" > "$ob_out.log"
  {
    echo "## Optimisers at equal budgets (placement_opt optimiser_benchmark)"
    echo
    echo "Goal: at 500 evaluations, the best optimiser's best objective at least as good as Optuna's TPE"
    echo "sampler in the median over 5 seeds; the Intellwheels two-RPLidar layout scored as the baseline."
    echo
    echo "Command: \`${ob_cmd[*]}\`"
    echo
    sed 's/^# /### /' "$ob_out/optimiser_benchmark.md"
    echo '```'
    tail -1 "$ob_out.log"
    echo '```'
    echo
  } >> "$tmp"
  tail -1 "$ob_out.log"
fi

mv "$tmp" "$out"
trap - EXIT
echo "benchmark record written to $out"
