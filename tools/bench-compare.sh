#!/usr/bin/env bash
# Runs the benchmarks with repetitions and compares them with `tcbench compare`:
#   * against this machine's committed baseline bench/baselines/MACHINE.json (default; --update
#     records a new baseline instead), or
#   * against another commit, measured now, interleaved (--against REV, or --base-binary PATH):
#     ROUNDS rounds alternate the two builds (A B, B A, A B, ...), so that a change of the machine's
#     load hits both sides alike. On a shared machine this is the comparison to trust.
#
#   tools/bench-compare.sh [--machine NAME] [--repetitions N] [--min-time SECONDS] [--filter REGEX]
#                          [--update] [--no-build] [--against REV | --base-binary PATH] [--rounds R]
#
# MACHINE defaults to $TCBENCH_MACHINE, else `hostname -s`. --against REV builds REV in the git
# worktree build/bench-base (release preset). Outputs go to build/bench/. Exit status: that of
# `tcbench compare` (0 pass, 1 a significant slowdown over the threshold, 2 untestable or bad
# input); 0 after --update. See docs/benchmarking.md.
set -euo pipefail
cd "$(dirname "$0")/.."

machine="${TCBENCH_MACHINE:-$(hostname -s)}"
repetitions=10
min_time=0.2
# The full-suite sweeps take ~20-40 s per repetition; they run when asked for by --filter.
filter='-BM_SweepQuick/shards:1/'
update=0
build=1
against=""
base_binary=""
rounds=5
while [[ $# -gt 0 ]]; do
  case "$1" in
    --machine) machine="$2"; shift 2 ;;
    --repetitions) repetitions="$2"; shift 2 ;;
    --min-time) min_time="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    --update) update=1; shift ;;
    --no-build) build=0; shift ;;
    --against) against="$2"; shift 2 ;;
    --base-binary) base_binary="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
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
if [[ ! "$rounds" =~ ^[0-9]+$ ]] || (( rounds < 1 )); then
  echo "tools/bench-compare.sh: --rounds must be a positive integer" >&2
  exit 2
fi
if [[ -n "$against" && -n "$base_binary" ]]; then
  echo "tools/bench-compare.sh: give --against or --base-binary, not both" >&2
  exit 2
fi

if (( build )); then
  cmake --preset release > /dev/null
  cmake --build build/release --target tcbench tcbench_benchmarks -j"$(nproc)"
fi

mkdir -p build/bench
commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
if [[ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]]; then commit="${commit}-dirty"; fi
run_benchmarks() {  # BINARY REPETITIONS OUT.json CONSOLE.txt
  "$1" --benchmark_repetitions="$2" --benchmark_min_time="$min_time" \
    --benchmark_enable_random_interleaving=true --benchmark_filter="$filter" \
    --benchmark_out="$3" --benchmark_out_format=json --benchmark_format=console > "$4"
}

if [[ -n "$against" || -n "$base_binary" ]]; then
  if [[ -n "$against" ]]; then
    rev=$(git rev-parse --verify "${against}^{commit}") || { echo "tools/bench-compare.sh: unknown revision '$against'" >&2; exit 2; }
    if [[ -d build/bench-base ]]; then
      git -C build/bench-base checkout -q --detach "$rev"
    else
      git worktree add -q --detach build/bench-base "$rev"
    fi
    echo "== building $against ($rev) in build/bench-base" >&2
    (cd build/bench-base && cmake --preset release > /dev/null && cmake --build build/release --target tcbench_benchmarks -j"$(nproc)")
    base_binary=build/bench-base/build/release/bench/tcbench_benchmarks
    label="${against//[^A-Za-z0-9_.-]/_}"
  else
    label="binary"
  fi
  if [[ ! -x "$base_binary" ]]; then
    echo "tools/bench-compare.sh: no benchmark executable at $base_binary" >&2
    exit 2
  fi
  per_round=$(( (repetitions + rounds - 1) / rounds ))
  out="build/bench/ab-${commit}-vs-${label}"
  rm -rf "$out"
  mkdir -p "$out/base" "$out/new"
  echo "== interleaved A/B: $rounds rounds x $per_round repetitions per side, min time ${min_time} s, filter '${filter}'" >&2
  for (( r = 1; r <= rounds; ++r )); do
    order=(base new)
    if (( r % 2 == 0 )); then order=(new base); fi
    for side in "${order[@]}"; do
      binary=build/release/bench/tcbench_benchmarks
      [[ "$side" == base ]] && binary="$base_binary"
      run_benchmarks "$binary" "$per_round" "$out/$side/round-$(printf %03d "$r").json" "$out/$side/round-$r.txt"
    done
    echo "round $r of $rounds done" >&2
  done
  status=0
  build/release/tools/tcbench compare "$out/base" "$out/new" --config bench/compare.toml --out "$out/compare.md" || status=$?
  echo "table: $out/compare.md" >&2
  exit "$status"
fi

baseline="bench/baselines/${machine}.json"
candidate="build/bench/${machine}-${commit}.json"
echo "== running benchmarks: ${repetitions} repetitions, min time ${min_time} s, filter '${filter}'" >&2
run_benchmarks build/release/bench/tcbench_benchmarks "$repetitions" "$candidate" "build/bench/${machine}-${commit}.txt"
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
