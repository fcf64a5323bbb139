#!/usr/bin/env bash
# Runs the benchmarks with repetitions and compares them against this machine's committed baseline
# (bench/baselines/MACHINE.json) with `tcbench compare`; --update records a new baseline instead.
#
#   tools/bench-compare.sh [--machine NAME] [--repetitions N] [--min-time SECONDS] [--filter REGEX]
#                          [--update] [--no-build]
#
# MACHINE defaults to $TCBENCH_MACHINE, else `hostname -s`. The candidate JSON and the Markdown table
# are written to build/bench/. Exit status: that of `tcbench compare` (0 pass, 1 a significant
# slowdown over the threshold, 2 untestable or bad input); 0 after --update. See docs/benchmarking.md.
set -euo pipefail
cd "$(dirname "$0")/.."

machine="${TCBENCH_MACHINE:-$(hostname -s)}"
repetitions=10
min_time=0.2
# The full-suite sweeps take ~20-40 s per repetition; they run when asked for by --filter.
filter='-BM_SweepQuick/shards:1/'
update=0
build=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --machine) machine="$2"; shift 2 ;;
    --repetitions) repetitions="$2"; shift 2 ;;
    --min-time) min_time="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    --update) update=1; shift ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "tools/bench-compare.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [[ ! "$machine" =~ ^[A-Za-z0-9_.-]+$ ]]; then
  echo "tools/bench-compare.sh: machine name '$machine' must be [A-Za-z0-9_.-]+" >&2
  exit 2
fi
if [[ ! "$repetitions" =~ ^[0-9]+$ ]] || (( repetitions < 1 )); then
  echo "tools/bench-compare.sh: --repetitions must be a positive integer" >&2
  exit 2
fi

if (( build )); then
  cmake --preset release > /dev/null
  cmake --build build/release --target tcbench tcbench_benchmarks -j"$(nproc)"
fi

baseline="bench/baselines/${machine}.json"
mkdir -p build/bench
commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
candidate="build/bench/${machine}-${commit}.json"
echo "== running benchmarks: ${repetitions} repetitions, min time ${min_time} s, filter '${filter}'" >&2
build/release/bench/tcbench_benchmarks \
  --benchmark_repetitions="$repetitions" --benchmark_min_time="$min_time" \
  --benchmark_filter="$filter" --benchmark_out="$candidate" --benchmark_out_format=json \
  --benchmark_format=console > "build/bench/${machine}-${commit}.txt"
echo "wrote $candidate" >&2

if (( update )) || [[ ! -f "$baseline" ]]; then
  mkdir -p bench/baselines
  cp "$candidate" "$baseline"
  echo "recorded the baseline $baseline (commit $commit); describe the machine in bench/baselines/README.md" >&2
  exit 0
fi

status=0
build/release/tools/tcbench compare "$baseline" "$candidate" --config bench/compare.toml \
  --out "build/bench/${machine}-${commit}-compare.md" || status=$?
echo "table: build/bench/${machine}-${commit}-compare.md" >&2
exit "$status"
