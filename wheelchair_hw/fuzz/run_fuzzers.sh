#!/usr/bin/env bash
# Builds every wheelchair_hw/fuzz/fuzz_*.cpp with clang++-14 (libFuzzer +
# AddressSanitizer) into build/fuzz/<name> and runs each for FUZZ_SECONDS
# (default 300) on its corpus build/fuzz/<name>_corpus. Each target's first
# lines name what it needs:  // sources: src/a.cpp ...   // libs: -lfoo
# An optional "// seeds: config/x.yaml ..." line copies those files into the
# corpus first. Prints one line per target; exits non-zero on a build failure or a finding.
set -u
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PKG="$(dirname "$HERE")"                      # wheelchair_hw/
ROOT="$(dirname "$PKG")"                      # the workspace
OUT="${FUZZ_OUT:-$ROOT/build/fuzz}"
SECONDS_EACH="${FUZZ_SECONDS:-300}"
CXX="${FUZZ_CXX:-clang++-14}"
mkdir -p "$OUT"

if ! command -v "$CXX" > /dev/null; then
  echo "run_fuzzers: $CXX not found (apt-get install clang-14 libfuzzer-14-dev libclang-rt-14-dev)" >&2
  exit 2
fi

status=0
for src in "$HERE"/fuzz_*.cpp; do
  name="$(basename "$src" .cpp)"
  sources="$(sed -n '1,5{s|^// sources:||p}' "$src" | head -1)"
  libs="$(sed -n '1,5{s|^// libs:||p}' "$src" | head -1)"
  srcs=()
  for s in $sources; do srcs+=("$PKG/$s"); done
  # shellcheck disable=SC2086
  if ! (cd "$PKG" && "$CXX" -g -O1 -fsanitize=fuzzer,address -std=c++17 -Iinclude \
        "$src" "${srcs[@]}" $libs -o "$OUT/$name") > "$OUT/$name.build.log" 2>&1; then
    echo "$name: BUILD FAILED (see $OUT/$name.build.log)"
    status=1
    continue
  fi
  corpus="$OUT/${name}_corpus"
  mkdir -p "$corpus" "$OUT/${name}_artifacts"
  seeds="$(sed -n '1,5{s|^// seeds:||p}' "$src" | head -1)"
  for s in $seeds; do [ -f "$PKG/$s" ] && cp -n "$PKG/$s" "$corpus/seed_$(basename "$s")"; done
  log="$OUT/$name.log"
  "$OUT/$name" -max_total_time="$SECONDS_EACH" -print_final_stats=1 -rss_limit_mb=2048 \
    -artifact_prefix="$OUT/${name}_artifacts/" "$corpus" > "$log" 2>&1
  rc=$?
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)"
  [ -z "$runs" ] && runs="$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#')"
  if [ $rc -eq 0 ]; then
    echo "$name: ${runs:-?} runs in ${SECONDS_EACH} s, no finding"
  else
    artifact="$(grep -o "Test unit written to [^ ]*" "$log" | tail -1 | sed 's/Test unit written to //')"
    echo "$name: FINDING after ${runs:-?} runs (exit $rc) ${artifact:+artifact $artifact}, log $log"
    status=1
  fi
done
exit $status
