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
  local title=$1 goal=$2
  shift 2
  echo "## $title" >> "$tmp"
  echo >> "$tmp"
  echo "Goal: $goal" >> "$tmp"
  echo >> "$tmp"
  echo "Command: \`$*\`" >> "$tmp"
  echo >> "$tmp"
  echo '```' >> "$tmp"
  for i in $(seq "$runs"); do
    echo "== $title, run $i" >&2
    local line
    line=$("$@" | tee /dev/stderr | tail -n 1)
    echo "$line" >> "$tmp"
  done
  echo '```' >> "$tmp"
  echo >> "$tmp"
}

bench "Simulator (wheelchair_sim sim_bench)" \
  "rtf >= 2000 (small-room circuit, one 360-beam 20 m LiDAR at 10 Hz, one core); ray casting >= 2x MRPT's laserScanSimulator; peak RSS < 50 MB" \
  rosrun wheelchair_sim sim_bench

mv "$tmp" "$out"
trap - EXIT
echo "benchmark record written to $out"
